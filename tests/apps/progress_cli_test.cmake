# `clfnav --version`, and the progress of `suite` and `simulate` in its
# non-terminal form (ctest's stderr is a pipe): plain lines, a final line,
# nothing with --quiet. Run with -DCLFNAV=<clfnav> -DWORK=<scratch>.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK}/scenarios)
include(${CMAKE_CURRENT_LIST_DIR}/cli_helpers.cmake)

function(expect_match text regex what)
  if(NOT text MATCHES "${regex}")
    message(FATAL_ERROR "${what}: '${text}' does not match '${regex}'")
  endif()
endfunction()

expect_ok(--version)
expect_match("${LAST_OUT}" "^clfnav [0-9]+\\.[0-9]+\\.[0-9]+ \\(commit ([0-9a-f]+(-dirty)?|unknown)\\)\n$" "--version")

# Two small rooms: a plain line per finished run with --progress-every 0.
foreach(k 1 2)
  file(WRITE ${WORK}/scenarios/room${k}.yaml
       "world:\n  generator: indoor_lab\n  params: {size_x: 8, size_y: 6, boxes: 2, holes: 0}\nseed: ${k}\ntime_limit: 120\n")
endforeach()
expect_ok(suite ${WORK}/scenarios --out ${WORK}/suite --progress-every 0)
expect_match("${LAST_ERR}" "suite: 1/2 runs done, [0-9]+ failed, [0-9:]+ s? ?elapsed, about [^\n]+ left \\(last: room[12] seed [12]\\)\n"
             "suite progress")
expect_match("${LAST_ERR}" "suite: 2/2 runs done" "suite progress")
expect_match("${LAST_ERR}" "suite: 2 runs in [^\n]+, 0 failed\n$" "suite's last line")
string(ASCII 27 escape)
string(FIND "${LAST_ERR}" "${escape}" has_escape)
string(FIND "${LAST_ERR}" "\r" has_return)
if(NOT has_escape EQUAL -1 OR NOT has_return EQUAL -1)
  message(FATAL_ERROR "the non-terminal form has terminal controls: '${LAST_ERR}'")
endif()
# A period longer than the suite: only the last line.
expect_ok(suite ${WORK}/scenarios --out ${WORK}/suite --progress-every 3600)
expect_match("${LAST_ERR}" "^suite: 2 runs in [^\n]+, 0 failed\n$" "suite, a long period")
expect_ok(suite ${WORK}/scenarios --out ${WORK}/suite --quiet)
if(NOT LAST_ERR STREQUAL "")
  message(FATAL_ERROR "suite --quiet printed: '${LAST_ERR}'")
endif()

# simulate: the simulated time and the goals, once per simulated second.
expect_ok(simulate ${WORK}/scenarios/room1.yaml --out ${WORK}/sim --progress-every 0)
expect_match("${LAST_ERR}" "simulate: simulated 1 s of at most 2:00, 0 of 1 goals reached, [^\n]+ wall time\n"
             "simulate progress")
expect_ok(simulate ${WORK}/scenarios/room1.yaml --out ${WORK}/sim --quiet --progress-every 0)
if(NOT LAST_ERR STREQUAL "")
  message(FATAL_ERROR "simulate --quiet printed: '${LAST_ERR}'")
endif()
# A real-time run shows its wall time and goals too (from a thread of its own);
# this one times out after 2 s (exit 3), which does not matter here.
file(WRITE ${WORK}/short.yaml
     "world:\n  generator: indoor_lab\n  params: {size_x: 8, size_y: 6, boxes: 2, holes: 0}\nseed: 1\ntime_limit: 2\n")
execute_process(COMMAND ${CLFNAV} simulate ${WORK}/short.yaml --realtime --out ${WORK}/rt
                        --progress-every 0 RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
expect_match("${err}" "simulate: simulated [0-9]+ s of at most 2 s, 0 of 1 goals reached, [^\n]+ wall time\n"
             "simulate --realtime progress")
expect_usage_error("--progress-every" simulate ${WORK}/scenarios/room1.yaml --progress-every -1)

# Every summary.json names the code that made it.
file(READ ${WORK}/sim/summary.json s)
string(JSON version GET "${s}" clfnav version)
string(JSON commit GET "${s}" clfnav commit)
expect_match("${LAST_OUT}${version} (commit ${commit})" "[0-9]+\\.[0-9]+\\.[0-9]+ \\(commit " "summary.json's clfnav")
execute_process(COMMAND ${CLFNAV} --version OUTPUT_VARIABLE v)
if(NOT v STREQUAL "clfnav ${version} (commit ${commit})\n")
  message(FATAL_ERROR "summary.json says ${version} ${commit}, --version '${v}'")
endif()
