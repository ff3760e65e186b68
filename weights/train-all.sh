#!/usr/bin/env bash
# Retrains the shipped controllers from their configs (about an hour on 2 cores; see
# weights/README.md for the measured times). vdp-tracker is fine-tuned from vdp-velocity.
set -euo pipefail
cd "$(dirname "$0")"
train=${HION_TRAIN:-../build/trainer/hion-train}
run() {  # name [--init parent.json]
  local name=$1; shift
  local start=$SECONDS
  "$train" "$name.config.json" -o "$name.json" "$@"
  echo "$name: $((SECONDS - start)) s" | tee -a training-times.txt
}
: > training-times.txt
run double-integrator
run vdp-velocity
run vdp-compare
run vdp-tracker --init vdp-velocity.json
