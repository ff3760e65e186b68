#!/usr/bin/env bash
# Runs Hion's whole test suite: installs missing Debian packages (with the Cortex-M cross
# toolchain and QEMU, so the firmware tests run too; HION_NO_CROSS=1 skips those packages and
# CTest then says it skipped the firmware tests), configures, builds (-j2), and runs CTest.
# Exit status is CTest's. BUILD_DIR (default: build) picks the build folder.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${HION_NO_CROSS:-0}" = 1 ]; then scripts/install-deps.sh; else scripts/install-deps.sh --cross; fi
build=${BUILD_DIR:-build}
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j2
ctest --test-dir "$build" -j2 --output-on-failure "$@"
