# Builds tests/codegen/consumer/ against Hion and checks that hion_add_controller() works:
# the generated headers compile and run, and a changed weights file regenerates them.
#
#   cmake -DMODE=package|subdirectory -DWORK_DIR=... -DHION_SOURCE_DIR=... -DHION_BINARY_DIR=...
#         -DCONSUMER_SOURCE_DIR=... -DWEIGHTS_A=... -DWEIGHTS_B=... -DCMAKE_GENERATOR=...
#         -DCXX=... [-DGENERATOR=<hion-codegen>] [-DWITHOUT_CERES=ON] -P consumer_test.cmake
#
# MODE=package installs the Hion build tree (HION_BINARY_DIR, already built) into a prefix and
# uses find_package(hion). MODE=subdirectory uses add_subdirectory(HION_SOURCE_DIR); with
# GENERATOR it runs that hion-codegen (HION_CODEGEN_EXECUTABLE, as a cross build would),
# without it the consumer builds hion-codegen itself.
#
# WITHOUT_CERES=ON: Ceres is hidden — find_package(Ceres) is disabled and every Ceres header the
# sources could include is replaced by one that stops the compiler (an -isystem folder searched
# before /usr/include) — and Hion is configured with HION_WITH_CERES=OFF. MODE=package then first
# builds that Ceres-free Hion itself (runtime, model, codegen, sim, the firmware example's host
# closed loop, which it runs) and installs it; MODE=subdirectory builds hion-codegen inside the
# consumer. MODE=plain is add_subdirectory(HION_SOURCE_DIR) without EXCLUDE_FROM_ALL and without a
# build type, as a user writes it: the consumer's build type must stay unset, and its `all` must
# build the runtime and the generator only (no trainer, no Ceres).
# Prints how long configuring and building took.
cmake_minimum_required(VERSION 3.25)

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    string(REPLACE ";" " " command "${ARGN}")
    message(FATAL_ERROR "failed (${rc}): ${command}\n${out}\n${err}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
set(weights "${WORK_DIR}/weights.json")
file(COPY_FILE "${WEIGHTS_A}" "${weights}")

set(hidden_ceres)
if(WITHOUT_CERES)
  foreach(name ceres.h jet.h types.h problem.h solver.h cost_function.h autodiff_cost_function.h
               dynamic_autodiff_cost_function.h sized_cost_function.h loss_function.h
               iteration_callback.h manifold.h rotation.h version.h)
    file(WRITE "${WORK_DIR}/hidden-ceres/ceres/${name}"
         "#error \"Ceres is hidden in this test: nothing built here may include <ceres/${name}>\"\n")
  endforeach()
  set(hidden_ceres -DHION_WITH_CERES=OFF -DCMAKE_DISABLE_FIND_PACKAGE_Ceres=ON
      "-DCMAKE_CXX_FLAGS=-isystem ${WORK_DIR}/hidden-ceres")
endif()
if(WITHOUT_CERES)
  set(hidden_label ", Ceres hidden")
endif()
string(TIMESTAMP started "%s")

set(build_type -DCMAKE_BUILD_TYPE=Release)
if(MODE STREQUAL "plain")
  set(build_type)  # the consumer gives none, and Hion must not set one for it
endif()
set(configure "${CMAKE_COMMAND}" -S "${CONSUMER_SOURCE_DIR}" -B "${WORK_DIR}/build"
    -G "${CMAKE_GENERATOR}" -DCMAKE_CXX_COMPILER=${CXX} ${build_type}
    -DHION_CONSUMER_MODE=${MODE} "-DWEIGHTS=${weights}" ${hidden_ceres})
if(MODE STREQUAL "package" AND WITHOUT_CERES)
  # Hion itself without Ceres: configure, build everything it then has, run its closed loop.
  run("${CMAKE_COMMAND}" -S "${HION_SOURCE_DIR}" -B "${WORK_DIR}/hion-build" -G "${CMAKE_GENERATOR}"
      -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_BUILD_TYPE=Release -DHION_BUILD_TESTS=OFF
      -DHION_BUILD_BENCHMARKS=OFF -DHION_BUILD_EXAMPLES=ON ${hidden_ceres})
  run("${CMAKE_COMMAND}" --build "${WORK_DIR}/hion-build" -j2)
  foreach(program hion-codegen codegen/hion-codegen)
    if(EXISTS "${WORK_DIR}/hion-build/${program}")
      set(built_codegen "${WORK_DIR}/hion-build/${program}")
    endif()
  endforeach()
  if(NOT built_codegen)
    message(FATAL_ERROR "the Ceres-free build did not build hion-codegen")
  endif()
  run("${WORK_DIR}/hion-build/examples/firmware/hion-firmware-host-500")
  string(REGEX MATCH "[^\n]*\n?$" last_line "${run_output}")
  message(STATUS "Ceres-free closed loop (hion-firmware-host-500): ${last_line}")
  string(TIMESTAMP built "%s")
  math(EXPR seconds "${built} - ${started}")
  message(STATUS "Hion without Ceres: configure + build + closed loop ${seconds} s")
  run("${CMAKE_COMMAND}" --install "${WORK_DIR}/hion-build" --prefix "${WORK_DIR}/prefix")
  if(NOT EXISTS "${WORK_DIR}/prefix/bin/hion-codegen")
    message(FATAL_ERROR "cmake --install did not install bin/hion-codegen")
  endif()
  list(APPEND configure "-DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix")
  string(TIMESTAMP started "%s")
elseif(MODE STREQUAL "package")
  set(prefix "${WORK_DIR}/prefix")
  run("${CMAKE_COMMAND}" --install "${HION_BINARY_DIR}" --prefix "${prefix}")
  # The install of a build with Ceres: the tools, the plot script and the Cortex-M toolchain.
  foreach(tool hion-codegen hion-train hion-evaluate hion-sim hion-train-pinc)
    if(NOT EXISTS "${prefix}/bin/${tool}")
      message(FATAL_ERROR "cmake --install did not install bin/${tool}")
    endif()
    run("${prefix}/bin/${tool}" --version)
  endforeach()
  foreach(file share/hion/plot.py share/hion/plot.sh share/hion/atomic_write.py
               share/hion/toolchains/arm-cortex-m4f.cmake
               share/hion/toolchains/arm-cortex-m7.cmake share/hion/toolchains/HionFirmware.cmake
               share/hion/toolchains/qemu-run.sh share/hion/toolchains/cortex-m/startup.c)
    if(NOT EXISTS "${prefix}/${file}")
      message(FATAL_ERROR "cmake --install did not install ${file}")
    endif()
  endforeach()
  # The installed hion-sim plots with the installed share/hion/plot.py (issue #27: it looks in
  # its install, not in every directory above it).
  find_program(gnuplot gnuplot)
  if(gnuplot AND EXISTS "${prefix}/bin/hion-sim")
    file(READ "${HION_SOURCE_DIR}/tests/rejected/inputs/good.scenario.json" scenario)
    string(REPLACE "\"good.weights.json\"" "\"${HION_SOURCE_DIR}/tests/rejected/inputs/good.weights.json\""
           scenario "${scenario}")
    file(WRITE "${WORK_DIR}/plot-scenario.json" "${scenario}")
    run("${prefix}/bin/hion-sim" "${WORK_DIR}/plot-scenario.json" -o "${WORK_DIR}/plot-out" --quiet --plot)
    if(NOT EXISTS "${WORK_DIR}/plot-out/trajectory.png")
      message(FATAL_ERROR "the installed hion-sim --plot wrote no trajectory.png")
    endif()
  endif()
  # A firmware project against the install alone, cross-built and run under QEMU.
  find_program(arm_gxx arm-none-eabi-g++)
  if(arm_gxx)
    run("${CMAKE_COMMAND}" -S "${CONSUMER_SOURCE_DIR}/../consumer_firmware" -B "${WORK_DIR}/firmware"
        -G "${CMAKE_GENERATOR}" "-DCMAKE_TOOLCHAIN_FILE=${prefix}/share/hion/toolchains/arm-cortex-m4f.cmake"
        "-DHION_PREFIX=${prefix}" "-DWEIGHTS=${weights}" "-DCONSUMER_MAIN=${CONSUMER_SOURCE_DIR}/main.cpp")
    run("${CMAKE_COMMAND}" --build "${WORK_DIR}/firmware")
    find_program(qemu qemu-system-arm)
    if(qemu)
      get_filename_component(cmake_bin "${CMAKE_COMMAND}" DIRECTORY)
      run("${CMAKE_COMMAND}" -E chdir "${WORK_DIR}/firmware" "${cmake_bin}/ctest" --output-on-failure)
      message(STATUS "consumer firmware (installed toolchain, Cortex-M4F under QEMU): OK")
    else()
      message(STATUS "qemu-system-arm not found: the consumer firmware was built, not run")
    endif()
  else()
    message(STATUS "arm-none-eabi-g++ not found: the consumer firmware against the install skipped")
  endif()
  list(APPEND configure "-DCMAKE_PREFIX_PATH=${prefix}")
else()
  list(APPEND configure "-DHION_SOURCE_DIR=${HION_SOURCE_DIR}")
  if(GENERATOR)
    list(APPEND configure "-DHION_CODEGEN_EXECUTABLE=${GENERATOR}")
  endif()
endif()
run(${configure})
if(MODE STREQUAL "plain")
  file(STRINGS "${WORK_DIR}/build/CMakeCache.txt" build_type_line REGEX "^CMAKE_BUILD_TYPE:")
  if(NOT build_type_line MATCHES "^CMAKE_BUILD_TYPE:[A-Z]+=$")
    message(FATAL_ERROR "add_subdirectory(hion) changed the consumer's build type: ${build_type_line}")
  endif()
  file(STRINGS "${WORK_DIR}/build/CMakeCache.txt" ceres_lines REGEX "^Ceres_DIR:")
  if(ceres_lines AND NOT ceres_lines MATCHES "NOTFOUND")
    message(FATAL_ERROR "add_subdirectory(hion) looked for Ceres by default: ${ceres_lines}")
  endif()
endif()
run("${CMAKE_COMMAND}" --build "${WORK_DIR}/build" -j2)
if(MODE STREQUAL "plain")
  if(NOT EXISTS "${WORK_DIR}/build/hion/codegen/hion-codegen")
    message(FATAL_ERROR "the consumer's build did not build hion-codegen")
  endif()
  foreach(unwanted trainer/hion-train experiments/hion-sim baselines/hion-train-pinc)
    if(EXISTS "${WORK_DIR}/build/hion/${unwanted}")
      message(FATAL_ERROR "the consumer's `all` built hion/${unwanted}, which it did not ask for")
    endif()
  endforeach()
endif()
string(TIMESTAMP built "%s")
math(EXPR seconds "${built} - ${started}")
message(STATUS "consumer (${MODE}${hidden_label}): configure + build ${seconds} s")
run("${WORK_DIR}/build/consumer")
set(first "${run_output}")
message(STATUS "consumer (${MODE}), first weights: ${first}")
set(header "${WORK_DIR}/build/hion_generated/plant_planner/plant_planner.hpp")
file(SHA256 "${header}" first_hash)

# Another model in the same file: the build must regenerate both headers and relink.
file(COPY_FILE "${WEIGHTS_B}" "${weights}")
run("${CMAKE_COMMAND}" --build "${WORK_DIR}/build" -j2)
run("${WORK_DIR}/build/consumer")
set(second "${run_output}")
message(STATUS "consumer (${MODE}), second weights: ${second}")
file(SHA256 "${header}" second_hash)
if(first_hash STREQUAL second_hash OR first STREQUAL second)
  message(FATAL_ERROR "changing the weights file did not regenerate the controller")
endif()
file(REMOVE_RECURSE "${WORK_DIR}")
message(STATUS "consumer (${MODE}): OK")
