# hion-evaluate's progress: a stderr line when the samples are done (and every few seconds
# before), none with --quiet, and the same report on stdout either way.
# Usage: cmake -DEVALUATE=... -DWEIGHTS=... -P cli_evaluate_progress.cmake
set(_args ${WEIGHTS} --samples 4 --oracle-intervals 40)
execute_process(COMMAND ${EVALUATE} ${_args} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "hion-evaluate failed (${rc}): ${err}")
endif()
if(NOT err MATCHES "hion-evaluate: 4/4 samples in [0-9]+ s; PMP residuals next")
  message(FATAL_ERROR "no progress line for the samples on stderr: '${err}'")
endif()
if(NOT out MATCHES "verdict")
  message(FATAL_ERROR "no verdict in the report: '${out}'")
endif()
execute_process(COMMAND ${EVALUATE} ${_args} --quiet RESULT_VARIABLE rc OUTPUT_VARIABLE quiet_out
                ERROR_VARIABLE quiet_err)
if(NOT rc EQUAL 0 OR NOT quiet_err STREQUAL "")
  message(FATAL_ERROR "--quiet: status ${rc}, stderr '${quiet_err}'")
endif()
if(NOT quiet_out STREQUAL out)
  message(FATAL_ERROR "--quiet changed the report:\n${quiet_out}\nagainst\n${out}")
endif()
