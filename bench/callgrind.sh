#!/usr/bin/env bash
# Instructions per evaluation of every variant of vdp-compare (hion-eval-loop) under callgrind:
# deterministic, so comparable across runs on a busy machine, where wall-clock times are not.
#
#   bench/callgrind.sh [OUT.json] [N]       default: stdout, N = 1000 evaluations per variant
#
# Counts the instructions executed inside the evaluation loop only (--toggle-collect), libm's
# exp included, and divides by N. Needs valgrind; BUILD_DIR as in bench/run.sh (built if needed).
# OUT.json is written when every variant has been counted, through
# examples/experiments/atomic_write.py (scripts/lib/atomic_write.sh).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/.." && pwd)
. "$repo/scripts/lib/atomic_write.sh"
build=${BUILD_DIR:-$repo/build-bench}
out=${1:-}
n=${2:-1000}
command -v valgrind >/dev/null || { echo "callgrind.sh: valgrind not installed" >&2; exit 1; }
[ -x "$build/bench/hion-eval-loop" ] || cmake --build "$build" -j2 --target hion-eval-loop >&2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
counts() {  # the JSON document, on stdout; status 1 when a variant could not be counted
  local first=1 name ir names
  names=$("$build/bench/hion-eval-loop" --list) || return
  echo "{"
  for name in $names; do
    valgrind --tool=callgrind --callgrind-out-file="$tmp/cg.out" --toggle-collect='*Loop*' \
      "$build/bench/hion-eval-loop" "$name" "$n" --weights "$repo/weights/vdp-compare.json" > /dev/null 2> "$tmp/log" ||
      { echo "callgrind.sh: $name failed under valgrind:" >&2; cat "$tmp/log" >&2; return 1; }
    ir=$(sed -n 's/.*Collected : \([0-9]*\).*/\1/p' "$tmp/log")
    [ -n "$ir" ] || { echo "callgrind.sh: no instruction count for $name" >&2; return 1; }
    [ "$first" = 1 ] || echo ","
    first=0
    printf '  "%s": %s' "$name" "$(python3 -c "print($ir / $n)")"
    echo "callgrind.sh: $name $(python3 -c "print($ir / $n)") instructions per evaluation" >&2
  done
  echo
  echo "}"
}
if [ -n "$out" ]; then write_output "$out" counts; else counts; fi
