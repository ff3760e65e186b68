# Training that diverges (issue #6): hion-train on inputs/diverges-mid-run.config.json, a real
# config whose sampling (x_0 ~ normal(0, 3e38)) draws, in round 6 of 6, collocation points at
# which the PMP residuals' gradient overflows. Rounds 1-5 stay finite and each writes a
# checkpoint (checkpoint_seconds 1e-9). Checks: exit 1 with one line naming the stage and round;
# no weights file and no temporary file; the checkpoint is the one of the last good round, and
# resuming from it diverges again at the same round without changing a byte of it.
#   cmake -DTRAIN=hion-train -DCONFIG=... -DOUT=dir -P train_diverges.cmake
cmake_minimum_required(VERSION 3.25)
file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}")
configure_file("${CONFIG}" "${OUT}/c.json" COPYONLY)

function(train out_rc out_line)
  execute_process(COMMAND "${TRAIN}" c.json -o out.json --quiet ${ARGN} WORKING_DIRECTORY "${OUT}"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(STRIP "${err}" err)
  string(REGEX REPLACE ".*\n" "" last "${err}")  # Ceres's glog lines may come first
  set(${out_rc} "${rc}" PARENT_SCOPE)
  set(${out_line} "${last}" PARENT_SCOPE)
endfunction()

function(expect_only)
  file(GLOB entries LIST_DIRECTORIES true RELATIVE "${OUT}" "${OUT}/*")
  list(SORT entries)
  set(expected ${ARGN})
  list(SORT expected)
  if(NOT entries STREQUAL expected)
    message(FATAL_ERROR "expected exactly ${expected} in ${OUT}; found ${entries}")
  endif()
endfunction()

set(pattern "^hion-train: error: training diverged \\(.*\\) at stage 1/1, round ([0-9]+)/6 \\(Ceres: .*\\); no weights written; the last good checkpoint out\\.json\\.checkpoint is intact$")

train(rc line)
if(NOT rc EQUAL 1 OR NOT line MATCHES "${pattern}")
  message(FATAL_ERROR "expected exit 1 and a divergence after a good round; got ${rc}: ${line}")
endif()
set(round "${CMAKE_MATCH_1}")
if(round LESS 2)
  message(FATAL_ERROR "diverged in round ${round}: no good round before it, so no checkpoint to keep")
endif()
message(STATUS "first run: ${line}")
expect_only(c.json out.json.checkpoint)

# The checkpoint is the state after the last good round: the next round to run is the one that
# diverged (0-based in the file).
file(READ "${OUT}/out.json.checkpoint" checkpoint)
string(JSON next_round GET "${checkpoint}" state round)
string(JSON next_stage GET "${checkpoint}" state stage)
math(EXPR expected_round "${round} - 1")
if(NOT next_stage EQUAL 0 OR NOT next_round EQUAL expected_round)
  message(FATAL_ERROR "the checkpoint is at stage ${next_stage}, round ${next_round}; expected the "
                      "state after the last good round (stage 0, round ${expected_round})")
endif()
string(JSON n_params LENGTH "${checkpoint}" params)
math(EXPR last "${n_params} - 1")
foreach(i RANGE ${last})
  string(JSON type TYPE "${checkpoint}" params ${i})
  if(NOT type STREQUAL "NUMBER")
    message(FATAL_ERROR "params[${i}] of the checkpoint is ${type}")
  endif()
endforeach()
file(SHA256 "${OUT}/out.json.checkpoint" before)

# Resuming loads it (LoadCheckpoint checks format, config, counts and finiteness), reruns the
# bad round, diverges the same way and leaves the checkpoint as it was.
train(rc line --resume out.json.checkpoint)
if(NOT rc EQUAL 1 OR NOT line MATCHES "${pattern}" OR NOT CMAKE_MATCH_1 EQUAL round)
  message(FATAL_ERROR "resumed: expected exit 1 and the divergence at round ${round} again; got ${rc}: ${line}")
endif()
file(SHA256 "${OUT}/out.json.checkpoint" after)
if(NOT before STREQUAL after)
  message(FATAL_ERROR "the resumed run that diverged changed the checkpoint")
endif()
expect_only(c.json out.json.checkpoint)
message(STATUS "resumed: the same divergence, the checkpoint unchanged (${n_params} finite parameters)")
