#!/usr/bin/env bash
# The main job, end to end, with the shipped weights: installs missing Debian packages (with the
# Cortex-M cross toolchain and QEMU), builds, then
#   1. prints the plan of the trained double-integrator controller against the optimum,
#   2. runs the firmware loop — the paper's comparison scenario, Van der Pol at 1 kHz with the
#      generated float controller for vdp-compare — on the host,
#   3. cross-compiles the same firmware for Cortex-M4F, runs it under QEMU and compares its
#      trajectory with the host's.
# BUILD_DIR (default: build) picks the build folder.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh --cross
build=${BUILD_DIR:-build}
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j2 --target hion-plan hion-firmware-host-500 hion_compare_outputs

echo "== 1. A trained plan (weights/double-integrator.json) against the direct-transcription optimum"
"$build"/examples/plan/hion-plan --x0 0 --ref 1 --steps 8

echo
echo "== 2. Firmware loop on the host: x(0) = (1, 0), x_r 0 -> -0.5 -> 0.75 -> 1.0, a sample every 0.5 s"
echo "   (columns: t, plant x0 x1, predicted x0 x1, command u, reference; one line every 50 ms)"
"$build"/examples/firmware/hion-firmware-host-500 > "$build"/firmware-loop-host.txt
sed -n '2,4p;100,102p' "$build"/firmware-loop-host.txt
echo "   ..."
tail -n 3 "$build"/firmware-loop-host.txt

echo
echo "== 3. The same firmware on an emulated Cortex-M4F (QEMU mps2-an386)"
ctest --test-dir "$build" -R '^firmware_loop_500_m4f$' --output-on-failure | grep -E 'Test|tests passed|Skipped|skipped' || true
size_file=$(ls "$build"/firmware/control_loop-m4f/hion_firmware_500.size.txt 2>/dev/null || true)
[ -n "$size_file" ] && head -n 1 "$size_file"
