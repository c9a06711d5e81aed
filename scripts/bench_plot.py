"""Latency histogram of cell-bench: end-to-end latency (wrench measured -> command applied
by cell-motion) against the bare two-hop ping-pong floor, one panel per transport.

usage: bench_plot.py OUT.png NAME=LATENCY.csv [NAME=LATENCY.csv ...]
(the CSVs are written by cell-bench: kind,t_s,latency_us)
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def load(path):
    data = {}
    with open(path) as f:
        for row in csv.DictReader(f):
            data.setdefault(row["kind"], []).append(float(row["latency_us"]))
    return {k: np.array(v) for k, v in data.items()}


def main(argv):
    if len(argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    out, runs = argv[1], [a.split("=", 1) for a in argv[2:]]
    fig, axes = plt.subplots(len(runs), 1, figsize=(9, 3.4 * len(runs)), squeeze=False)
    for ax, (name, path) in zip(axes[:, 0], runs):
        d = load(path)
        e2e = d.get("end_to_end", np.array([]))
        floor = d.get("two_hop_floor", np.array([]))
        hi = max(np.percentile(e2e, 99.9) if e2e.size else 1.0, np.percentile(floor, 99.9) if floor.size else 1.0)
        bins = np.linspace(0, hi * 1.1, 120)
        if floor.size:
            ax.hist(np.clip(floor, 0, bins[-1]), bins=bins, alpha=0.6, color="tab:gray",
                    label="bare ping-pong, two hops (n=%d)" % floor.size)
        if e2e.size:
            ax.hist(np.clip(e2e, 0, bins[-1]), bins=bins, alpha=0.7, color="tab:blue",
                    label="end to end: wrench measured -> command applied (n=%d)" % e2e.size)
            for q, style in ((50, "-"), (99, "--")):
                ax.axvline(np.percentile(e2e, q), color="tab:blue", ls=style, lw=1,
                           label="end to end p%d = %.0f us" % (q, np.percentile(e2e, q)))
        if floor.size:
            for q, style in ((50, "-"), (99, "--")):
                ax.axvline(np.percentile(floor, q), color="black", ls=style, lw=1,
                           label="floor p%d = %.0f us" % (q, np.percentile(floor, q)))
        ax.set_yscale("log")
        ax.set_xlabel("latency [us] (values beyond the p99.9 shown in the last bin)")
        ax.set_ylabel("samples")
        ax.set_title("cell-bench, %s" % name)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
