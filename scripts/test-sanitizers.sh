#!/usr/bin/env bash
# The test suite under AddressSanitizer + UndefinedBehaviorSanitizer (CMake option HION_SANITIZE):
# configures BUILD_DIR (default build-asan), builds with -j2 and runs CTest without the firmware
# label (the cross-compiled firmware has no sanitizer runtime, and is not built here).
#
#   scripts/test-sanitizers.sh [extra ctest arguments, e.g. -R fault_hil]
#
# A sanitizer report fails the test that triggered it (-fno-sanitize-recover=undefined; ASan
# aborts on its first error). Expect the suite to take several times as long as scripts/test.sh.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$repo/build-asan}
jobs=${JOBS:-2}

cmake -S "$repo" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHION_SANITIZE=ON \
      -DHION_BUILD_FIRMWARE_TESTS=OFF -DHION_BUILD_BENCHMARKS=OFF
cmake --build "$build" -j"$jobs"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
ctest --test-dir "$build" -LE firmware --output-on-failure -j"$jobs" "$@"
