#!/usr/bin/env bash
# The main job, end to end: installs missing Debian packages, builds, and runs the demo.
# Today: evaluates a T-mano controller for the Van der Pol oscillator and prints its plan.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
build=${BUILD_DIR:-build}
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j2 --target hion-plan
"$build"/examples/plan/hion-plan "$@"
