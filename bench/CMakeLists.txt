find_package(benchmark REQUIRED)

add_executable(clf_bench clf_bench.cpp)
target_link_libraries(clf_bench PRIVATE clfnav::clf benchmark::benchmark)
clfnav_set_warnings(clf_bench)

add_executable(map_bench map_bench.cpp)
target_link_libraries(map_bench PRIVATE clfnav::map benchmark::benchmark)
clfnav_set_warnings(map_bench)

add_executable(planner_bench planner_bench.cpp)
target_link_libraries(planner_bench PRIVATE clfnav::planning clfnav::io benchmark::benchmark)
target_compile_definitions(planner_bench PRIVATE CLFNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
clfnav_set_warnings(planner_bench)
