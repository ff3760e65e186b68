#!/bin/sh
# SIGTERM and SIGINT during training: hion-train dies of the signal after printing the command
# that resumes it, and that command, run as printed, gives the bytes of an uninterrupted run.
#
#   train_terminated.sh HION_TRAIN CONFIG WORKDIR
#
# CONFIG (inputs/interrupted.config.json) checkpoints every 0.02 s over 10 rounds. For each
# signal, a run is signalled as soon as it has said that its first checkpoint is written (the
# file appears a moment before the line: waiting for the file alone raced with the line, and
# failed once under load); its stderr must say
# "resume with" and give the command, which is then run (with HION_TRAIN for "hion-train") in
# the same directory.
set -u
train=$1
config=$2
work=$3
rm -rf "$work"
mkdir -p "$work/ref"
fail() {
  echo "FAIL: $*" >&2
  exit 1
}
cp "$config" "$work/ref/c.json"
(cd "$work/ref" && "$train" c.json -o ref.json --quiet 2> err.txt) || fail "the uninterrupted run failed"
for signal in TERM INT; do
  dir="$work/$signal"
  mkdir "$dir"
  cp "$config" "$dir/c.json"
  (cd "$dir" && exec "$train" c.json -o out.json 2> err.txt) &
  pid=$!
  waited=0
  while ! grep -q "checkpoint out.json.checkpoint written" "$dir/err.txt" 2> /dev/null &&
    [ "$waited" -lt 3000 ] && kill -0 "$pid" 2> /dev/null; do
    sleep 0.005
    waited=$((waited + 5))
  done
  kill -"$signal" "$pid" 2> /dev/null
  wait "$pid"
  status=$?
  if [ -e "$dir/out.json" ]; then
    echo "SIG$signal: the run finished before the signal; nothing to check"
    continue
  fi
  [ "$status" -gt 128 ] || fail "SIG$signal: exit status $status, expected death by the signal (> 128)"
  grep -q "interrupted; no weights written; the checkpoint out.json.checkpoint" "$dir/err.txt" ||
    fail "SIG$signal: no word of the checkpoint in: $(cat "$dir/err.txt")"
  command=$(grep -A1 "resume with" "$dir/err.txt" | tail -n 1 | sed 's/^ *//')
  case "$command" in
    "hion-train c.json -o out.json --resume out.json.checkpoint") ;;
    *) fail "SIG$signal: unexpected resume command '$command'" ;;
  esac
  (cd "$dir" && eval "\"$train\" ${command#hion-train } --quiet" 2> err2.txt) ||
    fail "SIG$signal: the printed command failed: $(cat "$dir/err2.txt")"
  cmp -s "$dir/out.json" "$work/ref/ref.json" || fail "SIG$signal: resumed weights differ from the uninterrupted run's"
  grep -q "checkpoint out.json.checkpoint written" "$dir/err.txt" ||
    fail "SIG$signal: no line said the checkpoint was written"
  echo "SIG$signal: died of it, printed '$command', which resumed to the same bytes"
done
echo OK
