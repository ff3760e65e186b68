#!/usr/bin/env bash
# Hion — runs a Cortex-M firmware image under qemu-system-arm with semihosting and returns the
# firmware's exit code (main's return value, or exit()'s argument).
#
#   toolchains/qemu-run.sh [options] IMAGE.elf [MACHINE]
#
# MACHINE: mps2-an386 (Cortex-M4F) or mps2-an500 (Cortex-M7). Default: $HION_QEMU_MACHINE, else
# chosen from the image's FPU build attributes (arm-none-eabi-readelf -A: FPv5 -> mps2-an500,
# otherwise mps2-an386).
#
# Options (each also as an environment variable):
#   --timeout SECONDS   HION_QEMU_TIMEOUT   wall-clock limit, default 60
#   --icount SPEC       HION_QEMU_ICOUNT    QEMU -icount, default "shift=0,sleep=off": one
#                                           instruction = 1 ns of virtual time, so SysTick readings
#                                           are deterministic instruction counts (40 instructions
#                                           per 25 MHz tick) and idle time (WFI) is skipped;
#                                           "off" runs without -icount (timers follow the wall clock)
#   --qemu PATH         HION_QEMU           the qemu-system-arm executable
#   -- ARGS...                              further arguments for QEMU
# Output: the firmware's stdout (semihosting) on stdout, its stderr and QEMU's messages on stderr.
#
# Exit status:
#   0..255 except below   the firmware's exit code (by convention 0 = pass; startup.c's fault
#                         handlers exit with 99)
#   77    qemu-system-arm not found (the conventional "skipped" code; CTest: SKIP_RETURN_CODE 77)
#   124   timeout: the firmware did not exit within the limit
#   125   QEMU failed to start or to load the image (its message is on stderr)
#   126   usage error, or IMAGE missing or unreadable
set -u

me=qemu-run.sh
timeout_s=${HION_QEMU_TIMEOUT:-60}
icount=${HION_QEMU_ICOUNT:-shift=0,sleep=off}
qemu=${HION_QEMU:-qemu-system-arm}
extra=()

usage() {
  echo "usage: $me [--timeout S] [--icount SPEC|off] [--qemu PATH] IMAGE [MACHINE] [-- QEMU-ARGS]" >&2
  exit 126
}

positional=()
while [ $# -gt 0 ]; do
  case "$1" in
    --timeout) [ $# -ge 2 ] || usage; timeout_s=$2; shift 2 ;;
    --timeout=*) timeout_s=${1#*=}; shift ;;
    --icount) [ $# -ge 2 ] || usage; icount=$2; shift 2 ;;
    --icount=*) icount=${1#*=}; shift ;;
    --no-icount) icount=off; shift ;;
    --qemu) [ $# -ge 2 ] || usage; qemu=$2; shift 2 ;;
    --qemu=*) qemu=${1#*=}; shift ;;
    -h|--help) sed -n '2,/^set -u/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    --) shift; extra=("$@"); break ;;
    -*) echo "$me: unknown option $1" >&2; usage ;;
    *) positional+=("$1"); shift ;;
  esac
done
[ ${#positional[@]} -ge 1 ] && [ ${#positional[@]} -le 2 ] || usage
image=${positional[0]}
machine=${positional[1]:-${HION_QEMU_MACHINE:-}}

if [ ! -r "$image" ] || [ ! -f "$image" ]; then
  echo "$me: firmware image '$image' not found or unreadable" >&2
  exit 126
fi
case "$timeout_s" in
  ''|*[!0-9.]*) echo "$me: --timeout needs a number of seconds, got '$timeout_s'" >&2; exit 126 ;;
esac

if ! command -v "$qemu" >/dev/null 2>&1; then
  echo "$me: $qemu not found: cannot run firmware (install qemu-system-arm, e.g." \
       "scripts/install-deps.sh --cross)" >&2
  exit 77
fi

if [ -z "$machine" ]; then
  machine=mps2-an386
  readelf=
  for candidate in arm-none-eabi-readelf readelf; do
    if command -v "$candidate" >/dev/null 2>&1; then readelf=$candidate; break; fi
  done
  if [ -n "$readelf" ] && "$readelf" -A "$image" 2>/dev/null | grep -q 'Tag_FP_arch:.*FPv5\|Tag_FP_arch:.*FP for ARMv8'; then
    machine=mps2-an500
  fi
fi

args=(-M "$machine" -nographic -monitor none
      -semihosting-config enable=on,target=native -kernel "$image")
if [ "$icount" != off ] && [ -n "$icount" ]; then
  args+=(-icount "$icount")
fi
args+=("${extra[@]}")

# QEMU's own diagnostics start with its program name: keep a copy of stderr to tell a QEMU
# failure from a firmware that exits with 1.
errlog=$(mktemp "${TMPDIR:-/tmp}/qemu-run.XXXXXX") || exit 126
trap 'rm -f "$errlog"' EXIT
exec 4> >(tee "$errlog" >&2)
tee_pid=$!
timeout -k 5 "$timeout_s" "$qemu" "${args[@]}" < /dev/null 2>&4
status=$?
exec 4>&-
wait "$tee_pid" 2>/dev/null  # let tee finish writing

if [ $status -eq 124 ] || [ $status -eq 137 ]; then
  echo "$me: timeout: $image did not exit within ${timeout_s} s on $machine" \
       "(firmware hung, or it never calls exit()/returns from main)" >&2
  exit 124
fi
if [ $status -ne 0 ] && grep "^$(basename "$qemu"): " "$errlog" | grep -qv "warning"; then
  echo "$me: QEMU failed to run $image on $machine (exit $status)" >&2
  exit 125
fi
exit $status
