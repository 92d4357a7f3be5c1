find_package(GTest REQUIRED)
include(GoogleTest)

# A test executable whose cases ctest runs one by one, each stopped after TIMEOUT seconds (600
# unless given: a guard against a hang, not against a slow machine).
function(roughgas_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "TIMEOUT" "")
  if(NOT arg_TIMEOUT)
    set(arg_TIMEOUT 600)
  endif()
  add_executable(${name} ${arg_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE roughgas_fit roughgas_sensors GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE ROUGHGAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             ROUGHGAS_BINARY_DIR="${PROJECT_BINARY_DIR}")
  # NO_PRETTY_VALUES: a case is named by its name generator, not by its bytes.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES PROPERTIES TIMEOUT ${arg_TIMEOUT})
endfunction()

# HDF5 files from recipes (the fuzz targets' inputs, tests/fuzz/h5_recipe.hpp) and the seed
# checkpoints of the checkpoint fuzz target; the suite checks that the seed corpus still reads.
add_library(roughgas_h5_recipe fuzz/h5_recipe.cpp)
target_link_libraries(roughgas_h5_recipe PUBLIC roughgas_core)
add_executable(seed_checkpoints fuzz/seed_checkpoints.cpp)
target_link_libraries(seed_checkpoints PRIVATE roughgas_edmd roughgas_dem)
target_compile_definitions(seed_checkpoints PRIVATE ROUGHGAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
roughgas_test(test_fuzz fuzz/test_corpus.cpp fuzz/test_findings.cpp)
target_link_libraries(test_fuzz PRIVATE roughgas_h5_recipe)
if(ROUGHGAS_FUZZ)
  add_subdirectory(fuzz)
endif()

roughgas_test(test_core
  core/test_collision_rules.cpp
  core/test_scenario.cpp
  core/test_h5md.cpp
  core/test_files.cpp
  core/test_ensemble.cpp
  core/test_effect_registry.cpp
  core/test_schema.cpp
  core/test_contact_submodels.cpp
  core/test_model_registry.cpp
  core/test_drive.cpp
  core/test_species.cpp
  core/test_soft_tangential.cpp)
roughgas_test(test_kinetic_theory
  kinetic_theory/test_homogeneous_cooling.cpp
  kinetic_theory/test_impact_averages.cpp
  kinetic_theory/test_box_model.cpp)
roughgas_test(test_compare compare/test_measured_data.cpp compare/test_fit_and_summary.cpp compare/test_models.cpp
              compare/test_observables.cpp compare/test_steady_state.cpp compare/test_intervals.cpp)
roughgas_test(test_fit fit/test_diagnosis.cpp fit/test_binning.cpp)
roughgas_test(test_dem dem/test_contacts.cpp dem/test_dem_vs_edmd.cpp dem/test_dem_vs_theory.cpp dem/test_impact.cpp
              dem/test_driven_walls.cpp dem/test_species.cpp dem/test_sort.cpp)
roughgas_test(test_theory_vs_edmd kinetic_theory/test_theory_vs_edmd.cpp kinetic_theory/test_collision_intervals.cpp)
roughgas_test(test_edmd
  edmd/test_calendar_queue.cpp
  edmd/test_engine.cpp
  edmd/test_homogeneous_cooling.cpp
  edmd/test_effect_faces.cpp
  edmd/test_driven_walls.cpp
  edmd/test_species.cpp)
# The watchdogs, and runs that would go on at one instant (docs/dev/reliability.md): each case
# ends within seconds, so a minute's limit stops a hang.
roughgas_test(test_watchdog TIMEOUT 60 core/test_watchdog.cpp edmd/test_watchdog.cpp dem/test_watchdog.cpp)
roughgas_test(test_sensors
  sensors/test_sensor_log.cpp
  sensors/test_sensor_model.cpp
  sensors/test_collisions.cpp
  sensors/test_dem_collisions.cpp)

# The CLI as users meet it: exit codes, messages, and the H5MD file read by h5py.
add_test(NAME cli.edmd_drop57
         COMMAND ${CMAKE_COMMAND} -DROUGHGAS=$<TARGET_FILE:roughgas> -DSOURCE=${PROJECT_SOURCE_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli -DPYTHON=${ROUGHGAS_PYTHON}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/compare/cli_run.cmake)

# `roughgas run --sensor-logs` and `roughgas sensors`: the files, exit status 2 on bad input.
add_test(NAME cli.sensors
         COMMAND ${CMAKE_COMMAND} -DROUGHGAS=$<TARGET_FILE:roughgas> -DSOURCE=${PROJECT_SOURCE_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_sensors -DPYTHON=${ROUGHGAS_PYTHON}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/sensors/cli_sensors.cmake)

# `roughgas compare`'s collision intervals against the theory, the DEM's sensors among them.
add_test(NAME cli.compare_intervals
         COMMAND ${CMAKE_COMMAND} -DROUGHGAS=$<TARGET_FILE:roughgas> -DSOURCE=${PROJECT_SOURCE_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_intervals -DPYTHON=${ROUGHGAS_PYTHON}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/compare/cli_intervals.cmake)

# The long labels hidden_effect and effect_faces; the sanitized build (scripts/sanitize-and-fuzz)
# runs the default suite only and leaves them out.
if(NOT ROUGHGAS_SANITIZE)
  # The acceptance test of `roughgas fit`: DEM-generated data with a hidden effect (one ctest case
  # per effect, so they spread over the cores).
  add_executable(test_hidden_effect fit/test_hidden_effect.cpp)
  target_link_libraries(test_hidden_effect PRIVATE roughgas_fit GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_hidden_effect PRIVATE ROUGHGAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # A case runs 2-10 min alone and up to twice that beside another on 2 cores: the limit guards
  # against a hang, not against a slow machine.
  gtest_discover_tests(test_hidden_effect DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES PROPERTIES TIMEOUT 1800 LABELS hidden_effect)
  # Drawn cases of the default fit on EDMD data: controls and hidden effects, fresh seeds at run
  # time (ROUGHGAS_CONTROLS and ROUGHGAS_DRAWS cases; scripts/drawn-cases runs a large draw).
  add_executable(test_drawn_cases fit/test_drawn_cases.cpp)
  target_link_libraries(test_drawn_cases PRIVATE roughgas_fit GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_drawn_cases PRIVATE ROUGHGAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(test_drawn_cases DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES PROPERTIES TIMEOUT 1800 LABELS hidden_effect)
  # Drawn cases replayed by their seeds, each one that a rule of the fit answers (docs/user/fit.md):
  # a rolling resistance ranked third, behind two drags.
  foreach(seed 4207872203560817119)
    add_test(NAME fit.drawn_replay_${seed} COMMAND test_drawn_cases --gtest_filter=Drawn/DrawnCases.*/0)
    set_tests_properties(fit.drawn_replay_${seed} PROPERTIES LABELS hidden_effect TIMEOUT 1800
                         ENVIRONMENT "ROUGHGAS_DRAW_SEED=${seed};ROUGHGAS_DRAWS=1")
  endforeach()

  # Each effect's EDMD face against its DEM face: ensembles of the drop57 box (label effect_faces,
  # about a minute per case on one core).
  add_executable(test_effect_faces_vs_edmd dem/test_effect_faces_vs_edmd.cpp)
  target_link_libraries(test_effect_faces_vs_edmd PRIVATE roughgas_fit GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_effect_faces_vs_edmd PRIVATE ROUGHGAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(test_effect_faces_vs_edmd DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES PROPERTIES TIMEOUT 1200 LABELS effect_faces)
endif()

# The DEM on two threads against one. Waiting threads sleep rather than spin: on a machine whose
# cores run other tests, a spinning thread holds the core its partner waits for.
add_executable(test_dem_threads dem/test_threads.cpp)
target_link_libraries(test_dem_threads PRIVATE roughgas_dem GTest::gtest GTest::gtest_main)
target_compile_definitions(test_dem_threads PRIVATE ROUGHGAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_dem_threads DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES
                     PROPERTIES TIMEOUT 600 ENVIRONMENT OMP_WAIT_POLICY=passive)

# `roughgas ensemble`, and the ensemble runner across MPI ranks against one process.
if(ROUGHGAS_MPI)
  set(ensemble_mpiexec ${MPIEXEC_EXECUTABLE})
endif()
add_test(NAME cli.ensemble
         COMMAND ${CMAKE_COMMAND} -DROUGHGAS=$<TARGET_FILE:roughgas> -DSOURCE=${PROJECT_SOURCE_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_ensemble -DPYTHON=${ROUGHGAS_PYTHON}
                 "-DMPIEXEC=${ensemble_mpiexec}" -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_ensemble.cmake)

# The reliability probes (docs/dev/reliability.md): outputs, full disks, bad data and nonsense refused.
add_test(NAME cli.reliability
         COMMAND ${CMAKE_COMMAND} -DROUGHGAS=$<TARGET_FILE:roughgas> -DSOURCE=${PROJECT_SOURCE_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_reliability -DPYTHON=${ROUGHGAS_PYTHON}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_reliability.cmake)
# An e = 0 or signal regression there would otherwise hang until ctest's default of 1500 s.
set_tests_properties(cli.reliability PROPERTIES TIMEOUT 300)

# The Python module (python/, docs/user/python.md): its tests with Debian's pytest against the CLI,
# and the examples, which write their figures into build/examples/.
if(ROUGHGAS_PYTHON_MODULE)
  set(python_env PYTHONPATH=${PROJECT_BINARY_DIR}/python ROUGHGAS_BINARY=$<TARGET_FILE:roughgas>
                 ROUGHGAS_SOURCE_DIR=${PROJECT_SOURCE_DIR} MPLBACKEND=Agg PYTHONDONTWRITEBYTECODE=1)
  add_test(NAME python.module COMMAND ${ROUGHGAS_PYTHON} -m pytest -q -p no:cacheprovider
                                      ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python.module PROPERTIES ENVIRONMENT "${python_env}" TIMEOUT 300)
  foreach(example beta_sweep fit_seed_arrays)
    add_test(NAME python.example.${example} COMMAND ${ROUGHGAS_PYTHON} ${PROJECT_SOURCE_DIR}/examples/${example}.py
                                                    ${PROJECT_BINARY_DIR}/examples)
    set_tests_properties(python.example.${example} PROPERTIES ENVIRONMENT "${python_env}" TIMEOUT 300)
  endforeach()
  # `cmake --install` into a prefix, and the module imported from there.
  add_test(NAME python.install
           COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/python_install
                   -DPYTHON=${ROUGHGAS_PYTHON} -DMODULE_DIR=${ROUGHGAS_PYTHON_INSTALL_DIR} -DSOURCE=${PROJECT_SOURCE_DIR}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/python/python_install.cmake)
endif()

# The LAMMPS export without LAMMPS: the Tsuji calibration, the moduli, the data file, the jitter's
# table, the wiggles, the species, the refusals.
roughgas_test(test_lammps_deck lammps/test_deck.cpp)

# The cross-validation against LAMMPS (label lammps, in ./test --all: Debian's lmp on PATH):
# binary impacts through roughgas's DEM and the exported deck, and the round trip of the command
# line (export, lmp, import, compare --models dem,lammps).
add_executable(test_lammps lammps/test_binary_impacts.cpp)
target_link_libraries(test_lammps PRIVATE roughgas_fit GTest::gtest GTest::gtest_main)
target_compile_definitions(test_lammps PRIVATE ROUGHGAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_lammps DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES PROPERTIES TIMEOUT 300 LABELS lammps)
add_test(NAME cli.lammps
         COMMAND ${CMAKE_COMMAND} -DROUGHGAS=$<TARGET_FILE:roughgas> -DSOURCE=${PROJECT_SOURCE_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_lammps -DPYTHON=${ROUGHGAS_PYTHON}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/lammps/cli_lammps.cmake)
set_tests_properties(cli.lammps PROPERTIES LABELS lammps TIMEOUT 600)
# g-jitter, driven walls and species through the exported deck: the jitter's impulse in LAMMPS,
# parabolic120 and drop57_excited following the DEM sample by sample, a refused phase.
add_test(NAME cli.lammps_driven
         COMMAND ${CMAKE_COMMAND} -DROUGHGAS=$<TARGET_FILE:roughgas> -DSOURCE=${PROJECT_SOURCE_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_lammps_driven -DPYTHON=${ROUGHGAS_PYTHON}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/lammps/cli_lammps_driven.cmake)
set_tests_properties(cli.lammps_driven PROPERTIES LABELS lammps TIMEOUT 300)
# Driven steady states through each engine from the same initial states, seed by seed: E_T, E_R
# and E_R/E_T averaged over the steady window agree within 3 standard errors of their seed-paired
# difference (driven57: 6 seeds of 10 s; parabolic120: 6 seeds of its first 10 s, steady from
# 5 s; about 1 min on 2 cores together).
add_test(NAME lammps.driven57_steady
         COMMAND ${ROUGHGAS_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/lammps-driven-validation
                 ${PROJECT_SOURCE_DIR}/data/scenarios/driven57.toml --roughgas $<TARGET_FILE:roughgas> --seeds 6
                 --jobs 2 --out ${CMAKE_CURRENT_BINARY_DIR}/lammps_driven57 --check)
add_test(NAME lammps.parabolic120_steady
         COMMAND ${ROUGHGAS_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/lammps-driven-validation
                 ${PROJECT_SOURCE_DIR}/data/scenarios/parabolic120.toml --roughgas $<TARGET_FILE:roughgas> --seeds 6
                 --jobs 2 --out ${CMAKE_CURRENT_BINARY_DIR}/lammps_parabolic120 --set run.duration=10.0
                 --set run.samples=101 --set output.snapshots=51 --set compare.interval_window=[5.0,9.9] --check)
set_tests_properties(lammps.driven57_steady lammps.parabolic120_steady PROPERTIES LABELS lammps TIMEOUT 600 PROCESSORS 2)
# The drop57 gas, 20 seeds through each engine from the same initial states: Haff's tau and
# <E_R/E_T> over 0-1, 1-3 and 3-10 s agree within 3 standard errors of their seed-paired
# difference (about 1.5 min on 2 cores).
add_test(NAME lammps.drop57_gas
         COMMAND ${ROUGHGAS_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/lammps-cross-validation --roughgas $<TARGET_FILE:roughgas>
                 --seeds 20 --jobs 2 --out ${CMAKE_CURRENT_BINARY_DIR}/lammps_gas --check)
set_tests_properties(lammps.drop57_gas PROPERTIES LABELS lammps TIMEOUT 900 PROCESSORS 2)
