# The probes of docs/dev/reliability.md: outputs never replace an input, a device or the
# checkpoint; a full disk, a bad data file or nonsense in a scenario is refused with status 2 and
# a message naming the field, the value and what is allowed, before any long work.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
include(${SOURCE}/tests/cli_support.cmake)

set(scenario ${WORK}/drop57.toml)
file(COPY ${SOURCE}/data/scenarios/drop57.toml DESTINATION ${WORK})
file(SHA256 ${scenario} scenario_hash)

# Outputs: a device, the input scenario, the checkpoint path, a folder that does not exist.
expect_status_2("-o /dev/full: a character device, not a regular file" run -q ${scenario} -o /dev/full)
expect_status_2("the same file as the scenario" run -q ${scenario} -o ${scenario})
file(SHA256 ${scenario} hash_after)
if(NOT hash_after STREQUAL scenario_hash)
  message(FATAL_ERROR "a refused run changed its input scenario")
endif()
expect_status_2("-o ${WORK}/same.h5: the same file as --checkpoint" run -q ${scenario} -o ${WORK}/same.h5
               --checkpoint ${WORK}/same.h5)
expect_status_2("--checkpoint ${WORK}/missing_dir/x.h5: the folder '${WORK}/missing_dir' does not exist" run -q
               ${scenario} -o ${WORK}/x.h5 --checkpoint ${WORK}/missing_dir/x.h5)
expect_status_2("--resume ${scenario}: --model theory has no checkpoint" run -q ${scenario} --model theory
               -o ${WORK}/y.h5 --resume ${scenario})

# A run removes the temporary files dead processes left beside its output.
execute_process(COMMAND sh -c "sleep 0 & wait $!; echo $!" OUTPUT_VARIABLE dead OUTPUT_STRIP_TRAILING_WHITESPACE)
file(WRITE ${WORK}/out.h5.partial-${dead} "litter")
run_ok("roughgas run" run -q ${scenario} -o ${WORK}/out.h5)
if(EXISTS ${WORK}/out.h5.partial-${dead})
  message(FATAL_ERROR "a dead process's temporary file was left beside the output")
endif()

# A full disk (a file-size limit, SIGXFSZ ignored): status 2 with the reason, the previous output
# untouched, no temporary file.
file(SHA256 ${WORK}/out.h5 out_hash)
execute_process(COMMAND sh -c "ulimit -f 20; trap '' XFSZ; exec \"$0\" run -q \"$1\" -o \"$2\"" ${ROUGHGAS}
                        ${scenario} ${WORK}/out.h5 RESULT_VARIABLE rc ERROR_VARIABLE err)
