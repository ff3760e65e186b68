#!/bin/sh
# examples/experiments/plot.sh DIR... — the command plot.py had before it was written in Python:
# runs plot.py (next to this file) with the same arguments. See plot.py.
exec python3 "$(dirname -- "$0")/plot.py" "$@"
