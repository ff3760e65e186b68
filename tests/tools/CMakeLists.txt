# The command line every tool shares (tools/, hion::cli): the parser and the generated help and
# version; then each tool's --help (every flag its documentation lists), --version and run
# without arguments. The flag lists come from the documentation, not from the tools'
# declarations: docs/codegen.md (the flag table), docs/experiments.md and the usage comments at
# the top of each tool's source (trainer/tools/, baselines/tools/, experiments/tools/, examples/plan/).
set_property(DIRECTORY PROPERTY LABELS tools)  # ctest -L tools (tests/README.md)
hion_add_test(cli_test hion::cli)
hion_add_test(save_elsewhere_test hion::cli hion::model)
target_compile_definitions(cli_test PRIVATE HION_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
function(hion_cli_tool_test tool no_arguments_exit)
  if(NOT TARGET ${tool})
    return()
  endif()
  add_test(NAME cli_tool.${tool}
           COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:${tool}> -DNAME=${tool}
                   "-DFLAGS=${ARGN}" -DVERSION=${PROJECT_VERSION}
                   -DNO_ARGUMENTS_EXIT=${no_arguments_exit}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_tool.cmake)
endfunction()
hion_cli_tool_test(hion-train 2 -o --output --init --resume --checkpoint --quiet)
hion_cli_tool_test(hion-evaluate 2 --samples --seed --oracle-intervals --json --no-oracle --quiet)
hion_cli_tool_test(hion-codegen 2 -o --output --scalar --namespace --derivatives --costate --target)
hion_cli_tool_test(hion-train-pinc 2 -o --output --held-out --quiet)
hion_cli_tool_test(hion-sim 2 -o --output --repo --check --plot --quiet)
hion_cli_tool_test(hion-plan 0 --x0 --v0 --ref --steps)  # no arguments: the default weights' plan
# The firmware loop's host programs: no flags but --help and --version; no arguments runs the loop.
hion_cli_tool_test(hion-firmware-host-500 0)
hion_cli_tool_test(hion-firmware-host-2500 0)
# The built tree moved elsewhere (no source path built into a tool; defaults found from where the
# tools and their inputs are).
if(TARGET hion-sim AND TARGET hion-plan)
  set(_scanned)
  foreach(_tool IN ITEMS hion-train hion-evaluate hion-train-pinc hion-codegen)
    if(TARGET ${_tool})
      list(APPEND _scanned $<TARGET_FILE:${_tool}>)
    endif()
  endforeach()
  add_test(NAME tools_moved_tree
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/moved_tree.sh ${PROJECT_SOURCE_DIR}
                   $<TARGET_FILE:hion-sim> $<TARGET_FILE:hion-plan> ${_scanned})
endif()
# Every ```sh block of the README is run by CI as written (.ci/run, scripts/run-tutorial.py).
# Issue #27: every file the shell and Python scripts write goes through
# examples/experiments/atomic_write.py (tools_script_writes scans them, its ALLOWED list names the
# exceptions and why), and the bash scripts' wrapper of it, scripts/lib/atomic_write.sh, does what
# it promises (tools_atomic_write_sh).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME readme_commands_run_by_ci
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/readme_commands_test.py
                   ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/.ci/run)
  add_test(NAME tools_script_writes
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/script_writes_test.py
                   ${PROJECT_SOURCE_DIR})
  add_test(NAME tools_atomic_write_sh
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/atomic_write_sh_test.py
                   ${PROJECT_SOURCE_DIR})
endif()
