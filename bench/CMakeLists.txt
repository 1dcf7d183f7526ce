find_package(benchmark REQUIRED)

add_executable(clf_bench clf_bench.cpp)
target_link_libraries(clf_bench PRIVATE clfnav::clf benchmark::benchmark)
clfnav_set_warnings(clf_bench)

add_executable(map_bench map_bench.cpp)
target_link_libraries(map_bench PRIVATE clfnav::map clfnav::worlds benchmark::benchmark)
clfnav_set_warnings(map_bench)

add_executable(reactive_bench reactive_bench.cpp)
target_link_libraries(reactive_bench PRIVATE clfnav::reactive benchmark::benchmark)
target_include_directories(reactive_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # support/wall_plan.hpp
clfnav_set_warnings(reactive_bench)

add_executable(planner_bench planner_bench.cpp)
target_link_libraries(planner_bench PRIVATE clfnav::planning clfnav::scenario benchmark::benchmark)
target_compile_definitions(planner_bench PRIVATE CLFNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
clfnav_set_warnings(planner_bench)

add_executable(global_bench global_bench.cpp)
target_link_libraries(global_bench PRIVATE clfnav::global clfnav::scenario benchmark::benchmark)
target_compile_definitions(global_bench PRIVATE CLFNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
clfnav_set_warnings(global_bench)

# The OMPL baseline comparison (only when Debian's libompl-dev is present).
find_package(ompl QUIET)
if(ompl_FOUND OR OMPL_FOUND)
  find_package(nlohmann_json 3 REQUIRED)
  add_executable(compare_ompl compare_ompl.cpp)
  target_include_directories(compare_ompl SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(compare_ompl PRIVATE clfnav::planning clfnav::global clfnav::scenario ${OMPL_LIBRARIES} nlohmann_json::nlohmann_json)
  target_compile_definitions(compare_ompl PRIVATE CLFNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  clfnav_set_warnings(compare_ompl)
else()
  message(STATUS "OMPL not found: bench/compare_ompl is not built")
endif()

add_executable(realtime_factor realtime_factor.cpp)
target_link_libraries(realtime_factor PRIVATE clfnav::system clfnav::scenario)
target_compile_definitions(realtime_factor PRIVATE CLFNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
clfnav_set_warnings(realtime_factor)
