# Helpers of the CLI tests (tests/*/cli_*.cmake), included with ROUGHGAS set to the binary.

# A command that must succeed; its stdout and stderr are left in `stdout` and `stderr`.
function(run_command_ok label)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${label} failed (${rc}):\n${out}\n${err}")
  endif()
  set(stdout "${out}" PARENT_SCOPE)
  set(stderr "${err}" PARENT_SCOPE)
endfunction()

# A run of roughgas that must succeed, as run_command_ok.
function(run_ok label)
  run_command_ok("${label}" ${ROUGHGAS} ${ARGN})
  set(stdout "${stdout}" PARENT_SCOPE)
  set(stderr "${stderr}" PARENT_SCOPE)
endfunction()

# A run refused as bad input: exit status 2 and a message containing `expected_text`.
function(expect_status_2 expected_text)
  execute_process(COMMAND ${ROUGHGAS} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 2)
    message(FATAL_ERROR "expected exit status 2, got ${rc} for: ${ARGN}\n${err}")
  endif()
  string(FIND "${err}" "${expected_text}" pos)
  if(pos EQUAL -1)
    message(FATAL_ERROR "message for '${ARGN}' lacks '${expected_text}':\n${err}")
  endif()
endfunction()
