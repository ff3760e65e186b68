#!/bin/sh
# Interrupted training (issue #6): hion-train killed with SIGKILL at several moments must leave
# only complete files where its outputs go, and resuming from whatever checkpoint it left must
# give the very bytes of a run that was never interrupted.
#
#   train_interrupted.sh HION_TRAIN CONFIG WORKDIR
#
# CONFIG (inputs/interrupted.config.json) checkpoints every 0.02 s over 10 rounds. First an
# uninterrupted run gives ref.json and its duration T. Then, in a fresh directory each time, a run
# is killed: as soon as its first checkpoint appears, and at 0.25 T, 0.5 T, 0.75 T. After each kill:
#   - out.json, if there, is byte-identical to ref.json (it is only ever renamed into place whole);
#   - out.json.checkpoint, if there, is resumed (hion-train --resume loads and validates it) and the
#     resumed run's out.json is byte-identical to ref.json; with no checkpoint, a fresh run is;
#   - afterwards the directory holds c.json and out.json only: the checkpoint is removed at the end
#     and temporary files a kill left (.out.json.tmp-PID-N, .out.json.checkpoint.tmp-PID-N) are
#     removed by the next successful write of the same file (WriteFileAtomically).
# At least one kill must land mid-run with a checkpoint, or the test says so and fails.
set -u
train=$1
config=$2
work=$3
rm -rf "$work"
mkdir -p "$work"

fail() {
  echo "FAIL: $*" >&2
  exit 1
}
now() { date +%s.%N; }

mkdir "$work/ref"
cp "$config" "$work/ref/c.json"
start=$(now)
(cd "$work/ref" && "$train" c.json -o ref.json --quiet 2> err.txt) || fail "the uninterrupted run failed: $(cat "$work/ref/err.txt")"
T=$(awk -v a="$start" -v b="$(now)" 'BEGIN { printf "%.3f", b - a }')
echo "uninterrupted run: ${T} s"

resumed=0
for moment in checkpoint 0.25 0.5 0.75; do
  dir="$work/kill-$moment"
  mkdir "$dir"
  cp "$config" "$dir/c.json"
  (cd "$dir" && exec "$train" c.json -o out.json --quiet 2> err.txt) &
  pid=$!
  if [ "$moment" = checkpoint ]; then
    waited=0
    while [ ! -e "$dir/out.json.checkpoint" ] && [ "$waited" -lt 3000 ] && kill -0 "$pid" 2> /dev/null; do
      sleep 0.005
      waited=$((waited + 5))
    done
  else
    sleep "$(awk -v t="$T" -v f="$moment" 'BEGIN { printf "%.3f", t * f }')"
  fi
  kill -KILL "$pid" 2> /dev/null
  wait "$pid" 2> /dev/null
  left=$(cd "$dir" && ls -A | tr '\n' ' ')
  echo "killed at $moment: left $left"

  if [ -e "$dir/out.json" ]; then
    cmp -s "$dir/out.json" "$work/ref/ref.json" || fail "killed at $moment: out.json is not the complete weights file"
  fi
  if [ -e "$dir/out.json.checkpoint" ]; then
    (cd "$dir" && "$train" c.json -o out.json --resume out.json.checkpoint --quiet 2> err.txt) ||
      fail "killed at $moment: resuming from its checkpoint failed: $(cat "$dir/err.txt")"
    resumed=$((resumed + 1))
    how="resumed"
  elif [ -e "$dir/out.json" ]; then
    how="finished before the kill"
  else
    (cd "$dir" && "$train" c.json -o out.json --quiet 2> err.txt) ||
      fail "killed at $moment: a fresh run failed: $(cat "$dir/err.txt")"
    how="run again"
  fi
  cmp -s "$dir/out.json" "$work/ref/ref.json" || fail "killed at $moment, $how: the weights differ from the uninterrupted run's"
  rm -f "$dir/err.txt"
  after=$(cd "$dir" && ls -A | tr '\n' ' ')
  [ "$after" = "c.json out.json " ] || fail "killed at $moment, $how: left $after(expected c.json out.json only)"
  echo "killed at $moment, $how: the same bytes as the uninterrupted run; nothing else left"
done
[ "$resumed" -ge 1 ] || fail "no kill landed mid-run with a checkpoint to resume (uninterrupted run: ${T} s)"
echo "OK: $resumed of 4 interrupted runs resumed from their checkpoint to the same bytes"
