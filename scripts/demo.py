#!/usr/bin/python3
"""The paper's assembly phases in the simulated cell, across its processes over DDS.

For each run (phase, strategy, lateral misalignment) it starts the cell's processes on a
private DDS domain with the phase's configuration, moves the part to its start pose plus
the offset, runs the task through cellctl while recording positions and forces, and stops
the processes. Prints a table, writes the records as CSV and plots like the paper's
figures: Phase 1 as Figures 3 and 4 (x, y, z and Fx, Fy, Fz), Phase 2 as Figure 7
(x, y, theta and Fx, Fy, Mz).
"""
import argparse
import csv
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cellproc  # noqa: E402

CONFIG_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "deploy", "config")

# phase: (configuration, start pose (None: where the cell starts), runs)
# a run: (strategy, lateral offset along x [mm], expected to succeed)
PHASES = {
    1: ("cell-sim.yaml", (0.55, 0.0, 0.065, 0.0), [
        ("guarded", 0.0, True), ("guarded", 1.0, True), ("guarded", 2.0, True), ("guarded", 4.0, False),
        ("active-compliance", 0.0, True), ("active-compliance", 2.0, True), ("active-compliance", 3.0, True),
        ("active-compliance", 4.0, True)]),
    2: ("cell-sim-phase2.yaml", None, [
        ("c-surface", 0.0, True), ("hybrid-tool", 0.0, False), ("hybrid-fixed", 0.0, False)]),
}


def run_one(args, phase, strategy, offset_mm, out_dir):
    config_name, start, _ = PHASES[phase]
    name = "phase%d_%s_%0.1fmm" % (phase, strategy, offset_mm)
    csv_path = os.path.join(out_dir, name + ".csv")
    config = os.path.join(CONFIG_DIR, config_name)
    with cellproc.Cell(args.build, config, os.path.join(out_dir, "logs", name)) as cell:
        cell.start()
        if start is not None:
            x, y, z, theta = start
            move = cell.task("move", x=x + offset_mm * 1e-3, y=y, z=z, theta=theta, speed=0.05)
            if move["state"] != "succeeded":
                return dict(move, csv=None, name=name)
        result = cell.task(strategy, csv=csv_path, timeout=120)
        result["csv"] = csv_path
        result["name"] = name
        return result


def read_csv(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]} if rows else None


def plot(results, path, phase):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import math
    shown = [r for r in results if r.get("csv") and os.path.exists(r["csv"]) and os.path.getsize(r["csv"]) > 200]
    if not shown:
        return None
    fig, axes = plt.subplots(len(shown), 2, figsize=(12, 2.6 * len(shown)), squeeze=False)
    for row, r in zip(axes, shown):
        d = read_csv(r["csv"])
        if not d:
            continue
        t = d["t"]
        for key, label in (("x", "x - x0"), ("y", "y - y0")) + ((("z", "z - z0"),) if phase == 1 else ()):
            row[0].plot(t, [(v - d[key][0]) * 1e3 for v in d[key]], label=label)
        row[0].set_ylabel("position [mm]")
        row[0].set_title("phase %d, %s, offset %s: %s" % (phase, r["strategy"], r["name"].split("_")[-1],
                                                          r["state"]), fontsize=9)
        row[0].legend(fontsize=7, loc="upper left")
        if phase == 2:
            theta = row[0].twinx()
            theta.plot(t, [math.degrees(v) for v in d["theta"]], color="k", linestyle="--", label="theta")
            theta.set_ylabel("theta [deg]")
            theta.legend(fontsize=7, loc="lower left")
        for key in ("fx", "fy") + (("fz",) if phase == 1 else ()):
            row[1].plot(t, d[key], label=key.upper())
        row[1].set_ylabel("force [N]")
        row[1].legend(fontsize=7, loc="upper left")
        if phase == 2:
            mz = row[1].twinx()
            mz.plot(t, d["mz"], color="k", linestyle="--", label="Mz")
            mz.set_ylabel("torque [N*m]")
            mz.legend(fontsize=7, loc="lower left")
    for a in axes[-1]:
        a.set_xlabel("time [s]")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    return path


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--build", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--phases", default=",".join(str(k) for k in PHASES), help="comma-separated, e.g. 1,2")
    p.add_argument("--only", help="run only this strategy")
    args = p.parse_args()
    os.makedirs(args.out, exist_ok=True)
    phases = [int(x) for x in args.phases.split(",")]
    for ph in phases:
        if ph not in PHASES:
            p.error("--phases: %d is not one of %s" % (ph, sorted(PHASES)))
    results, unexpected = [], []
    for phase in phases:
        for strategy, offset, expect in PHASES[phase][2]:
            if args.only and strategy != args.only:
                continue
            r = run_one(args, phase, strategy, offset, args.out)
            r.update(phase=phase, strategy=strategy, offset=offset, expected=expect)
            results.append(r)
            ok = r["state"] == "succeeded"
            print("phase %d %-18s %4.1f mm  %-9s %s" % (phase, strategy, offset, r["state"], r["reason"]), flush=True)
            if expect and not ok:
                unexpected.append(r)

    print()
    print("%-5s %-18s %9s %-10s %-9s %8s %8s %8s %8s" % ("phase", "strategy", "offset", "result", "expected",
                                                        "time[s]", "|Fx|max", "|Fy|max", "|Fz|max"))
    with open(os.path.join(args.out, "results.csv"), "w") as f:
        f.write("phase,strategy,offset_mm,result,expected,time_s,peak_fx,peak_fy,peak_fz,reason\n")
        for r in results:
            pf = r.get("peak_force", [float("nan")] * 3)
            exp = "success" if r["expected"] else "failure"
            print("%-5d %-18s %6.1f mm %-10s %-9s %8.2f %8.1f %8.1f %8.1f" % (
                r["phase"], r["strategy"], r["offset"], r["state"], exp, r.get("elapsed", float("nan")), *pf))
            f.write("%d,%s,%.1f,%s,%s,%.3f,%.2f,%.2f,%.2f,\"%s\"\n" % (
                r["phase"], r["strategy"], r["offset"], r["state"], exp, r.get("elapsed", float("nan")), *pf,
                r["reason"].replace('"', "'")))
    pngs = []
    for phase in phases:
        png = plot([r for r in results if r["phase"] == phase], os.path.join(args.out, "phase%d.png" % phase), phase)
        if png:
            pngs.append(png)
    print("\nrecords: %s/*.csv, table: %s/results.csv, plots: %s" % (args.out, args.out, ", ".join(pngs)))
    if unexpected:
        print("FAILED: %d run(s) that should succeed did not" % len(unexpected), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
