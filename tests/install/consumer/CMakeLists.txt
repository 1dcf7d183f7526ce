# A separate project using an installed clfnav through find_package.
cmake_minimum_required(VERSION 3.25)
project(clfnav_consumer LANGUAGES CXX)
find_package(clfnav 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE clfnav::clfnav)
