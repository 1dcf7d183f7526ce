find_package(GTest REQUIRED)

# Real maps that nobody on the project wrote (../shared/data beside the repo).
set(CLFNAV_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Folder of the shared real maps")
include(GoogleTest)

# Environment of every test: sanitizer settings (harmless without sanitizers).
set(CLFNAV_TEST_ENV
  "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0"
  "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")

# clfnav_add_test(module name): tests/<module>/<name>_test.cpp -> <module>_<name>_test
function(clfnav_add_test module name)
  set(target ${module}_${name}_test)
  add_executable(${target} ${module}/${name}_test.cpp)
  target_link_libraries(${target} PRIVATE ${ARGN} GTest::gtest_main GTest::gmock)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  clfnav_set_warnings(${target})
  target_compile_definitions(${target} PRIVATE
    CLFNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CLFNAV_SHARED_DATA_DIR="${CLFNAV_SHARED_DATA_DIR}")
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${module}
    ENVIRONMENT "${CLFNAV_TEST_ENV}")
endfunction()

clfnav_add_test(core angle clfnav::core)
clfnav_add_test(core random clfnav::core)
clfnav_add_test(core kinematics clfnav::core)
clfnav_add_test(core validate clfnav::core)
clfnav_add_test(core snapshot clfnav::core)
clfnav_add_test(clf clf clfnav::clf)
clfnav_add_test(clf claims clfnav::clf)
clfnav_add_test(clf rollout clfnav::clf)
clfnav_add_test(sim alip clfnav::sim)
clfnav_add_test(viz canvas clfnav::viz)
clfnav_add_test(map grid clfnav::map)
clfnav_add_test(map terrain clfnav::map)
clfnav_add_test(map raycast clfnav::map)
clfnav_add_test(map local_map clfnav::map)
clfnav_add_test(map segment clfnav::map)
clfnav_add_test(worlds worlds clfnav::worlds)
clfnav_add_test(global memory clfnav::global)
clfnav_add_test(global cost_to_go clfnav::global)
clfnav_add_test(io formats clfnav::io PNG::PNG)
clfnav_add_test(io scenario clfnav::io)
clfnav_add_test(planning planner clfnav::planning)
clfnav_add_test(planning escape clfnav::planning)
clfnav_add_test(reactive controller clfnav::reactive)
clfnav_add_test(reactive safety clfnav::reactive)
clfnav_add_test(reactive tracking clfnav::reactive clfnav::planning)
clfnav_add_test(mission subgoal clfnav::mission)
clfnav_add_test(mission intersections clfnav::mission clfnav::worlds)
clfnav_add_test(system lockstep clfnav::system clfnav::worlds)
clfnav_add_test(system components clfnav::system)
clfnav_add_test(system global_layer clfnav::system)
clfnav_add_test(system run_record clfnav::system nlohmann_json::nlohmann_json)
clfnav_add_test(system navigator clfnav::system Threads::Threads)
clfnav_add_test(runtime realtime clfnav::runtime)
clfnav_add_test(runtime udp clfnav::runtime)
clfnav_add_test(link wire clfnav::link)

if(CLFNAV_BUILD_APPS)
  add_test(NAME cli_steer
    COMMAND ${CMAKE_COMMAND} -DCLFNAV=$<TARGET_FILE:clfnav_cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_steer
            -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/steer_cli_test.cmake)
  set_tests_properties(cli_steer PROPERTIES LABELS apps ENVIRONMENT "${CLFNAV_TEST_ENV}")
  add_test(NAME cli_map
    COMMAND ${CMAKE_COMMAND} -DCLFNAV=$<TARGET_FILE:clfnav_cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_map
            -DSOURCE=${PROJECT_SOURCE_DIR} -DSHARED=${CLFNAV_SHARED_DATA_DIR}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/map_cli_test.cmake)
  set_tests_properties(cli_map PROPERTIES LABELS apps ENVIRONMENT "${CLFNAV_TEST_ENV}")
  add_test(NAME cli_plan
    COMMAND ${CMAKE_COMMAND} -DCLFNAV=$<TARGET_FILE:clfnav_cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_plan
            -DSOURCE=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/plan_cli_test.cmake)
  set_tests_properties(cli_plan PROPERTIES LABELS apps ENVIRONMENT "${CLFNAV_TEST_ENV}")
  add_test(NAME real_map_referees
    COMMAND ${CMAKE_COMMAND} -DCLFNAV=$<TARGET_FILE:clfnav_cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/real_map_referees
            -DSOURCE=${PROJECT_SOURCE_DIR} -DSHARED=${CLFNAV_SHARED_DATA_DIR}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/real_map_referees_test.cmake)
  set_tests_properties(real_map_referees PROPERTIES LABELS apps ENVIRONMENT "${CLFNAV_TEST_ENV}" TIMEOUT 900)
  add_test(NAME cli_simulate
    COMMAND ${CMAKE_COMMAND} -DCLFNAV=$<TARGET_FILE:clfnav_cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_simulate
            -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/simulate_cli_test.cmake)
  set_tests_properties(cli_simulate PROPERTIES LABELS apps ENVIRONMENT "${CLFNAV_TEST_ENV}" TIMEOUT 900)
  add_test(NAME cli_serve_robot
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/serve_robot_test.sh $<TARGET_FILE:clfnav_cli>
            ${PROJECT_SOURCE_DIR}/scenarios/turtlebot3_world.yaml ${CMAKE_CURRENT_BINARY_DIR}/cli_serve_robot)
  set_tests_properties(cli_serve_robot PROPERTIES LABELS apps ENVIRONMENT "${CLFNAV_TEST_ENV}" TIMEOUT 400)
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
