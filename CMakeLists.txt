cmake_minimum_required(VERSION 3.25)
project(hion VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Hamiltonian-informed optimal neural controllers for microcontrollers")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# Release unless asked otherwise — for Hion's own build only: a project that includes Hion with
# add_subdirectory() keeps its own build type.
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Parts that need more than a C++17 compiler and Eigen can be switched off, e.g. for a
# cross build of firmware that only uses the header-only runtime. Included by another project
# (add_subdirectory), Hion builds the runtime and the generator by default; the Ceres parts
# (trainer, hion-sim, baselines), tests, examples and benchmarks are asked for with these options.
option(HION_BUILD_TESTS "Build the GoogleTest suite (needs GoogleTest and Ceres headers)" ${PROJECT_IS_TOP_LEVEL})
option(HION_BUILD_EXAMPLES "Build the host examples" ${PROJECT_IS_TOP_LEVEL})
option(HION_WITH_CERES "Build the parts that need Ceres Solver (trainer, Jet-based tests)" ${PROJECT_IS_TOP_LEVEL})
option(HION_BUILD_BENCHMARKS "Build the benchmarks in bench/ (needs Google Benchmark)" ${PROJECT_IS_TOP_LEVEL})
option(HION_BUILD_FIRMWARE_TESTS "With the tests: cross-build firmware for Cortex-M4F/M7 and run it under QEMU (skipped when arm-none-eabi-g++ is missing)" ON)
option(HION_SANITIZE "Build every host target with AddressSanitizer + UndefinedBehaviorSanitizer (scripts/test-sanitizers.sh); the cross-compiled firmware sub-builds are not affected" OFF)
option(HION_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; scripts/fuzz.sh)" OFF)

# The packages Hion finds (Eigen, nlohmann-json, Ceres, OpenBLAS) are visible to the project
# that includes it: hion_add_system() builds Hion's libraries again in that project's folders.
set(CMAKE_FIND_PACKAGE_TARGETS_GLOBAL ON)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(HionLocations)  # hion_record_locations(): where each tool finds what Hion ships

if(HION_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "HION_FUZZ needs clang++ (libFuzzer, -fsanitize=fuzzer); this is "
                      "${CMAKE_CXX_COMPILER_ID} (${CMAKE_CXX_COMPILER}). Configure a separate build "
                      "with -DCMAKE_CXX_COMPILER=clang++, as scripts/fuzz.sh does.")
endif()

# Sanitizers for the host build: every target below gets them (the firmware is built by separate
# cross sub-builds with their own flags, so it does not). Any UB report is an error.
if(HION_SANITIZE)
  if(CMAKE_CROSSCOMPILING)
    message(FATAL_ERROR "HION_SANITIZE is for host builds; the cross toolchain has no sanitizer runtime")
  endif()
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
if(HION_WITH_CERES)
  find_package(Ceres REQUIRED)
endif()

if(HION_BUILD_TESTS)
  enable_testing()  # before any folder that registers tests (examples/ does too)
endif()

# Libraries, each after those it uses (docs/architecture.md): runtime <- model <- codegen;
# runtime <- sim; with Ceres: runtime <- ocp <- trainer (+ model); ocp <- baselines;
# sim + baselines + trainer <- experiments.
add_subdirectory(runtime)
if(CMAKE_CROSSCOMPILING)
  # A cross build of the runtime (firmware): no host tools; hion_add_controller() runs the
  # generator named by HION_CODEGEN_EXECUTABLE.
  include(codegen/HionCodegen.cmake)
else()
  add_subdirectory(tools)  # hion::cli, the command line of every tool (C++17 std only)
  add_subdirectory(model)
  add_subdirectory(codegen)
  add_subdirectory(sim)  # header-only: nothing to build
endif()
if(HION_WITH_CERES AND NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(ocp)
  add_subdirectory(trainer)
  add_subdirectory(checks)  # the checks every system gets (GoogleTest suite, header-only)
  add_subdirectory(baselines)
  add_subdirectory(experiments)
endif()
# hion_add_system(): Hion's tools for a project's own system (docs/own-plant.md).
include(cmake/HionSystem.cmake)
if(HION_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(HION_BUILD_BENCHMARKS AND HION_WITH_CERES)
  add_subdirectory(bench)
endif()
if(HION_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(HION_FUZZ OR HION_BUILD_TESTS)
  add_subdirectory(fuzz)  # libFuzzer targets (HION_FUZZ) and their replay test (fuzz/README.md)
endif()

# The Cortex-M toolchain files, linker scripts, startup code, HionFirmware.cmake and qemu-run.sh,
# as in the source tree (toolchains/README.md): -DCMAKE_TOOLCHAIN_FILE=<prefix>/share/hion/
# toolchains/arm-cortex-m4f.cmake. Their own tests stay behind.
install(DIRECTORY toolchains/ DESTINATION ${CMAKE_INSTALL_DATADIR}/hion/toolchains
        USE_SOURCE_PERMISSIONS PATTERN tests EXCLUDE)

# Package: find_package(hion) gives hion::runtime.
include(CMakePackageConfigHelpers)
install(EXPORT hionTargets NAMESPACE hion:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hion)
configure_package_config_file(cmake/hionConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/hionConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hion)
# ARCH_INDEPENDENT: a 32-bit firmware build uses the header-only runtime and the (host) generator
# of a 64-bit host install.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/hionConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/hionConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/hionConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hion)
