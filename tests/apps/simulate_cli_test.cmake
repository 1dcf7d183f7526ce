# End-to-end check of `clfnav simulate` on a small cluttered room.
# Run with -DCLFNAV=<clfnav> -DWORK=<scratch>.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
include(${CMAKE_CURRENT_LIST_DIR}/cli_helpers.cmake)

file(WRITE ${WORK}/room.yaml "world:\n  generator: indoor_lab\n  params: {size_x: 9, size_y: 6, boxes: 4, holes: 1}\nseed: 5\ntime_limit: 200\n")
expect_ok(simulate ${WORK}/room.yaml --out ${WORK}/out --animate)
foreach(f summary.json trajectory.csv commands.csv run.png commands.png run.mp4)
  if(NOT EXISTS ${WORK}/out/${f})
    message(FATAL_ERROR "simulate did not write ${f}")
  endif()
endforeach()
file(READ ${WORK}/out/summary.json s)
# The run record's keys (docs/run_record.md).
expect_json_fields("${s}" "summary.json" scenario seed mode status reason reached_goal mission_completed
                   goals goals_reached time_s wall_time_s distance_travelled_m collisions min_clearance_m
                   planner_cycles planner_cycle_ms planner_iterations planner_statuses reactive_ticks
                   reactive_tick_us reactive_jitter_us reactive_period_us reactive_missed_deadlines
                   stop_commands max_abs_dvx max_abs_dvy max_abs_dyaw_rate waypose_switch_jumps
                   stop_and_go_events global link)
string(JSON status GET "${s}" status)
string(JSON collisions GET "${s}" collisions)
string(JSON mode GET "${s}" mode)
string(JSON jitter TYPE "${s}" reactive_jitter_us)
string(JSON link TYPE "${s}" link)
if(NOT status STREQUAL "completed" OR NOT collisions EQUAL 0 OR NOT mode STREQUAL "lockstep"
   OR NOT jitter STREQUAL "NULL" OR NOT link STREQUAL "NULL")
  message(FATAL_ERROR "room run: ${s}")
endif()
# The global layer's record: memory, recoveries (count, back-outs, time, reasons, list).
string(JSON global GET "${s}" global)
expect_json_fields("${global}" "summary.json global" prior_map memory_cells memory_resolution_m
                   memory_seen_fraction recoveries)
string(JSON recoveries GET "${global}" recoveries)
expect_json_fields("${recoveries}" "summary.json global.recoveries" count backouts time_s reasons list)
string(JSON seen GET "${global}" memory_seen_fraction)
if(NOT seen GREATER 0.0 OR seen GREATER 1.0)
  message(FATAL_ERROR "memory_seen_fraction ${seen} is not in (0, 1]")
endif()
# With the global layer off there is no global record.
expect_ok(simulate ${WORK}/room.yaml --out ${WORK}/off --set global.enabled=false)
file(READ ${WORK}/off/summary.json off)
string(JSON off_global TYPE "${off}" global)
if(NOT off_global STREQUAL "NULL")
  message(FATAL_ERROR "global layer off, yet summary.json global is ${off_global}")
endif()
file(STRINGS ${WORK}/out/commands.csv header LIMIT_COUNT 1)
if(NOT header STREQUAL "t,vx,vy,yaw_rate,state")
  message(FATAL_ERROR "commands.csv header: ${header}")
endif()

# Faults: a goal inside an obstacle, and an unsupported mission.
file(WRITE ${WORK}/bad_goal.yaml "world:\n  generator: four_block_loop\nstart: [-10, 0, 0]\ngoal: [-10, 2]\n")
execute_process(COMMAND ${CLFNAV} simulate ${WORK}/bad_goal.yaml --out ${WORK}/bad RESULT_VARIABLE rc ERROR_VARIABLE err)
file(READ ${WORK}/bad/summary.json bad)
string(JSON status GET "${bad}" status)
if(NOT rc EQUAL 3 OR NOT status STREQUAL "invalid" OR NOT err MATCHES "in collision")
  message(FATAL_ERROR "bad goal: rc ${rc}, ${status}, ${err}")
endif()
file(WRITE ${WORK}/flat.csv "0,0,0,0\n0,0,0,0\n0,0,0,0\n0,0,0,0\n")
file(WRITE ${WORK}/turn_no_goal.yaml "world: {file: flat.csv, resolution: 1}\nstart: [1, 1, 0]\nmission: turn_left\n")
expect_usage_error("needs checkpoint goals" simulate ${WORK}/turn_no_goal.yaml --out ${WORK}/t)
message(STATUS "simulate CLI checks passed")

# Real time: threads at their rates in wall time, jitter in the summary.
file(WRITE ${WORK}/small.yaml "world:\n  generator: indoor_lab\n  params: {size_x: 5, size_y: 4, boxes: 1, holes: 0}\nseed: 3\ntime_limit: 60\nclf: {k_r2: 1.0}\n")
expect_ok(simulate ${WORK}/small.yaml --realtime --out ${WORK}/rt)
file(READ ${WORK}/rt/summary.json rt)
expect_json_fields("${rt}" "realtime summary.json" mode reactive_jitter_us reactive_period_us
                   reactive_missed_deadlines planner_statuses)
string(JSON mode GET "${rt}" mode)
string(JSON status GET "${rt}" status)
string(JSON period GET "${rt}" reactive_period_us median)
if(NOT mode STREQUAL "realtime" OR NOT status STREQUAL "completed" OR period LESS 2500 OR period GREATER 4200)
  message(FATAL_ERROR "realtime run: ${rt}")
endif()
message(STATUS "simulate --realtime checks passed")

# serve / robot: bad addresses and options are usage errors.
expect_usage_error("--bind" serve ${WORK}/room.yaml --bind nowhere)
expect_usage_error("port" robot ${WORK}/room.yaml --peer 127.0.0.1:99999)
expect_usage_error("--rate" robot ${WORK}/room.yaml --rate 0)

# `clfnav suite` over a folder: one room (two seeds) and one run it cannot start
# (a turn mission without checkpoints), which is reported, not counted.
file(MAKE_DIRECTORY ${WORK}/suite_in)
file(COPY ${WORK}/room.yaml DESTINATION ${WORK}/suite_in)
file(COPY ${WORK}/flat.csv DESTINATION ${WORK}/suite_in)
file(COPY ${WORK}/turn_no_goal.yaml DESTINATION ${WORK}/suite_in)
expect_ok(suite ${WORK}/suite_in --out ${WORK}/suite_out --jobs 2 --seeds 2)
file(READ ${WORK}/suite_out/suite.json suite)
string(JSON runs LENGTH "${suite}" runs)
string(JSON completed GET "${suite}" completed_runs)
string(JSON supported GET "${suite}" supported_runs)
if(NOT runs EQUAL 4 OR NOT completed EQUAL 2 OR NOT supported EQUAL 2)
  message(FATAL_ERROR "suite: ${suite}")
endif()
if(NOT EXISTS ${WORK}/suite_out/suite.md OR NOT EXISTS ${WORK}/suite_out/room_seed6/run.png)
  message(FATAL_ERROR "suite outputs missing")
endif()
expect_usage_error("--jobs" suite ${WORK}/suite_in --jobs 0)
expect_usage_error("no .yaml" suite ${WORK}/out)
message(STATUS "suite CLI checks passed")
