# The paper's other experiments through Debian's lmp: g-jitter, driven walls and species.
# - g-jitter in a periodic box: LAMMPS's centre-of-mass velocity is the jitter table's impulse
#   (lammps_jitter.py);
# - parabolic120 (drive of the end walls, Smart Particles with their own mass and wall
#   restitution, g-jitter) and drop57_excited (a drive that ends, t = 0 at its end): over the
#   first 0.3 s and 0.5 s the deck's run follows the DEM's of the same realization, sample by
#   sample (the same state, forces and time step, before chaos parts them);
# - compare --models dem,lammps reports the deck's steady state beside the DEM's;
# - a phase LAMMPS cannot start a drive with mid-run is refused with status 2.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
include(${SOURCE}/tests/cli_support.cmake)
include(${SOURCE}/tests/lammps/lammps_support.cmake)

run_ok("export lammps, jitter" export lammps ${SOURCE}/data/scenarios/drop57.toml -o ${WORK}/jitter
       --set box.boundary="periodic" --set effects.residual_acceleration.acceleration=2.0
       --set effects.residual_acceleration.correlation_time=0.05 --set run.duration=0.2 --set run.samples=11
       --set particles.moment_of_inertia=2.744e-6 --set output.histogram_times=[])
run_lmp(${WORK}/jitter)
run_python("LAMMPS's centre of mass does not follow the jitter table" ${SOURCE}/tests/lammps/lammps_jitter.py
           ${WORK}/jitter)

# The deck's run against the DEM's, sample by sample: E_T within 2 %, collisions within 10 %.
set(follow "
import h5py, sys
l, d = h5py.File(sys.argv[1]), h5py.File(sys.argv[2])
for name, bound in (('translational_energy', 0.02), ('rotational_energy', 0.02), ('collisions_wall', 0.1),
                    ('collisions_particle', 0.1)):
    a, b = l['observables/' + name + '/value'][:], d['observables/' + name + '/value'][:]
    assert a.shape == b.shape, name
    assert abs(a[-1] - b[-1]) <= bound * abs(b[-1]) and b[-1] > 0, (name, list(a), list(b))
    for x, y in zip(a, b):
        assert abs(x - y) <= bound * abs(y) + 1e-12, (name, list(a), list(b))
print('the deck follows the DEM:', sys.argv[1])
")
set(parabolic --set run.duration=0.3 --set run.samples=7 --set output.snapshots=2 --set compare.steady_start=0.1
    --set compare.interval_window=[0.1,0.2] --set particles.moment_of_inertia=2.744e-6
    --set species.smart.moment_of_inertia=2.14375e-6)
set(excited --set particles.moment_of_inertia=2.744e-6 --set drive.end=0.3 --set run.duration=0.2
    --set run.samples=5 --set run.spacing="linear" --set output.histogram_times=[])
set(parabolic_file parabolic120.toml)
set(excited_file drop57_excited.toml)
foreach(case parabolic excited)
  set(scenario ${SOURCE}/data/scenarios/${${case}_file})
  run_ok("export lammps ${case}" export lammps ${scenario} -o ${WORK}/${case} ${${case}})
  run_lmp(${WORK}/${case})
  run_ok("import lammps ${case}" import lammps ${WORK}/${case} -o ${WORK}/${case}_lammps.h5)
  run_ok("run --model dem ${case}" run --model dem ${scenario} -o ${WORK}/${case}_dem.h5 ${${case}} -q)
  run_python("the deck of ${case} does not follow the DEM" -c "${follow}" ${WORK}/${case}_lammps.h5
             ${WORK}/${case}_dem.h5)
endforeach()

# compare overlays the deck's runs on the DEM's steady state (no energy ledger: no drive power).
run_ok("compare --models dem,lammps" compare ${SOURCE}/data/scenarios/parabolic120.toml --models dem,lammps
       --realizations 2 -o ${WORK}/compare ${parabolic} --set run.duration=1.0 --set run.samples=11
       --set output.snapshots=6 --set compare.steady_start=0.5 --set compare.interval_window=[0.2,0.8] -q)
run_python("compare's steady state lacks the deck's energies" -c "
import json, sys
m = json.load(open(sys.argv[1]))['scenarios']['parabolic120']['models']
d, l = m['dem']['steady_state'], m['lammps']['steady_state']
assert l['translational_energy_J']['mean'] > 0 and l['drive_power_W']['mean'] is None, l
assert d['drive_power_W']['mean'] > 0, d
print('compare: LAMMPS E_T', l['translational_energy_J']['mean'], 'DEM', d['translational_energy_J']['mean'])
" ${WORK}/compare/summary.json)

expect_status_2("drive.phase" export lammps ${SOURCE}/data/scenarios/parabolic120.toml -o ${WORK}/refused
                --set drive.start=0.5)
