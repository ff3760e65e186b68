#!/usr/bin/env bash
# Runs Hion's whole test suite: installs missing Debian packages, configures, builds (-j2), and
# runs CTest. Exit status is CTest's. BUILD_DIR (default: build) picks the build folder.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
build=${BUILD_DIR:-build}
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j2
ctest --test-dir "$build" -j2 --output-on-failure "$@"
