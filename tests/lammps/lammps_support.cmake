# Helpers of the LAMMPS CLI tests (tests/lammps/cli_lammps*.cmake), included after
# tests/cli_support.cmake: lmp on an exported deck, and a Python check that must pass.
find_program(LMP lmp REQUIRED)

function(run_lmp deck)
  execute_process(COMMAND ${LMP} -in in.roughgas -log log.lammps -screen none WORKING_DIRECTORY ${deck}
                  RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    file(READ ${deck}/log.lammps log)
    message(FATAL_ERROR "lmp -in in.roughgas in ${deck} failed (${rc}):\n${log}")
  endif()
endfunction()

function(run_python label)
  run_command_ok("${label}" ${PYTHON} ${ARGN})
  message(STATUS "${stdout}")
endfunction()
