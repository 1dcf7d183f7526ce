# Real maps checked by referees that know nothing of clfnav: four missions
# of scenarios/ (the Berlin U-pocket and tight start, the warehouse dead end,
# the turtlebot3 pillar gaps that need the planner's route samples) run by `clfnav
# suite`, then scripts/check_real_maps.py runs shared/tools/footprint_optimum.py
# and true_clearance.py on them: completed, distance <= 1.3 x the disc robot's
# shortest path, no trajectory disc overlapping an occupied cell.
# Run with -DCLFNAV=<clfnav> -DWORK=<scratch> -DSOURCE=<repo> -DSHARED=<shared data>.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK}/in)
include(${CMAKE_CURRENT_LIST_DIR}/cli_helpers.cmake)
get_filename_component(shared_root ${SHARED} DIRECTORY)
if(NOT EXISTS ${shared_root}/tools/footprint_optimum.py)
  message(FATAL_ERROR "referees not found in ${shared_root}/tools")
endif()
foreach(name real_berlin_u_pocket real_berlin_tight_start real_warehouse_dead_end
             real_turtlebot3_diagonal)
  file(READ ${SOURCE}/scenarios/${name}.yaml text)
  string(REPLACE "../../shared/data" "${SHARED}" text "${text}")
  file(WRITE ${WORK}/in/${name}.yaml "${text}")
endforeach()
execute_process(COMMAND ${CLFNAV} suite ${WORK}/in --out ${WORK}/out --seeds 2 --jobs 2
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "clfnav suite: exit ${rc}\n${out}\n${err}")
endif()
find_program(PYTHON3 python3 REQUIRED)
execute_process(COMMAND ${PYTHON3} ${SOURCE}/scripts/check_real_maps.py ${WORK}/out
                        --scenarios ${WORK}/in --referees ${shared_root}/tools
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "check_real_maps.py: exit ${rc}\n${err}")
endif()
if(NOT out MATCHES "8 of 8 real-map runs pass")
  message(FATAL_ERROR "expected 8 passing real-map runs")
endif()
