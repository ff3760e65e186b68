#!/usr/bin/env bash
# The main job, end to end: installs missing Debian packages, builds, and runs the demo.
# Today: loads the shipped double-integrator controller, prints the plan it predicts from one
# observation, and compares its open-loop cost with the direct-transcription optimum.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
build=${BUILD_DIR:-build}
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j2 --target hion-plan
"$build"/examples/plan/hion-plan "$@"
