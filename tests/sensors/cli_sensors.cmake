# `roughgas run --sensor-logs` and `roughgas sensors` as a user meets them: the logs and the
# report's files exist, nothing temporary is left behind, and bad input exits with status 2 and
# a message naming what is wrong.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
include(${SOURCE}/tests/cli_support.cmake)

set(scenario ${SOURCE}/data/scenarios/drop57.toml)
set(box --set particles.count=24 --set box.size=[0.15,0.15,0.15] --set "drive.walls=[\"z-\",\"z+\"]"
        --set drive.amplitude=0.005 --set drive.frequency=20 --set "drive.phase=[0.0,3.14159]"
        --set run.duration=1.0 --set output.histogram_times=[] --set dem.sensor_particles=[2,5])
run_ok("run --sensor-logs" run --model dem ${scenario} -o ${WORK}/box.h5 -q --sensor-logs ${WORK}/logs ${box})
run_ok("run --sensor-logs h5" run --model dem ${scenario} -o ${WORK}/box.h5 -q --sensor-logs ${WORK}/logs_h5
       --sensor-format h5 ${box})
foreach(f logs/particle_2.csv logs/particle_5.csv logs_h5/particle_2.h5 logs_h5/particle_5.h5)
  if(NOT EXISTS ${WORK}/${f})
    message(FATAL_ERROR "roughgas run --sensor-logs did not write ${f}")
  endif()
endforeach()

run_ok("sensors" sensors ${WORK}/logs/particle_2.csv ${WORK}/logs_h5/particle_5.h5 -o ${WORK}/report -q)
foreach(f collisions_2.csv collisions_5.csv survival.csv summary.json sensors.png sensors.pdf)
  if(NOT EXISTS ${WORK}/report/${f})
    message(FATAL_ERROR "roughgas sensors did not write ${f}")
  endif()
endforeach()
file(GLOB_RECURSE leftovers ${WORK}/*partial*)
if(leftovers)
  message(FATAL_ERROR "temporary files left behind: ${leftovers}")
endif()
execute_process(COMMAND ${PYTHON} -c "import json,sys; s=json.load(open(sys.argv[1])); assert s['pooled']['collisions'] > 20, s['pooled']; assert s['options']['threshold_unit'] == 'm/s^2'"
                        ${WORK}/report/summary.json RESULT_VARIABLE rc OUTPUT_VARIABLE pyout ERROR_VARIABLE pyerr)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "summary.json lacks its collisions:\n${pyout}\n${pyerr}")
endif()

expect_status_2("--model edmd has no sensors" run --model edmd ${scenario} -o ${WORK}/e.h5 -q
                --sensor-logs ${WORK}/elogs)
expect_status_2("no particle carries a sensor" run --model dem ${scenario} -o ${WORK}/e.h5 -q
                --sensor-logs ${WORK}/elogs)
expect_status_2("--sensor-format xml: allowed csv, h5" run --model dem ${scenario} -o ${WORK}/e.h5 -q
                --sensor-logs ${WORK}/elogs --sensor-format xml ${box})
expect_status_2("-o ${WORK}/logs/particle_2.csv: a regular file, not a folder" sensors ${WORK}/logs/particle_2.csv
                -o ${WORK}/logs/particle_2.csv)
expect_status_2("-o ${WORK}/box.h5: a regular file, not a folder" sensors ${WORK}/logs/particle_2.csv -o ${WORK}/box.h5)
file(WRITE ${WORK}/bad.csv "# particle: 1\n# mass: 0.02\n# diameter: 0.035\n# rate: 1600\n# units: s, m/s^2, rad/s\ntime,a_x,a_y,a_z,omega_x,omega_y,omega_z\n0.000625,0,0,x,0,0,0\n")
expect_status_2("bad.csv:7: a_z = 'x'" sensors ${WORK}/bad.csv -o ${WORK}/bad_report)
expect_status_2("--threshold -1: allowed > 0" sensors ${WORK}/logs/particle_2.csv -o ${WORK}/r2 --threshold -1)
