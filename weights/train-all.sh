#!/usr/bin/env bash
# Retrains the shipped controllers from their configs (about half an hour on 2 cores; the
# measured times are in training-times.txt). vdp-tracker and the vdp-velocity-k* variants are
# fine-tuned from vdp-velocity; their line in training-times.txt is the fine-tune alone.
# training-times.txt is rewritten after every run with the lines so far, through
# examples/experiments/atomic_write.py (scripts/lib/atomic_write.sh), as hion-train writes weights.
set -euo pipefail
cd "$(dirname "$0")"
. ../scripts/lib/atomic_write.sh
train=${HION_TRAIN:-../build/trainer/hion-train}
train_pinc=${HION_TRAIN_PINC:-../build/baselines/hion-train-pinc}
times=""
record() {  # name start: prints the run's time and adds it to training-times.txt
  local line="$1: $((SECONDS - $2)) s"
  echo "$line"
  times+="$line"$'\n'
  printf '%s' "$times" | write_file training-times.txt
}
run() {  # name [--init parent.json]
  local name=$1; shift
  local start=$SECONDS
  "$train" "$name.config.json" -o "$name.json" "$@"
  record "$name" "$start"
}
printf '' | write_file training-times.txt
run double-integrator
run vdp-velocity
run vdp-compare                                 # the controller of the comparison (Table 1)
run vdp-compare-u20                             # the same with |u| <= 20 and a control term (bounded Table 1)
run vdp-compare-u10                             # and with |u| <= 10
run vdp-tracker-u20-base                        # the bounded tracker of Fig. 9's schedule, then
run vdp-tracker-u20 --init vdp-tracker-u20-base.json  # fine-tuned on points near rest (SETTLING.md)
run vdp-tracker --init vdp-velocity.json
# Fig. 10 (paper §4.5): vdp-velocity fine-tuned to other transient weights κ in L = κ q'².
for kappa in 0.1 0.5 2; do run vdp-velocity-k$kappa --init vdp-velocity.json; done
# The PINC baseline of the comparison (paper Table 1).
start=$SECONDS
"$train_pinc" pinc-vdp.config.json -o pinc-vdp.json
record pinc-vdp "$start"
