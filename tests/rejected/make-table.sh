#!/bin/sh
# Regenerates docs/rejected-inputs.md by running every case of tests/rejected/cases.cmake with
# the tools of a build directory (default: build).   tests/rejected/make-table.sh [BUILD_DIR]
# The table is made in a folder of mktemp's and written over docs/rejected-inputs.md through
# examples/experiments/atomic_write.py (nothing is written when a case fails).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
build=$(cd "${1:-$repo/build}" && pwd)
limit=$((512 * 1024 * 1024))
command -v prlimit > /dev/null || limit=0
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
table=$repo/docs/rejected-inputs.md
cmake -DMODE=write -DREJ_REPO="$repo" -DREJ_SOURCE="$here" -DREJ_WORK="$build/rejected-table" \
  -DREJ_TOOL_PATH="$build/trainer:$build/codegen:$build/experiments:$build/baselines" \
  -DREJ_MEMORY_LIMIT="$limit" -DREJ_TABLE="$table" -DREJ_OUTPUT="$scratch/table.md" \
  -P "$here/make_table.cmake"
python3 "$repo/examples/experiments/atomic_write.py" "$table" < "$scratch/table.md"
echo "wrote $table: $(grep -c '^| `rejected\.' "$table") cases"
