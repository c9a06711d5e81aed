#!/usr/bin/python3
"""Phase 1 of the paper in the simulated cell: the plug onto the filter's elastic pins.

For each strategy and lateral misalignment, starts the cell's processes on a private DDS
domain, moves the plug above the pins with that offset, runs the task through cellctl
while recording positions and forces, and stops the processes. Prints a table, writes
the records as CSV and plots like the paper's Figures 3 and 4.
"""
import argparse
import csv
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cellproc  # noqa: E402

# Where the parts are (deploy/scenes/phase1.xml): the pins' axis and the seated TCP height.
PINS_X, PINS_Y, SEAT_Z = 0.55, 0.0, 0.04

RUNS = [  # (strategy, offset [mm], expected to succeed)
    ("guarded", 0.0, True), ("guarded", 1.0, True), ("guarded", 2.0, True), ("guarded", 4.0, False),
    ("active-compliance", 0.0, True), ("active-compliance", 2.0, True), ("active-compliance", 3.0, True),
    ("active-compliance", 4.0, True),
]


def run_one(args, strategy, offset_mm, out_dir):
    name = "%s_%0.1fmm" % (strategy, offset_mm)
    csv_path = os.path.join(out_dir, name + ".csv")
    with cellproc.Cell(args.build, args.config, os.path.join(out_dir, "logs", name)) as cell:
        cell.start()
        x = PINS_X + offset_mm * 1e-3
        move = cell.task("move", x=x, y=PINS_Y, z=args.start_z, theta=0.0, speed=0.05)
        if move["state"] != "succeeded":
            return dict(move, csv=None, name=name)
        result = cell.task(strategy, csv=csv_path, seat_z=SEAT_Z, timeout=90)
        result["csv"] = csv_path
        result["name"] = name
        return result


def read_csv(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]} if rows else None


def plot(results, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    shown = [r for r in results if r.get("csv") and os.path.exists(r["csv"]) and os.path.getsize(r["csv"]) > 200]
    if not shown:
        return None
    fig, axes = plt.subplots(len(shown), 2, figsize=(12, 2.6 * len(shown)), squeeze=False)
    for row, r in zip(axes, shown):
        d = read_csv(r["csv"])
        if not d:
            continue
        t = d["t"]
        for key, label in (("x", "x - x0"), ("y", "y - y0"), ("z", "z - z0")):
            row[0].plot(t, [(v - d[key][0]) * 1e3 for v in d[key]], label=label)
        row[0].set_ylabel("position [mm]")
        row[0].set_title("%s, offset %s: %s" % (r["strategy"], r["name"].split("_")[-1], r["state"]), fontsize=9)
        row[0].legend(fontsize=7)
        for key in ("fx", "fy", "fz"):
            row[1].plot(t, d[key], label=key.upper())
        row[1].set_ylabel("force [N]")
        row[1].legend(fontsize=7)
    for a in axes[-1]:
        a.set_xlabel("time [s]")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    return path


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--build", required=True)
    p.add_argument("--config", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--start-z", type=float, default=0.065, help="TCP height at the start, above the pins (heads at 0.053) [m]")
    p.add_argument("--only", help="run only this strategy")
    args = p.parse_args()
    os.makedirs(args.out, exist_ok=True)
    results, unexpected = [], []
    for strategy, offset, expect in RUNS:
        if args.only and strategy != args.only:
            continue
        r = run_one(args, strategy, offset, args.out)
        r.update(strategy=strategy, offset=offset, expected=expect)
        results.append(r)
        ok = r["state"] == "succeeded"
        print("%-18s %4.1f mm  %-9s %s" % (strategy, offset, r["state"], r["reason"]), flush=True)
        if expect and not ok:
            unexpected.append(r)

    print()
    print("%-18s %9s %-10s %-9s %8s %8s %8s %8s" % ("strategy", "offset", "result", "expected", "time[s]",
                                                   "|Fx|max", "|Fy|max", "|Fz|max"))
    with open(os.path.join(args.out, "phase1_results.csv"), "w") as f:
        f.write("strategy,offset_mm,result,expected,time_s,peak_fx,peak_fy,peak_fz,reason\n")
        for r in results:
            pf = r.get("peak_force", [float("nan")] * 3)
            exp = "success" if r["expected"] else "failure"
            print("%-18s %6.1f mm %-10s %-9s %8.2f %8.1f %8.1f %8.1f" % (r["strategy"], r["offset"], r["state"], exp,
                                                                        r.get("elapsed", float("nan")), *pf))
            f.write("%s,%.1f,%s,%s,%.3f,%.2f,%.2f,%.2f,\"%s\"\n" % (r["strategy"], r["offset"], r["state"], exp,
                                                                   r.get("elapsed", float("nan")), *pf,
                                                                   r["reason"].replace('"', "'")))
    png = plot(results, os.path.join(args.out, "phase1.png"))
    print("\nrecords: %s/*.csv, table: %s/phase1_results.csv%s" % (args.out, args.out,
                                                                  ", plot: " + png if png else ""))
    if unexpected:
        print("FAILED: %d run(s) that should succeed did not" % len(unexpected), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
