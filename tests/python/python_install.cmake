# `cmake --install` into a fresh prefix, and the module imported from there by Debian's Python
# outside the build tree: a short run of drop57 through the installed module and the installed CLI.
# -DBUILD=build folder -DPREFIX=install prefix -DPYTHON=python -DMODULE_DIR=prefix-relative module folder
# -DSOURCE=project root
include(${CMAKE_CURRENT_LIST_DIR}/../cli_support.cmake)
file(REMOVE_RECURSE ${PREFIX})
run_command_ok("cmake --install" ${CMAKE_COMMAND} --install ${BUILD} --prefix ${PREFIX})
foreach(installed bin/roughgas ${MODULE_DIR})
  if(NOT EXISTS ${PREFIX}/${installed})
    message(FATAL_ERROR "cmake --install left no ${PREFIX}/${installed}")
  endif()
endforeach()
set(check [=[
import os, sys
import roughgas
prefix = os.path.realpath(sys.argv[1])
assert os.path.realpath(roughgas.__file__).startswith(prefix), roughgas.__file__
s = roughgas.Scenario.load(sys.argv[2], set={"run.duration": 0.5, "run.samples": 5, "output.histogram_times": []})
r = roughgas.run(s, model="theory")
assert r.time.size == 5 and r.translational_energy[-1] < r.translational_energy[0]
print("imported", roughgas.__file__)
]=])
execute_process(COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${PREFIX}/${MODULE_DIR} PYTHONDONTWRITEBYTECODE=1
                        ${PYTHON} -c "${check}" ${PREFIX} ${SOURCE}/data/scenarios/drop57.toml
                WORKING_DIRECTORY ${PREFIX} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the installed module does not import and run (${rc}):\n${out}\n${err}")
endif()
run_command_ok("installed roughgas --version" ${PREFIX}/bin/roughgas --version)
message(STATUS "${out}")
