#!/usr/bin/python3
"""Plots a cell-eval table: success rate against the lateral start error, one line per
strategy (and per parameter set / orientation error when the table has several)."""
import csv
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(table, png):
    with open(table) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit("plot_eval: empty table " + table)
    lines = defaultdict(list)
    for r in rows:
        label = r["strategy"]
        if r["variant"] != "clean":
            label += " (%s)" % r["variant"]
        if float(r["angle_deg"]) != 0:
            label += ", %s deg" % r["angle_deg"]
        if r["params"]:
            label += ", " + r["params"]
        lines[label].append((float(r["offset_mm"]), 100 * float(r["success_rate"]), int(r["trials"])))
    fig, ax = plt.subplots(figsize=(7, 4))
    for label, pts in lines.items():
        pts.sort()
        ax.plot([p[0] for p in pts], [p[1] for p in pts], marker="o", label=label)
    ax.set_xlabel("lateral start error [mm]")
    ax.set_ylabel("success rate [%]")
    ax.set_ylim(-5, 105)
    ax.set_title("phase %s, %s trials per point" % (rows[0]["phase"], rows[0]["trials"]))
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(png, dpi=110)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: plot_eval.py TABLE.csv OUT.png")
    main(sys.argv[1], sys.argv[2])
