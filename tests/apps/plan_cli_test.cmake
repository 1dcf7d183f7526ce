# End-to-end checks of `clfnav plan`.
# Run with -DCLFNAV=<clfnav> -DWORK=<scratch> -DSOURCE=<repo>.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
include(${CMAKE_CURRENT_LIST_DIR}/cli_helpers.cmake)

# A deterministic plan with every documented JSON field.
expect_ok(plan ${SOURCE}/scenarios/indoor_cluttered_a.yaml --iterations 1500 --seed 3
          --json ${WORK}/a.json --png ${WORK}/a.png)
file(READ ${WORK}/a.json a)
expect_json_fields("${a}" "plan JSON" status reason cost distance_cost traversability_cost iterations
                   tree_size time_to_first_solution_s cost_history wayposes seed)
string(JSON status GET "${a}" status)
string(JSON iterations GET "${a}" iterations)
string(JSON n_wayposes LENGTH "${a}" wayposes)
if(NOT status STREQUAL "exact" OR NOT iterations EQUAL 1500 OR n_wayposes LESS 2)
  message(FATAL_ERROR "unexpected plan: ${a}")
endif()
if(NOT EXISTS ${WORK}/a.png)
  message(FATAL_ERROR "no plan picture")
endif()
# Same seed and iterations: the same plan (apart from wall-clock fields).
expect_ok(plan ${SOURCE}/scenarios/indoor_cluttered_a.yaml --iterations 1500 --seed 3 --json ${WORK}/b.json)
file(READ ${WORK}/b.json b)
string(JSON cost_a GET "${a}" cost)
string(JSON cost_b GET "${b}" cost)
string(JSON w_a GET "${a}" wayposes)
string(JSON w_b GET "${b}" wayposes)
if(NOT cost_a STREQUAL cost_b OR NOT w_a STREQUAL w_b)
  message(FATAL_ERROR "same seed gave different plans: ${cost_a} vs ${cost_b}")
endif()

# A start in collision: status and reason in the JSON and on stderr, exit 3.
file(WRITE ${WORK}/blocked.yaml "world: {generator: four_block_loop}\nstart: [-10, 2, 0]\ngoal: [0, 0]\nmission: go_to_goal\n")
execute_process(COMMAND ${CLFNAV} plan ${WORK}/blocked.yaml --iterations 10 --json ${WORK}/blocked.json
                RESULT_VARIABLE rc ERROR_VARIABLE err)
file(READ ${WORK}/blocked.json blocked)
string(JSON status GET "${blocked}" status)
if(NOT rc EQUAL 3 OR NOT status STREQUAL "start_in_collision" OR NOT err MATCHES "start_in_collision: start")
  message(FATAL_ERROR "blocked start: rc ${rc}, status ${status}, stderr ${err}")
endif()

# Bad usage: exit 2.
expect_usage_error("--time-budget and --iterations" plan ${SOURCE}/scenarios/wave_field.yaml --iterations 5 --time-budget 1)
expect_usage_error("--iterations: '0'" plan ${SOURCE}/scenarios/wave_field.yaml --iterations 0)
expect_usage_error("--time-budget: -1" plan ${SOURCE}/scenarios/wave_field.yaml --time-budget -1)
expect_usage_error("planner.kappa" plan ${SOURCE}/scenarios/wave_field.yaml --set planner.kappa=-2)
expect_usage_error("--set: 'kappa'" plan ${SOURCE}/scenarios/wave_field.yaml --set kappa)
message(STATUS "plan CLI checks passed")

# One goal logic for every verb: the first planning cycle of every scenario in
# scenarios/ (the goal, or the sub-goal of the global layer or the branch of a
# turn mission) gives an exact plan; scenes whose clipped straight-line goal
# lands in a wall (plus_corridors_turn_left, spiral_maze) included.
file(GLOB every_scenario ${SOURCE}/scenarios/*.yaml)
foreach(s IN LISTS every_scenario)
  get_filename_component(stem ${s} NAME_WE)
  expect_ok(plan ${s} --iterations 2000 --json ${WORK}/every_${stem}.json)
  file(READ ${WORK}/every_${stem}.json j)
  string(JSON status GET "${j}" status)
  if(NOT status STREQUAL "exact")
    message(FATAL_ERROR "clfnav plan ${stem}: status ${status}, expected exact")
  endif()
endforeach()
