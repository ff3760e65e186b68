# One tool's --help, --version and no-argument behaviour (hion::cli, tools/include/hion/cli/cli.h):
#   cmake -DTOOL=path -DNAME=hion-train "-DFLAGS=-o;--init;..." -DVERSION=0.1.0
#         -DNO_ARGUMENTS_EXIT=2 -P cli_tool.cmake
# FLAGS are the flags the tool's documentation lists (tests/tools/CMakeLists.txt says where), not the
# tool's own declarations: --help must mention each of them.
cmake_minimum_required(VERSION 3.25)
set(failures "")

execute_process(COMMAND "${TOOL}" --help RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  list(APPEND failures "--help: exit ${rc}, expected 0")
endif()
if(NOT err STREQUAL "")
  list(APPEND failures "--help: stderr is not empty: ${err}")
endif()
if(NOT out MATCHES "^usage: ${NAME} ")
  list(APPEND failures "--help: stdout does not start with 'usage: ${NAME} '")
endif()
foreach(flag IN LISTS FLAGS -h --help --version)
  # The flag as a word: not a prefix of a longer one (--held-out is not --held-out-samples).
  if(NOT out MATCHES "(^|[^-a-z])${flag}([^-a-z]|$)")
    list(APPEND failures "--help does not mention ${flag}")
  endif()
endforeach()
foreach(status 0 1 2)
  if(NOT out MATCHES "\n  ${status}  ")
    list(APPEND failures "--help does not explain exit status ${status}")
  endif()
endforeach()

execute_process(COMMAND "${TOOL}" --version RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  list(APPEND failures "--version: exit ${rc}, expected 0")
endif()
string(REPLACE "." "\\." version_regex "${VERSION}")
if(NOT out MATCHES "^${NAME} \\(hion ${version_regex}\\)\nreads:  [a-z-]+ version [0-9]+")
  list(APPEND failures "--version: expected '${NAME} (hion ${VERSION})' and the formats read; got: ${out}")
endif()

# Without arguments: a tool that needs some says what is missing, then the usage, on stderr.
execute_process(COMMAND "${TOOL}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL NO_ARGUMENTS_EXIT)
  list(APPEND failures "no arguments: exit ${rc}, expected ${NO_ARGUMENTS_EXIT}")
endif()
if(NO_ARGUMENTS_EXIT EQUAL 2)
  if(NOT err MATCHES "^${NAME}: [^\n]+\nusage: ${NAME} ")
    list(APPEND failures "no arguments: stderr is not a message and the usage: ${err}")
  endif()
  if(NOT out STREQUAL "")
    list(APPEND failures "no arguments: stdout is not empty")
  endif()
endif()

if(failures)
  string(REPLACE ";" "\n  " shown "${failures}")
  message(FATAL_ERROR "${NAME}:\n  ${shown}")
endif()
message("${NAME}: --help, --version and no arguments as expected")
