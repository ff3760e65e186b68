#!/bin/sh
# Finished training is not thrown away (issue #14 class 6): when hion-train cannot write its
# weights at the end, it saves them elsewhere, says where and how to put them in place, exits 1,
# and keeps its checkpoint.
#
#   train_unwritable.sh HION_TRAIN CONFIG WORKDIR
#
# An uninterrupted run gives ref.json. Then a run writes its checkpoints to ckpt/ and its weights
# to out/, and out/ is removed as soon as the first checkpoint appears (CONFIG checkpoints every
# 0.02 s over 10 rounds), so that only the final write fails — as a disk that fills up or a
# directory made read-only would make it fail; those cannot be staged without root's bypass of
# permissions. TMPDIR points to tmp/. Asserted: exit status 1; the message names out/out.json,
# says the result was saved to tmp/hion-train-PID-out.json and gives the mv that puts it in
# place; that file is byte-identical to ref.json; the checkpoint is still there.
set -u
train=$1
config=$2
work=$3
rm -rf "$work"
mkdir -p "$work/ref" "$work/run/out" "$work/run/ckpt" "$work/run/tmp"

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

cp "$config" "$work/ref/c.json"
(cd "$work/ref" && "$train" c.json -o ref.json --quiet 2> err.txt) ||
  fail "the reference run failed: $(cat "$work/ref/err.txt")"

cp "$config" "$work/run/c.json"
(cd "$work/run" && TMPDIR="$work/run/tmp" exec "$train" c.json -o out/out.json \
   --checkpoint ckpt/out.json.checkpoint --quiet 2> err.txt) &
pid=$!
waited=0
while [ ! -e "$work/run/ckpt/out.json.checkpoint" ] && [ "$waited" -lt 5000 ] && kill -0 "$pid" 2> /dev/null; do
  sleep 0.005
  waited=$((waited + 5))
done
[ -e "$work/run/ckpt/out.json.checkpoint" ] || fail "no checkpoint appeared: $(cat "$work/run/err.txt")"
rm -rf "$work/run/out"
wait "$pid"
status=$?
message=$(cat "$work/run/err.txt")
echo "hion-train exited $status: $message"
[ "$status" = 1 ] || fail "expected exit status 1, got $status"
saved=$(ls "$work/run/tmp")
case "$saved" in
  hion-train-*-out.json) ;;
  *) fail "expected tmp/hion-train-PID-out.json, found: '$saved'" ;;
esac
case "$message" in
  *"out/out.json"*"saved to $work/run/tmp/$saved instead"*"mv $work/run/tmp/$saved out/out.json"*) ;;
  *) fail "the message does not name out/out.json, the saved file and the mv: $message" ;;
esac
cmp -s "$work/run/tmp/$saved" "$work/ref/ref.json" || fail "the saved weights differ from the reference run's"
[ -e "$work/run/ckpt/out.json.checkpoint" ] || fail "the checkpoint was removed"
echo "PASS: the weights were kept in tmp/$saved, byte-identical to an undisturbed run's"