file(SHA256 ${WORK}/out.h5 out_after)
file(GLOB leftovers ${WORK}/*.partial-*)
if(NOT rc EQUAL 2 OR NOT err MATCHES "File too large" OR NOT out_after STREQUAL out_hash OR leftovers)
  message(FATAL_ERROR "a full disk: status ${rc}, '${err}', output changed: ${out_after}, left: ${leftovers}")
endif()

# Nonsense in a scenario or on the command line.
expect_status_2("run.duration = inf is out of range: allowed > 0 and finite" run -q ${scenario} -o ${WORK}/x.h5
               --set run.duration=inf)
expect_status_2("run.samples = 2000000000 is out of range: allowed [2, 1000000]" run -q ${scenario}
               -o ${WORK}/x.h5 --set run.samples=2000000000)
expect_status_2("dem.max_impact_speed = 1e-09 m/s is below the speed of the initial state's fastest sphere" run -q ${scenario}
               --model dem -o ${WORK}/x.h5 --set dem.max_impact_speed=1e-9)
expect_status_2("--realization: -1: allowed an integer >= 0" run -q ${scenario} -o ${WORK}/x.h5 --realization -1)
expect_status_2("--realizations: 0: allowed an integer in [1, 100000]" compare ${scenario} --realizations 0
               -o ${WORK}/c)
expect_status_2("File does not exist" run -q ${WORK}/missing.toml)
expect_status_2("File is actually a directory" run -q ${WORK})
expect_status_2("--model: foo not in {edmd,dem,theory,lammps}" run -q ${scenario} --model foo)
# A byte-order mark before the scenario's first line is dropped.
file(READ ${scenario} text)
string(ASCII 239 187 191 bom)
file(WRITE ${WORK}/bom.toml "${bom}${text}")
run_ok("a scenario with a byte-order mark" run -q ${WORK}/bom.toml --model theory -o ${WORK}/bom.h5)

# Measured data: bad rows refused by fit and compare alike, with the line and the rule.
set(header "# roughgas measured-data v1\n# N: 57\n# box: [0.3, 0.3, 0.4]\n# diameter: 0.035\n# mass: 0.0224\n# moment_of_inertia: 2.74e-6\n# observed_translational_dof: 2\n# observed_rotational_dof: 2\n# source: test\n")
file(WRITE ${WORK}/negative.csv "${header}time,translational_energy\n-0.1,1e-3\n1,5e-4\n")
expect_status_2("negative.csv:11: time = -0.1 is negative; expected times >= 0" fit --data ${WORK}/negative.csv
               -o ${WORK}/fit -q)
expect_status_2("negative.csv:11: time = -0.1 is negative" compare ${scenario} --models theory -o ${WORK}/c -q
               --set data.file=\"${WORK}/negative.csv\")
file(WRITE ${WORK}/decreasing.csv "${header}time,collisions_wall\n0,0\n1,2\n2,1\n")
expect_status_2("decreasing.csv:13: collisions_wall = 1 decreases" fit --data ${WORK}/decreasing.csv -o ${WORK}/fit)
file(WRITE ${WORK}/zero.csv "${header}time,translational_energy\n0,0\n1,0\n")
expect_status_2("translational_energy = 0 at t = 0 s (data row 1)" fit --data ${WORK}/zero.csv -o ${WORK}/fit)
file(WRITE ${WORK}/bom.csv "${bom}${header}time,translational_energy\n0,1e-3\n1,5e-4\n")
file(WRITE ${WORK}/regular "x")
expect_status_2("-o ${WORK}/regular: a regular file, not a folder" fit --data ${WORK}/bom.csv -o ${WORK}/regular)
expect_status_2("header N = 57, particles.count = 60" fit --data ${WORK}/bom.csv --config ${scenario}
               --set particles.count=60 -o ${WORK}/fit)
expect_status_2("header box = [0.3, 0.3, 0.4] m, box.size = [0.3, 0.3, 0.5] m" fit --data ${WORK}/bom.csv
               --config ${scenario} --set box.size=[0.3,0.3,0.5] -o ${WORK}/fit)
expect_status_2("--fix contact.normal_restitution=2: contact.normal_restitution = 2 is out of range: allowed [0, 1]"
               fit --data ${WORK}/bom.csv --fix contact.normal_restitution=2 -o ${WORK}/fit)
expect_status_2("-o ${WORK}/bom.csv: the same file as data.file" synthesize ${scenario} -o ${WORK}/bom.csv
               --set data.file=\"${WORK}/bom.csv\")
expect_status_2("-o ${scenario}: the same file as the scenario" synthesize ${scenario} -o ${scenario})
if(EXISTS ${WORK}/fit)
  message(FATAL_ERROR "a refused fit wrote its output folder")
endif()

# Long data: a fit averages 10^4 rows in 200 bins (its noise model grows as rows^2).
run_ok("synthesize 10^4 rows" synthesize -q --model edmd --realizations 2 ${scenario} -o ${WORK}/rows.csv
       --set run.samples=10000 --set output.histogram_times=[])
# Its output folder's name holds a quote and a shell command: the plots are drawn all the same, and
# nothing of the name runs (the plotting script starts without a shell).
set(odd_folder "${WORK}/fit rows' $(touch ${WORK}/injected) '")
run_ok("fit 10^4 rows" fit --data ${WORK}/rows.csv --config ${scenario} --model theory --max-effects 0
       -o ${odd_folder})
string(FIND "${stdout}" "10000 rows averaged in 200 bins for the fit" pos)
if(pos EQUAL -1 OR NOT EXISTS ${odd_folder}/diagnosis.json)
  message(FATAL_ERROR "fit of 10^4 rows did not bin them:\n${stdout}")
endif()
if(NOT EXISTS ${odd_folder}/fit.png OR EXISTS ${WORK}/injected)
  message(FATAL_ERROR "an output folder's odd name: plots missing, or a command of the name ran")
endif()

# Signals: SIGINT and SIGTERM stop a run at its next slice, keep the samples so far (and the
# checkpoint asked for), say how to continue, and exit with 128 + the signal.
find_program(TIMEOUT timeout REQUIRED)
foreach(signal INT TERM)
  set(status_INT 130)
  set(status_TERM 143)
  file(REMOVE ${WORK}/stopped.h5 ${WORK}/stopped_checkpoint.h5)
  execute_process(COMMAND ${TIMEOUT} --preserve-status -s ${signal} 1 ${ROUGHGAS} run -q --model dem ${scenario}
                          -o ${WORK}/stopped.h5 --checkpoint ${WORK}/stopped_checkpoint.h5 --set run.duration=200
                          --set output.histogram_times=[]
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL ${status_${signal}})
    message(FATAL_ERROR "SIG${signal}: expected exit status ${status_${signal}}, got ${rc}:\n${err}")
  endif()
  string(FIND "${err}" "stopped by SIG${signal}" pos)
  if(pos EQUAL -1 OR NOT EXISTS ${WORK}/stopped.h5 OR NOT EXISTS ${WORK}/stopped_checkpoint.h5)
    message(FATAL_ERROR "SIG${signal}: no message, samples or checkpoint kept:\n${err}")
  endif()
  string(FIND "${err}" "--resume ${WORK}/stopped_checkpoint.h5" pos)
  if(pos EQUAL -1)
    message(FATAL_ERROR "SIG${signal}: the message does not say how to resume:\n${err}")
  endif()
endforeach()
# A fit through the theory (about 10 s) stops at its next integration, a few ms after SIGINT at
# 1 s; one that went on would be killed at 5 s.
execute_process(COMMAND ${TIMEOUT} -s KILL 5 ${TIMEOUT} --preserve-status -s INT 1 ${ROUGHGAS} fit -q --model theory
                        --data ${SOURCE}/data/measured/drop57.csv -o ${WORK}/stopped_fit
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 130 OR EXISTS ${WORK}/stopped_fit OR NOT err MATCHES "stopped by SIGINT")
  message(FATAL_ERROR "a stopped theory fit must write nothing and exit 130, got ${rc}:\n${err}")
endif()

# The EDMD stopped by SIGTERM in an elastic, smooth drop57 (its collision rate does not decay): the
# samples kept are those of an uninterrupted run up to the stop, and a run resumed from the stop's
# checkpoint ends with the uninterrupted run's file, bit for bit.
set(elastic --set run.duration=12000 --set output.histogram_times=[] --set contact.normal_restitution=1
            --set wall.normal_restitution=1 "--set=contact.tangential=\"constant\"" --set contact.tangential_restitution=-1
            "--set=wall.tangential=\"constant\"" --set wall.tangential_restitution=-1)
file(REMOVE ${WORK}/edmd_stopped.h5 ${WORK}/edmd_checkpoint.h5)
execute_process(COMMAND ${TIMEOUT} --preserve-status -s TERM 1 ${ROUGHGAS} run -q --model edmd ${scenario}
                        -o ${WORK}/edmd_stopped.h5 --checkpoint ${WORK}/edmd_checkpoint.h5 ${elastic}
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 143 OR NOT EXISTS ${WORK}/edmd_stopped.h5 OR NOT EXISTS ${WORK}/edmd_checkpoint.h5)
  message(FATAL_ERROR "EDMD SIGTERM: expected status 143, the samples and the checkpoint, got ${rc}:\n${err}")
endif()
run_ok("the stopped EDMD run resumed" run -q --model edmd ${scenario} -o ${WORK}/edmd_resumed.h5
       --resume ${WORK}/edmd_checkpoint.h5 ${elastic})
run_ok("the EDMD run uninterrupted" run -q --model edmd ${scenario} -o ${WORK}/edmd_whole.h5 ${elastic})
set(same_samples [=[
import sys, h5py
def observables(path):
    with h5py.File(path) as f:
        out = {}
        f["observables"].visititems(lambda name, o: out.update({name: o[()].tobytes()}) if isinstance(o, h5py.Dataset) else None)
        return out
stopped, resumed, whole = (observables(p) for p in sys.argv[1:4])
assert resumed == whole, "the resumed run's observables differ from the uninterrupted run's"
n = len(stopped["translational_energy/time"]) // 8
assert 1 < n < len(whole["translational_energy/time"]) // 8, n
for name, value in stopped.items():
    assert whole[name].startswith(value), f"the stopped run's {name} is not the uninterrupted run's start"
print(n, "samples kept")
]=])
run_command_ok("the stopped, resumed and uninterrupted EDMD runs" ${PYTHON} -c "${same_samples}"
               ${WORK}/edmd_stopped.h5 ${WORK}/edmd_resumed.h5 ${WORK}/edmd_whole.h5)

execute_process(COMMAND ${TIMEOUT} --preserve-status -s INT 1 ${ROUGHGAS} compare ${scenario} --models dem -q
                        -o ${WORK}/stopped_compare --set run.duration=200 --set output.histogram_times=[]
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 130 OR EXISTS ${WORK}/stopped_compare)
  message(FATAL_ERROR "a stopped compare must write nothing and exit 130, got ${rc}:\n${err}")
endif()

# Watchdogs (core/watchdog.hpp): a run one stops writes the samples so far and exits with 3,
# compare writes nothing. parabolic120 with the design speed of the fastest sphere at the start,
# 0.07 m/s: its drive heats the spheres to the walls' 0.63 m/s, impacts the time step was not
# designed for.
set(parabolic ${SOURCE}/data/scenarios/parabolic120.toml)
set(fast_impacts --set dem.max_impact_speed=0.07 --set run.duration=1 --set compare.steady_start=0.5
                 --set compare.interval_window=[0.2,0.8])
execute_process(COMMAND ${ROUGHGAS} run -q --model dem ${parabolic} -o ${WORK}/watchdog.h5 ${fast_impacts}
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 3 OR NOT EXISTS ${WORK}/watchdog.h5
   OR NOT err MATCHES "roughgas: watchdog: dem: particle [0-9]+ overlapped [^\n]* at the design speed 0.07 m/s"
   OR NOT err MATCHES "stopped by a watchdog after the sample at t = [0-9.]+ s: wrote [^\n]*watchdog.h5 with the samples so far")
  message(FATAL_ERROR "a watchdog's stop: expected status 3, the alarm and the samples so far, got ${rc}:\n${err}")
endif()
execute_process(COMMAND ${ROUGHGAS} compare ${parabolic} --models dem --realizations 2 -q -o ${WORK}/watchdog_compare
                        ${fast_impacts}
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 3 OR EXISTS ${WORK}/watchdog_compare
   OR NOT err MATCHES "watchdog: dem on '[^']*parabolic120.toml', realization 0: dem: particle [^\n]*: nothing written")
  message(FATAL_ERROR "a compare a watchdog stopped must write nothing and exit 3, got ${rc}:\n${err}")
endif()
# e = 0 at the spheres and the walls to t = 0.545 s: a pair an e = 0 collision leaves touching
# grazes apart, and the run ends.
run_ok("e = 0 at the spheres and the walls" run -q --model edmd ${scenario} -o ${WORK}/e0.h5
       --set contact.normal_restitution=0 --set wall.normal_restitution=0 --set run.duration=0.545
       --set output.histogram_times=[])
# Refused: walls of restitution 0 under a field in the EDMD; a DEM step the clock cannot resolve.
expect_status_2("edmd: wall.normal_restitution = 0 with [effects.residual_acceleration]" run -q ${parabolic}
               -o ${WORK}/x.h5 --set wall.normal_restitution=0)
expect_status_2("is 2.43e-18 s: below 2^-40 of the run's end at 10 s" run -q --model dem ${scenario} -o ${WORK}/x.h5
               --set contact.youngs_modulus=1e40 --set wall.youngs_modulus=1e40)
