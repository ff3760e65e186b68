# CTest script: hion-train --snapshots writes one weights file per round and one line per round
# in rounds.tsv; the last snapshot holds the weights of the output file (compared through
# hion-evaluate's report of both, which prints the same figures only for the same weights), and
# every snapshot loads. Usage: cmake -DTRAIN=... -DEVALUATE=... -DCONFIG=... -DOUT=... -P
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
execute_process(COMMAND ${TRAIN} ${CONFIG} -o ${OUT}/final.json --snapshots ${OUT}/snapshots
                        --held-out 8 --quiet
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "hion-train --snapshots failed with ${rc}")
endif()
file(GLOB snapshots ${OUT}/snapshots/round-*.json)
list(LENGTH snapshots count)
if(NOT count EQUAL 5)  # the config's rounds: 1 + 4
  message(FATAL_ERROR "expected 5 snapshots, found ${count}: ${snapshots}")
endif()
file(STRINGS ${OUT}/snapshots/rounds.tsv lines)
list(LENGTH lines line_count)
if(NOT line_count EQUAL 6)  # header + 5 rounds
  message(FATAL_ERROR "expected a header and 5 lines in rounds.tsv, found ${line_count}")
endif()
list(GET lines 0 header)
if(NOT header MATCHES "^round\telapsed_s|^round\tstage\tstage_round\telapsed_s")
  message(FATAL_ERROR "unexpected rounds.tsv header: ${header}")
endif()
function(report file out_var)
  execute_process(COMMAND ${EVALUATE} ${file} --samples 4 --no-oracle RESULT_VARIABLE rc
                  OUTPUT_VARIABLE text)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "hion-evaluate failed on ${file}")
  endif()
  # The first line names the file. (Not REGEX REPLACE "^...": CMake re-anchors ^ after every
  # match and would remove every line.)
  string(FIND "${text}" "\n" newline)
  math(EXPR rest "${newline} + 1")
  string(SUBSTRING "${text}" ${rest} -1 text)
  if(NOT text MATCHES "terminal error +median")
    message(FATAL_ERROR "hion-evaluate printed no terminal error for ${file}:\n${text}")
  endif()
  set(${out_var} "${text}" PARENT_SCOPE)
endfunction()
report(${OUT}/final.json final)
report(${OUT}/snapshots/round-0004.json last)
if(NOT final STREQUAL last)
  message(FATAL_ERROR "the last snapshot is not the output's weights:\n${final}\nvs\n${last}")
endif()
report(${OUT}/snapshots/round-0000.json first)
if(first STREQUAL last)
  message(FATAL_ERROR "the first and last snapshots evaluate the same: snapshots not taken per round")
endif()
