# hion-evaluate's progress: a stderr line when the samples are done (and every few seconds
# before), none with --quiet, and the same report on stdout either way; with --require-bars
# the status follows the verdict (3 when a bar is not met).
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

# --require-bars: status 0 exactly when the verdict is "every bar met", else 3 — here on the
# shipped weights, then on a copy whose config asks for a terminal error no plan reaches.
execute_process(COMMAND ${EVALUATE} ${_args} --quiet --require-bars RESULT_VARIABLE rc
                OUTPUT_VARIABLE gate_out)
if(gate_out MATCHES "verdict +every bar met")
  set(expected 0)
else()
  set(expected 3)
endif()
if(NOT rc EQUAL expected OR NOT gate_out STREQUAL out)
  message(FATAL_ERROR "--require-bars: status ${rc}, expected ${expected}; report:\n${gate_out}")
endif()
file(READ ${WEIGHTS} weights_text)
string(JSON weights_text SET "${weights_text}" provenance config bars terminal_error_median 1e-30)
get_filename_component(strict ${WEIGHTS} NAME_WE)
set(strict "${CMAKE_CURRENT_BINARY_DIR}/${strict}.strict-bars.json")
file(WRITE ${strict} "${weights_text}")
execute_process(COMMAND ${EVALUATE} ${strict} --samples 4 --oracle-intervals 40 --quiet --require-bars
                RESULT_VARIABLE rc OUTPUT_VARIABLE strict_out ERROR_VARIABLE strict_err)
if(NOT rc EQUAL 3 OR NOT strict_out MATCHES "bar NOT met +terminal error median"
   OR NOT strict_out MATCHES "verdict +a bar is not met")
  message(FATAL_ERROR "--require-bars with a bar not met: status ${rc} (expected 3)\n${strict_out}${strict_err}")
endif()
execute_process(COMMAND ${EVALUATE} ${strict} --samples 4 --oracle-intervals 40 --quiet
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "without --require-bars a bar not met is still status 0, got ${rc}")
endif()
