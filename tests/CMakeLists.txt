find_package(GTest REQUIRED)

# Real maps that nobody on the project wrote (../shared/data beside the repo).
set(CLFNAV_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Folder of the shared real maps")
include(GoogleTest)

# Environment of every test: sanitizer settings (harmless without sanitizers).
set(CLFNAV_TEST_ENV
  "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0"
  "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")

# clfnav_add_tests(module LINK targets... TESTS names...): for each name,
# tests/<module>/<name>_test.cpp -> <module>_<name>_test, linked to the targets.
function(clfnav_add_tests module)
  cmake_parse_arguments(ARG "" "" "LINK;TESTS" ${ARGN})
  foreach(name IN LISTS ARG_TESTS)
    set(target ${module}_${name}_test)
    add_executable(${target} ${module}/${name}_test.cpp)
    target_link_libraries(${target} PRIVATE ${ARG_LINK} GTest::gtest_main GTest::gmock)
    target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    clfnav_set_warnings(${target})
    target_compile_definitions(${target} PRIVATE
      CLFNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      CLFNAV_SHARED_DATA_DIR="${CLFNAV_SHARED_DATA_DIR}")
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${module}
      ENVIRONMENT "${CLFNAV_TEST_ENV}")
  endforeach()
endfunction()

clfnav_add_tests(core LINK clfnav::core TESTS angle random kinematics validate snapshot fields history)
clfnav_add_tests(clf LINK clfnav::clf TESTS clf claims rollout law_properties)
clfnav_add_tests(sim LINK clfnav::sim TESTS alip)
clfnav_add_tests(viz LINK clfnav::viz TESTS canvas)
clfnav_add_tests(map LINK clfnav::map TESTS grid terrain raycast local_map incremental_map segment)
clfnav_add_tests(worlds LINK clfnav::worlds TESTS worlds movers)
clfnav_add_tests(global LINK clfnav::global TESTS memory cost_to_go)
clfnav_add_tests(io LINK clfnav::io PNG::PNG TESTS formats)
clfnav_add_tests(scenario LINK clfnav::scenario TESTS scenario parameters)
clfnav_add_tests(planning LINK clfnav::planning TESTS planner escape planner_properties movers)
clfnav_add_tests(reactive LINK clfnav::reactive TESTS controller safety)
clfnav_add_tests(reactive LINK clfnav::reactive clfnav::planning TESTS tracking)
clfnav_add_tests(mission LINK clfnav::mission TESTS subgoal)
clfnav_add_tests(mission LINK clfnav::mission clfnav::worlds TESTS intersections)
clfnav_add_tests(system LINK clfnav::system clfnav::worlds TESTS lockstep)
clfnav_add_tests(system LINK clfnav::system TESTS components global_layer track_filter)
clfnav_add_tests(system LINK clfnav::system nlohmann_json::nlohmann_json TESTS run_record)
clfnav_add_tests(system LINK clfnav::system Threads::Threads TESTS navigator)
clfnav_add_tests(runtime LINK clfnav::runtime TESTS realtime udp)
clfnav_add_tests(link LINK clfnav::link TESTS wire)

# clfnav_add_cli_test(name script [TIMEOUT seconds] [ARGS -Dvar=value...]): runs
# tests/apps/<script> (cmake -P) with CLFNAV, the tool, and WORK, a folder of its own.
function(clfnav_add_cli_test name script)
  cmake_parse_arguments(ARG "" "TIMEOUT" "ARGS" ${ARGN})
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} -DCLFNAV=$<TARGET_FILE:clfnav_cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/${name}
            ${ARG_ARGS} -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/${script})
  set_tests_properties(${name} PROPERTIES LABELS apps ENVIRONMENT "${CLFNAV_TEST_ENV}")
  if(ARG_TIMEOUT)
    set_tests_properties(${name} PROPERTIES TIMEOUT ${ARG_TIMEOUT})
  endif()
endfunction()

if(CLFNAV_BUILD_APPS)
  clfnav_add_cli_test(cli_steer steer_cli_test.cmake)
  clfnav_add_cli_test(cli_map map_cli_test.cmake
    ARGS -DSOURCE=${PROJECT_SOURCE_DIR} -DSHARED=${CLFNAV_SHARED_DATA_DIR})
  clfnav_add_cli_test(cli_plan plan_cli_test.cmake ARGS -DSOURCE=${PROJECT_SOURCE_DIR})
  clfnav_add_cli_test(real_map_referees real_map_referees_test.cmake TIMEOUT 900
    ARGS -DSOURCE=${PROJECT_SOURCE_DIR} -DSHARED=${CLFNAV_SHARED_DATA_DIR})
  add_test(NAME check_real_maps_yaml
    COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/apps/check_real_maps_yaml_test.py ${PROJECT_SOURCE_DIR})
  set_tests_properties(check_real_maps_yaml PROPERTIES LABELS apps)
  clfnav_add_cli_test(cli_simulate simulate_cli_test.cmake TIMEOUT 900)
  clfnav_add_cli_test(cli_progress progress_cli_test.cmake TIMEOUT 600)
  add_test(NAME cli_serve_robot
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/serve_robot_test.sh $<TARGET_FILE:clfnav_cli>
            ${PROJECT_SOURCE_DIR}/scenarios/turtlebot3_world.yaml ${CMAKE_CURRENT_BINARY_DIR}/cli_serve_robot)
  set_tests_properties(cli_serve_robot PROPERTIES LABELS apps ENVIRONMENT "${CLFNAV_TEST_ENV}" TIMEOUT 400)
  add_test(NAME cli_serve_robot_authenticated
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/serve_robot_test.sh $<TARGET_FILE:clfnav_cli>
            ${PROJECT_SOURCE_DIR}/scenarios/turtlebot3_world.yaml
            ${CMAKE_CURRENT_BINARY_DIR}/cli_serve_robot_authenticated key)
  set_tests_properties(cli_serve_robot_authenticated PROPERTIES LABELS apps
                       ENVIRONMENT "${CLFNAV_TEST_ENV}" TIMEOUT 400)
endif()

# Installs the tree into a scratch prefix and builds a consumer project
# against it with find_package(clfnav). Skipped under sanitizers (the
# consumer would need the same flags).
if(NOT CLFNAV_SANITIZE)
  add_test(NAME install_consumer
    COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBUILD_DIR=${PROJECT_BINARY_DIR}
            -DWORK=${CMAKE_CURRENT_BINARY_DIR}/install_consumer -DGENERATOR=${CMAKE_GENERATOR}
            -DCXX=${CMAKE_CXX_COMPILER}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/install/install_consumer_test.cmake)
  set_tests_properties(install_consumer PROPERTIES LABELS install TIMEOUT 600)
endif()

# The fault-injecting relay of the UDP soak test (scripts/soak_udp.sh).
if(CLFNAV_BUILD_APPS)
  find_package(CLI11 REQUIRED)
  add_executable(udp_chaos soak/udp_chaos.cpp)
  target_link_libraries(udp_chaos PRIVATE clfnav::runtime CLI11::CLI11)
  clfnav_set_warnings(udp_chaos)
  # A 40 s soak in real time; not under sanitizers, whose slowdown is not
  # the load the soak is about (the UDP tests run under them).
  if(NOT CLFNAV_SANITIZE)
    add_test(NAME udp_soak
      COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/soak_udp.sh 40 ${PROJECT_BINARY_DIR})
    set_tests_properties(udp_soak PROPERTIES LABELS apps TIMEOUT 400)
  endif()
endif()
