# End-to-end checks of `clfnav steer`: CSV header and content, PNG output,
# the figures, and one-line errors with exit status 2 on bad input.
# Run with -DCLFNAV=<path to clfnav> -DWORK=<scratch dir>.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})

include(${CMAKE_CURRENT_LIST_DIR}/cli_helpers.cmake)

# CSV to stdout with the exact header.
expect_ok(steer --pose 0,0,0.5 --target 4,2)
string(REGEX MATCH "^[^\n]*" header "${LAST_OUT}")
if(NOT header STREQUAL "t,x,y,theta,vx,vy,yaw_rate,r,delta,lyapunov")
  message(FATAL_ERROR "unexpected CSV header '${header}'")
endif()
string(REGEX MATCHALL "\n" lines "${LAST_OUT}")
list(LENGTH lines line_count)
if(line_count LESS 50)
  message(FATAL_ERROR "CSV has only ${line_count} lines")
endif()
# The last row is within the tolerance of the target (column r).
string(REGEX MATCH "[^\n]+\n$" last_row "${LAST_OUT}")
string(REPLACE "," ";" fields "${last_row}")
list(GET fields 7 last_r)
if(last_r GREATER 0.05)
  message(FATAL_ERROR "last r = ${last_r} > tolerance")
endif()

# CSV and PNG files, every model.
foreach(model kinematic stepped alip)
  expect_ok(steer --pose -3,1,2.0 --target 2,-1 --model ${model}
            --csv ${WORK}/${model}.csv --png ${WORK}/${model}.png)
  foreach(f ${WORK}/${model}.csv ${WORK}/${model}.png)
    if(NOT EXISTS ${f})
      message(FATAL_ERROR "missing ${f}")
    endif()
  endforeach()
endforeach()

# The paper's figures; the tool prints the written path.
expect_ok(steer --figure 5 --out ${WORK}/figs)
if(NOT EXISTS ${WORK}/figs/fig5.png OR NOT LAST_OUT MATCHES "fig5.png")
  message(FATAL_ERROR "fig5.png not written or path not printed: ${LAST_OUT}")
endif()
expect_ok(steer --figure 6 --out ${WORK}/figs)
if(NOT EXISTS ${WORK}/figs/fig6.png)
  message(FATAL_ERROR "fig6.png not written")
endif()

# Help describes options with units and defaults.
expect_ok(steer --help)
foreach(needle "--alpha" "default 10" "[m, m, rad]" "--model" "--tolerance")
  string(FIND "${LAST_OUT}" "${needle}" found)
  if(found EQUAL -1)
    message(FATAL_ERROR "steer --help lacks '${needle}'")
  endif()
endforeach()
expect_ok(--help)

# Bad input: one line naming the option and the value, exit status 2.
expect_usage_error("--alpha: 'abc'" steer --pose 0,0,0 --target 1,1 --alpha abc)
expect_usage_error("--alpha: 'nan'" steer --pose 0,0,0 --target 1,1 --alpha nan)
expect_usage_error("--alpha: -1" steer --pose 0,0,0 --target 1,1 --alpha -1)
expect_usage_error("--alpha: 0" steer --pose 0,0,0 --target 1,1 --alpha 0)
expect_usage_error("--pose: '1,2'" steer --pose 1,2 --target 1,1)
expect_usage_error("--pose: 'x'" steer --pose 1,x,0 --target 1,1)
expect_usage_error("--target: 'inf'" steer --pose 0,0,0 --target inf,1)
expect_usage_error("--pose" steer --target 1,1)
expect_usage_error("--alpha" steer --pose 0,0,0 --target 1,1 --alpha)
expect_usage_error("--model: 'car'" steer --pose 0,0,0 --target 1,1 --model car)
expect_usage_error("--figure: '7'" steer --figure 7)
expect_usage_error("--dt" steer --pose 0,0,0 --target 1,1 --dt 5)
expect_usage_error("--bogus" steer --bogus)
message(STATUS "steer CLI checks passed")
