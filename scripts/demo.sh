#!/usr/bin/env bash
# The main job, end to end, with the shipped weights: installs missing Debian packages (with the
# Cortex-M cross toolchain and QEMU), builds, then
#   1. prints the plan of the trained double-integrator controller against the optimum,
#   2. runs the firmware loop — the paper's comparison scenario, Van der Pol at 1 kHz with the
#      generated float controller for vdp-compare — on the host,
#   3. cross-compiles the same firmware for Cortex-M4F, runs it under QEMU and compares its
#      trajectory with the host's.
# BUILD_DIR (default: build) picks the build folder. The files it writes there (the host loop's
# output, the Cortex-M log) go through scripts/lib/atomic_write.sh: never through a planted link.
set -euo pipefail
cd "$(dirname "$0")/.."
. scripts/lib/atomic_write.sh
scripts/install-deps.sh --cross
build=${BUILD_DIR:-build}
# The shipped weights and the firmware tests, whatever an existing build folder was configured
# with (the quick start points HION_FIRMWARE_WEIGHTS at its own controller).
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DHION_BUILD_TESTS=ON \
      -DHION_BUILD_FIRMWARE_TESTS=ON -DHION_FIRMWARE_WEIGHTS="$PWD/weights/vdp-compare.json"
# Step 3's cross build includes the Cortex-M form of the header, which a host target generates.
cmake --build "$build" -j2 --target hion-plan hion-firmware-host-500 hion_compare_outputs \
      vdp_compare_controller_cortex_m_header

echo "== 1. A trained plan (weights/double-integrator.json) against the direct-transcription optimum"
"$build"/examples/plan/hion-plan --x0 0 --ref 1 --steps 8

echo
echo "== 2. Firmware loop on the host: x(0) = (1, 0), x_r 0 -> -0.5 -> 0.75 -> 1.0, a sample every 0.5 s"
echo "   (columns: t, plant x0 x1, predicted x0 x1, command u, reference; one line every 50 ms)"
write_output "$build"/firmware-loop-host.txt "$build"/examples/firmware/hion-firmware-host-500
sed -n '2,4p;100,102p' "$build"/firmware-loop-host.txt
echo "   ..."
tail -n 3 "$build"/firmware-loop-host.txt

echo
echo "== 3. The same firmware on an emulated Cortex-M4F (QEMU mps2-an386), compared with the host"
# The cross build, the QEMU run and the comparison are CTest's firmware_loop_500_m4f (with its
# fixture firmware_build_control_loop_m4f). A skip (no cross compiler or QEMU) is a failure
# here: the script installed them.
log="$build"/demo-cortex-m4f.log
if ! write_log "$log" ctest --test-dir "$build" -R '^firmware_loop_500_m4f$' --output-on-failure ||
   grep -qE 'Not Run|\*\*\*Skipped|No tests were found' "$log"; then
  cat "$log" >&2
  echo "demo.sh: the Cortex-M4F firmware did not build, run or match the host (log: $log)" >&2
  exit 1
fi
grep -E 'Test +#|tests passed' "$log"
size_file="$build"/firmware/control_loop-m4f/hion_firmware_500.size.txt
[ -f "$size_file" ] || { echo "demo.sh: no size report $size_file" >&2; exit 1; }
head -n 1 "$size_file"
