cmake_minimum_required(VERSION 3.25)
project(clfnav VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Anytime CLF reactive planning for bipedal and omnidirectional robots")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(CLFNAV_BUILD_TESTS "Build the unit and property tests" ON)
option(CLFNAV_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(CLFNAV_BUILD_APPS "Build the clfnav command-line tool" ON)
option(CLFNAV_WERROR "Treat warnings as errors" ON)
option(CLFNAV_BUILD_FUZZERS "Build the libFuzzer targets of fuzz/ (clang)" OFF)
set(CLFNAV_BUILD_PYTHON AUTO CACHE STRING
    "Build the pybind11 module: ON, OFF or AUTO (when pybind11 is found and no sanitizer is on)")
set(CLFNAV_SANITIZE "" CACHE STRING "Comma-separated -fsanitize= list for every target (e.g. address,undefined)")

include(GNUInstallDirs)
include(cmake/ClfnavTargets.cmake)

find_package(PkgConfig REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(PNG REQUIRED)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo cairo-png cairo-svg)
# The link's keyed MAC (crypto_auth) and the OS random source for keys and sessions.
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)

if(CLFNAV_SANITIZE)
  add_compile_options(-fsanitize=${CLFNAV_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${CLFNAV_SANITIZE})
endif()

if(CLFNAV_BUILD_FUZZERS)
  # Coverage instrumentation for the libraries the fuzz targets exercise.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Library modules, an acyclic chain (docs/architecture.md): core <- clf <- sim; core <- map <- worlds,
# global, mission; clf + map <- planning, reactive; all of those <- system <- runtime;
# core <- link <- runtime; map <- io <- scenario (with worlds, system); core <- viz.
clfnav_add_module(core)
# The version and git commit of this build (core/version.hpp), refreshed at every build.
set(CLFNAV_GIT_COMMIT "" CACHE STRING "The commit to report when building outside git (default: git's)")
set(CLFNAV_BUILD_INFO ${CMAKE_CURRENT_BINARY_DIR}/generated/build_info.cpp)
add_custom_target(clfnav_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${CLFNAV_BUILD_INFO}
          -DVERSION=${PROJECT_VERSION} -DCOMMIT=${CLFNAV_GIT_COMMIT}
          -P ${PROJECT_SOURCE_DIR}/cmake/BuildInfo.cmake
  BYPRODUCTS ${CLFNAV_BUILD_INFO}
  COMMENT "clfnav build info" VERBATIM)
target_sources(clfnav_core PRIVATE ${CLFNAV_BUILD_INFO})
add_dependencies(clfnav_core clfnav_build_info)
clfnav_add_module(clf DEPENDS clfnav_core)
clfnav_add_module(sim DEPENDS clfnav_clf)
clfnav_add_module(map DEPENDS clfnav_core)
clfnav_add_module(worlds DEPENDS clfnav_map)
clfnav_add_module(planning DEPENDS clfnav_clf clfnav_map)
clfnav_add_module(global DEPENDS clfnav_map)
clfnav_add_module(reactive DEPENDS clfnav_clf clfnav_map)
clfnav_add_module(mission DEPENDS clfnav_map)
# system writes run records as JSON with nlohmann (header-only, private: not in the installed interface).
clfnav_add_module(system DEPENDS clfnav_planning clfnav_reactive clfnav_mission clfnav_sim clfnav_global clfnav_worlds
                  PRIVATE_DEPENDS $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
clfnav_add_module(link DEPENDS clfnav_core PRIVATE_DEPENDS PkgConfig::SODIUM)
clfnav_add_module(runtime DEPENDS clfnav_system clfnav_link Threads::Threads
                  PRIVATE_DEPENDS PkgConfig::SODIUM)
clfnav_add_module(io DEPENDS clfnav_map PRIVATE_DEPENDS yaml-cpp PNG::PNG)
# Scenario files on top: the YAML archive of every parameter section, --set, the schema, worlds.
clfnav_add_module(scenario DEPENDS clfnav_io clfnav_worlds clfnav_system PRIVATE_DEPENDS yaml-cpp)
clfnav_add_module(viz DEPENDS clfnav_core PRIVATE_DEPENDS PkgConfig::CAIRO)

# The umbrella target users link: clfnav::clfnav.
add_library(clfnav INTERFACE)
add_library(clfnav::clfnav ALIAS clfnav)
target_link_libraries(clfnav INTERFACE clfnav_core clfnav_clf clfnav_sim clfnav_map clfnav_worlds clfnav_global clfnav_planning clfnav_reactive clfnav_mission clfnav_system clfnav_link clfnav_runtime clfnav_io clfnav_scenario clfnav_viz)
install(TARGETS clfnav EXPORT clfnavTargets)

if(CLFNAV_BUILD_APPS)
  add_subdirectory(apps)
endif()

if(CLFNAV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(CLFNAV_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

if(CLFNAV_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# Debian's interpreter has numpy and pytest; a python3 first on PATH may not.
if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the bindings")
endif()
set(PYBIND11_FINDPYTHON ON)
if(CLFNAV_BUILD_PYTHON STREQUAL "AUTO")
  find_package(pybind11 CONFIG QUIET)
  if(pybind11_FOUND AND NOT CLFNAV_SANITIZE)
    set(CLFNAV_PYTHON_ENABLED ON)
  else()
    message(STATUS "Python bindings off (pybind11 not found, or a sanitizer build)")
  endif()
elseif(CLFNAV_BUILD_PYTHON)
  set(CLFNAV_PYTHON_ENABLED ON)
endif()
if(CLFNAV_PYTHON_ENABLED)
  add_subdirectory(python)
endif()

set(CLFNAV_BUILD_ROS AUTO CACHE STRING
    "Build the ROS 1 node: ON, OFF or AUTO (when catkin's roscpp is found and no sanitizer is on)")
if(NOT CLFNAV_BUILD_ROS STREQUAL "OFF" AND NOT (CLFNAV_BUILD_ROS STREQUAL "AUTO" AND CLFNAV_SANITIZE))
  # catkin runs Python scripts: Debian's interpreter has its modules.
  if(EXISTS /usr/bin/python3)
    set(PYTHON_EXECUTABLE /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  set(CATKIN_ENABLE_TESTING OFF CACHE BOOL "catkin's own test targets (clfnav has its own)")
  # Install the node only, not catkin's workspace setup files (the Debian package).
  set(CATKIN_INSTALL_INTO_PREFIX_ROOT FALSE)
  set(clfnav_ros_components roscpp geometry_msgs nav_msgs visualization_msgs std_msgs tf2_ros
      tf2_geometry_msgs actionlib move_base_msgs)
  if(CLFNAV_BUILD_ROS STREQUAL "AUTO")
    find_package(catkin QUIET COMPONENTS ${clfnav_ros_components})
  else()
    find_package(catkin REQUIRED COMPONENTS ${clfnav_ros_components})
  endif()
  if(catkin_FOUND)
    add_subdirectory(ros)
  else()
    message(STATUS "ROS node off (catkin with ${clfnav_ros_components} not found)")
  endif()
endif()

# Installation: headers, libraries and a relocatable CMake package.
install(DIRECTORY include/clfnav DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
include(CMakePackageConfigHelpers)
set(CLFNAV_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/clfnav)
install(EXPORT clfnavTargets NAMESPACE clfnav:: DESTINATION ${CLFNAV_CMAKE_DIR})
configure_package_config_file(cmake/clfnavConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/clfnavConfig.cmake INSTALL_DESTINATION ${CLFNAV_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/clfnavConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/clfnavConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/clfnavConfigVersion.cmake
        DESTINATION ${CLFNAV_CMAKE_DIR})

include(cmake/Packaging.cmake)
