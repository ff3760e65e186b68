# Issue #14 class 5 at the command line: hion-sim's outputs cannot be redirected through links
# planted under its temporary files' names, a replaced output keeps its permissions, and a run
# whose outputs are complete leaves nothing else behind. (Inputs named like outputs and outputs
# that cannot be written: the rejected.hion-sim.* cases.)
#   cmake -DSIM=<hion-sim> -DINPUTS=<tests/rejected/inputs> -DWORK=<scratch dir> -P hion_sim_outputs.cmake
cmake_minimum_required(VERSION 3.25)

file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}/out")
file(COPY "${INPUTS}/good.scenario.json" "${INPUTS}/good.weights.json" DESTINATION "${WORK}")
file(WRITE "${WORK}/victim" "precious\n")
file(WRITE "${WORK}/out/metrics.json" "old\n")
execute_process(COMMAND chmod 600 "${WORK}/out/metrics.json")

# `exec` keeps the shell's PID, so the links can name the files of this very run: the names the
# old writer used (.NAME.tmp.PID) and the first ones the atomic writer tries (.NAME.tmp-PID-N).
set(plant "")
foreach(name trajectory.csv metrics.json)
  string(APPEND plant "ln -s ../victim out/.${name}.tmp.$$ && ")
  foreach(n RANGE 0 9)
    string(APPEND plant "ln -s ../victim out/.${name}.tmp-$$-${n} && ")
  endforeach()
endforeach()
execute_process(COMMAND sh -c "${plant} exec '${SIM}' good.scenario.json -o out --quiet"
                WORKING_DIRECTORY "${WORK}" RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "hion-sim failed (${rc}): ${err}")
endif()
file(READ "${WORK}/victim" victim)
if(NOT victim STREQUAL "precious\n")
  message(FATAL_ERROR "hion-sim wrote through a planted link: the victim now holds\n${victim}")
endif()
foreach(name trajectory.csv metrics.json)
  if(IS_SYMLINK "${WORK}/out/${name}" OR NOT EXISTS "${WORK}/out/${name}")
    message(FATAL_ERROR "out/${name} is not the regular file hion-sim should have written")
  endif()
endforeach()
file(READ "${WORK}/out/metrics.json" metrics)
if(NOT metrics MATCHES "\"format\": \"hion-metrics\"")
  message(FATAL_ERROR "out/metrics.json is not the run's metrics:\n${metrics}")
endif()
execute_process(COMMAND stat -c %a "${WORK}/out/metrics.json" OUTPUT_VARIABLE mode
                OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT mode STREQUAL "600")
  message(FATAL_ERROR "out/metrics.json replaced a file of mode 600 with mode ${mode}")
endif()
# Nothing but the outputs and the planted links (left alone, not removed or replaced).
file(GLOB left RELATIVE "${WORK}/out" "${WORK}/out/*" "${WORK}/out/.*")
foreach(entry ${left})
  if(NOT entry MATCHES "^(trajectory\\.csv|metrics\\.json)$" AND NOT IS_SYMLINK "${WORK}/out/${entry}")
    message(FATAL_ERROR "hion-sim left out/${entry}")
  endif()
endforeach()
message("hion-sim: no write through 22 planted links; metrics.json kept mode 600")
