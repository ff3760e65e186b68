#!/usr/bin/env python3
"""Prints the axis labels of one hion-sim trajectory, for plot.sh.

    labels.py DIR/metrics.json trajectory-RUN.csv

One line per state and control column of that run: the column, a tab, and "name [unit]" (or the
name alone) as the system declares them (metrics.json "variables"). Prints nothing for a run
without "variables" (metrics written before they existed); plot.sh then uses the column names.
"""
import json
import sys


def main():
    metrics, trajectory = sys.argv[1], sys.argv[2]
    with open(metrics, encoding="utf-8") as f:
        runs = json.load(f).get("runs", [])
    for run in runs:
        if run.get("trajectory") != trajectory:
            continue
        for column, v in run.get("variables", {}).items():
            label = v.get("name", column) + (f" [{v['unit']}]" if v.get("unit") else "")
            print(f"{column}\t{label}")
        return


if __name__ == "__main__":
    main()
