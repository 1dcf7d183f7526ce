# Shared helpers of the CLI tests: run clfnav (${CLFNAV}) and check the outcome.

# expect_ok(args...): exit 0; LAST_OUT and LAST_ERR are its stdout and stderr.
function(expect_ok)
  execute_process(COMMAND ${CLFNAV} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "clfnav ${ARGN}: exit ${rc}, stderr: ${err}")
  endif()
  set(LAST_OUT "${out}" PARENT_SCOPE)
  set(LAST_ERR "${err}" PARENT_SCOPE)
endfunction()

# expect_usage_error(<substring of stderr> args...): exit 2, one line naming it.
function(expect_usage_error needle)
  execute_process(COMMAND ${CLFNAV} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 2)
    message(FATAL_ERROR "clfnav ${ARGN}: expected exit 2, got ${rc} (stderr: ${err})")
  endif()
  string(FIND "${err}" "${needle}" found)
  if(found EQUAL -1)
    message(FATAL_ERROR "clfnav ${ARGN}: stderr '${err}' does not mention '${needle}'")
  endif()
  string(STRIP "${err}" stripped)
  string(FIND "${stripped}" "\n" newline)
  if(NOT newline EQUAL -1)
    message(FATAL_ERROR "clfnav ${ARGN}: error is more than one line: '${err}'")
  endif()
endfunction()


# expect_json_fields(<json text> <what> field...): every field is present.
function(expect_json_fields json what)
  foreach(field ${ARGN})
    string(JSON type ERROR_VARIABLE missing TYPE "${json}" ${field})
    if(missing)
      message(FATAL_ERROR "${what} lacks '${field}': ${json}")
    endif()
  endforeach()
endfunction()
