#!/bin/sh
# Regenerates docs/rejected-inputs.md by running every case of tests/rejected/cases.cmake with
# the tools of a build directory (default: build).   tests/rejected/make-table.sh [BUILD_DIR]
set -eu
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
build=$(cd "${1:-$repo/build}" && pwd)
limit=$((512 * 1024 * 1024))
command -v prlimit > /dev/null || limit=0
exec cmake -DMODE=write -DREJ_REPO="$repo" -DREJ_SOURCE="$here" -DREJ_WORK="$build/rejected-table" \
  -DREJ_TOOL_PATH="$build/trainer:$build/codegen:$build/experiments:$build/baselines" \
  -DREJ_MEMORY_LIMIT="$limit" -DREJ_TABLE="$repo/docs/rejected-inputs.md" -P "$here/make_table.cmake"
