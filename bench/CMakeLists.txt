find_package(benchmark REQUIRED)

add_executable(clf_bench clf_bench.cpp)
target_link_libraries(clf_bench PRIVATE clfnav::clf benchmark::benchmark)
clfnav_set_warnings(clf_bench)

add_executable(map_bench map_bench.cpp)
target_link_libraries(map_bench PRIVATE clfnav::map benchmark::benchmark)
clfnav_set_warnings(map_bench)
