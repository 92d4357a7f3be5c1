# `roughgas ensemble` and the ensemble runner across MPI ranks (core/ensemble.hpp): the mean and
# standard error against numpy, realization k against `roughgas run --realization k`, the file
# under mpirun -np 1 and -np 2 against the one without mpirun (h5diff, bit for bit), compare
# under mpirun against compare without, and bad input refused with status 2. MPIEXEC empty: a
# build without MPI, whose runner is this process's threads only.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
include(${SOURCE}/tests/cli_support.cmake)
find_program(H5DIFF h5diff REQUIRED)

set(scenario ${SOURCE}/data/scenarios/drop57.toml)
set(dem_short --set run.duration=0.3 --set output.histogram_times=[0.1])

# Two files (or an object of each) the same bit for bit.
function(expect_same label first second)
  execute_process(COMMAND ${H5DIFF} ${first} ${second} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${label}: h5diff ${first} ${second} ${ARGN} differ (${rc}):\n${out}")
  endif()
endfunction()

function(check_ensemble file count)
  execute_process(COMMAND ${PYTHON} ${SOURCE}/tests/cli/check_ensemble.py ${file} ${count}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc EQUAL 2)
    message(WARNING "h5py not available: the statistics of ${file} not checked")
  elseif(NOT rc EQUAL 0)
    message(FATAL_ERROR "ensemble check of ${file} failed:\n${out}\n${err}")
  endif()
endfunction()

set(ens ${WORK}/edmd.h5)
run_ok("roughgas ensemble" ensemble ${scenario} --model edmd --realizations 4 -o ${ens})
string(FIND "${stdout}" "4 realizations" pos)
if(pos EQUAL -1)
  message(FATAL_ERROR "the ensemble does not report its realizations:\n${stdout}")
endif()
check_ensemble(${ens} 4)
foreach(k 0 3)
  run_ok("roughgas run --realization ${k}" run -q --model edmd ${scenario} --realization ${k} -o ${WORK}/run${k}.h5)
  expect_same("EDMD realization ${k} against run" ${WORK}/run${k}.h5 ${ens} /observables /realizations/${k}/observables)
endforeach()

# The DEM's and the theory's realizations through the same runner (the theory runs once).
run_ok("roughgas ensemble --model dem" ensemble -q ${scenario} --model dem --realizations 2 -o ${WORK}/dem.h5
       ${dem_short})
check_ensemble(${WORK}/dem.h5 2)
run_ok("roughgas run --model dem" run -q --model dem ${scenario} --realization 1 -o ${WORK}/dem1.h5
       ${dem_short})
expect_same("DEM realization 1 against run" ${WORK}/dem1.h5 ${WORK}/dem.h5 /observables /realizations/1/observables)
run_ok("roughgas ensemble --model theory" ensemble ${scenario} --model theory --realizations 3 -o ${WORK}/theory.h5)
string(FIND "${stdout}" "theory is deterministic" pos)
if(pos EQUAL -1)
  message(FATAL_ERROR "the theory's ensemble does not say it ran once:\n${stdout}")
endif()
check_ensemble(${WORK}/theory.h5 1)

expect_status_2("--realizations: 0: allowed an integer in [1, 100000]" ensemble ${scenario} --realizations 0
                -o ${WORK}/bad.h5)
expect_status_2("--model" ensemble ${scenario} --model lmp -o ${WORK}/bad.h5)
expect_status_2("contact.normal_restitution" ensemble ${scenario} --set contact.normal_restitution=1.3
                -o ${WORK}/bad.h5)
if(EXISTS ${WORK}/bad.h5)
  message(FATAL_ERROR "a refused ensemble left an output file")
endif()

if(NOT MPIEXEC)
  message(STATUS "roughgas built without MPI: the runs under mpirun are skipped")
  return()
endif()
# CI runs as root; two ranks on however many cores. Shared memory without cross-memory attach,
# which containers without ptrace rights refuse.
set(ENV{OMPI_MCA_btl_vader_single_copy_mechanism} none)
set(mpirun ${MPIEXEC} --allow-run-as-root --oversubscribe -np)
foreach(np 1 2)
  set(out ${WORK}/edmd_np${np}.h5)
  execute_process(COMMAND ${mpirun} ${np} ${ROUGHGAS} ensemble ${scenario} --model edmd --realizations 4 -o ${out}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "mpirun -np ${np} roughgas ensemble failed (${rc}):\n${stdout}\n${stderr}")
  endif()
  expect_same("mpirun -np ${np} against one process" ${ens} ${out})
  # Rank 0 alone prints, and writes: one summary, no other rank's temporary file.
  string(REGEX MATCHALL "wrote " wrote "${stdout}")
  list(LENGTH wrote times)
  string(FIND "${stdout}" "on ${np} process" pos)
  if(NOT times EQUAL 1 OR pos EQUAL -1)
    message(FATAL_ERROR "mpirun -np ${np}: expected one summary naming ${np} processes:\n${stdout}")
  endif()
endforeach()
file(GLOB leftovers ${WORK}/*.partial-*)
if(leftovers)
  message(FATAL_ERROR "temporary files left behind: ${leftovers}")
endif()

# compare through the same runner: 3 realizations over 2 ranks (2 on rank 0, 1 on rank 1).
set(compare_args compare ${scenario} --models theory,edmd --realizations 3 -q)
run_ok("roughgas compare" ${compare_args} -o ${WORK}/compare)
execute_process(COMMAND ${mpirun} 2 ${ROUGHGAS} ${compare_args} -o ${WORK}/compare_np2 RESULT_VARIABLE rc
                OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "mpirun -np 2 roughgas compare failed (${rc}):\n${out}\n${err}")
endif()
expect_same("compare under mpirun -np 2" ${WORK}/compare/results.h5 ${WORK}/compare_np2/results.h5)
file(READ ${WORK}/compare/summary.json one)
file(READ ${WORK}/compare_np2/summary.json two)
if(NOT one STREQUAL two)
  message(FATAL_ERROR "compare's summary.json under mpirun -np 2 differs from one process's")
endif()

# Bad input under mpirun: status 2, the message once.
execute_process(COMMAND ${mpirun} 2 ${ROUGHGAS} ensemble ${scenario} --realizations 0 -o ${WORK}/bad.h5
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(REGEX MATCHALL "allowed an integer" said "${err}")
list(LENGTH said times)
if(NOT rc EQUAL 2 OR NOT times EQUAL 1)
  message(FATAL_ERROR "bad input under mpirun -np 2: expected status 2 and one message, got ${rc}:\n${err}")
endif()
