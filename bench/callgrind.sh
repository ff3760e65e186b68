#!/usr/bin/env bash
# Instructions per evaluation of every variant of vdp-compare (hion-eval-loop) under callgrind:
# deterministic, so comparable across runs on a busy machine, where wall-clock times are not.
#
#   bench/callgrind.sh [OUT.json] [N]       default: stdout, N = 1000 evaluations per variant
#
# Counts the instructions executed inside the evaluation loop only (--toggle-collect), libm's
# exp included, and divides by N. Needs valgrind; BUILD_DIR as in bench/run.sh (built if needed).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/.." && pwd)
build=${BUILD_DIR:-$repo/build-bench}
out=${1:-/dev/stdout}
n=${2:-1000}
command -v valgrind >/dev/null || { echo "callgrind.sh: valgrind not installed" >&2; exit 1; }
[ -x "$build/bench/hion-eval-loop" ] || cmake --build "$build" -j2 --target hion-eval-loop >&2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
{
  echo "{"
  first=1
  for name in $("$build/bench/hion-eval-loop" --list); do
    valgrind --tool=callgrind --callgrind-out-file="$tmp/cg.out" --toggle-collect='*Loop*' \
      "$build/bench/hion-eval-loop" "$name" "$n" --weights "$repo/weights/vdp-compare.json" > /dev/null 2> "$tmp/log"
    ir=$(sed -n 's/.*Collected : \([0-9]*\).*/\1/p' "$tmp/log")
    [ "$first" = 1 ] || echo ","
    first=0
    printf '  "%s": %s' "$name" "$(python3 -c "print($ir / $n)")"
    echo "callgrind.sh: $name $(python3 -c "print($ir / $n)") instructions per evaluation" >&2
  done
  echo
  echo "}"
} > "$out"
