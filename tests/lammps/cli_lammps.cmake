# The round trip of the LAMMPS export as a user meets it (Debian's lmp on PATH): export lammps
# writes a deck that lmp runs in its folder, import lammps reads it into the H5MD layout of run
# (the same t = 0 as the DEM's run of the same realization), compare overlays it on the DEM; what
# LAMMPS cannot express and a missing lmp are refused with status 2.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
include(${SOURCE}/tests/cli_support.cmake)
include(${SOURCE}/tests/lammps/lammps_support.cmake)

set(scenario ${SOURCE}/data/scenarios/drop57.toml)
set(short --set run.duration=0.5 --set particles.moment_of_inertia=2.744e-6 --set output.histogram_times=[0.25])
set(deck ${WORK}/deck)
run_ok("export lammps" export lammps ${scenario} -o ${deck} ${short} --realization 1)
run_lmp(${deck})
run_ok("import lammps" import lammps ${deck} -o ${WORK}/lammps.h5)
run_ok("run --model dem" run --model dem ${scenario} -o ${WORK}/dem.h5 ${short} --realization 1 -q)
execute_process(
  COMMAND ${PYTHON} -c "
import h5py, sys
l, d = h5py.File(sys.argv[1]), h5py.File(sys.argv[2])
for name in ('translational_energy', 'rotational_energy', 'translational_energy_components', 'collisions_particle', 'collisions_wall'):
    assert l['observables/' + name + '/value'].shape == d['observables/' + name + '/value'].shape, name
for name in ('translational_energy', 'rotational_energy'):
    a, b = l['observables/' + name + '/value'][0], d['observables/' + name + '/value'][0]
    assert abs(a - b) <= 1e-12 * b, (name, a, b)
assert l['observables/collisions_wall/value'][-1] > 0, 'no wall collision in 0.5 s'
assert l['collisions/time'].shape[0] > 0
assert l['parameters'].attrs['model'] == b'lammps' or l['parameters'].attrs['model'] == 'lammps'
" ${WORK}/lammps.h5 ${WORK}/dem.h5 RESULT_VARIABLE rc OUTPUT_VARIABLE pyout ERROR_VARIABLE pyerr)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the imported run does not match the DEM's layout and start:\n${pyout}\n${pyerr}")
endif()

run_ok("compare --models dem,lammps" compare ${scenario} --models dem,lammps --realizations 2 -o ${WORK}/compare
       ${short} -q)
if(NOT EXISTS ${WORK}/compare/report.md)
  message(FATAL_ERROR "compare --models dem,lammps wrote no report")
endif()
file(READ ${WORK}/compare/summary.json summary)
string(FIND "${summary}" "lammps" pos)
if(pos EQUAL -1)
  message(FATAL_ERROR "compare's summary has no lammps model:\n${summary}")
endif()

expect_status_2("effects.air_drag_quadratic" export lammps ${scenario} -o ${WORK}/refused
                --set effects.air_drag_quadratic.air_density=1.2)
execute_process(COMMAND ${CMAKE_COMMAND} -E env PATH=/nonexistent ${ROUGHGAS} compare ${scenario} --models lammps
                        -o ${WORK}/nolmp ${short} -q
                RESULT_VARIABLE rc ERROR_VARIABLE err)
string(FIND "${err}" "apt-get install lammps" pos)
if(NOT rc EQUAL 2 OR pos EQUAL -1)
  message(FATAL_ERROR "without lmp on PATH, compare --models lammps must exit 2 and say how to install it (${rc}):\n${err}")
endif()
