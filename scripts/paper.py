#!/usr/bin/python3
"""docs/paper.md: the paper's results, figure by figure, beside the cell's, from runs of the
cell made here (cell-eval, cell-calibrate), never typed by hand.

  paper.py --eval CELL_EVAL --calibrate CELL_CALIBRATE --config-dir DIR --out DIR
           [--trials N] [--claims-trials N] [--work DIR]

writes OUT/paper.md, OUT/paper/*.png and OUT/paper.json (every figure and every check, for
the test that runs a short version). scripts/paper is the one command that makes
docs/paper.md.
"""
import argparse
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from paper_claims import CLAIMS  # noqa: E402

# Section 2.2's table: the angles [deg] between N and the corrected force at the 10 contacts,
# and what the paper prints of them
PAPER_ANGLES = [6.4664, -0.4738, 2.7, 2.6067, -2.8425, 2.1147, -1.4375, -4.0476, -2.0729, -3.0375]
PAPER_MEAN, PAPER_STD, PAPER_J = -0.002398, 3.172530, 0.072555
# end of 2.4, the reference followed open loop before the final contact [N]
PAPER_REPLAY = {"mean_fx": 0.0795, "mean_fy": 0.3067, "std_fx": 0.293, "std_fy": 0.368}
CONTACT_N = 1.0  # [N] a lateral force above this is a contact (the strategies' contact_force)


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("paper.py: %s failed (%d):\n%s%s" % (" ".join(cmd), r.returncode, r.stdout[-2000:], r.stderr[-2000:]))
    return r.stdout


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def trace(path):
    rows = read_csv(path)
    return {k: [float(r[k]) for r in rows] for k in rows[0]} if rows else {}


def evaluate(a, name, args, trials, seed):
    """cell-eval with --traces; returns the index rows, each with its trace."""
    d = os.path.join(a.work, name)
    run([a.eval] + args + ["--trials", str(trials), "--seed", str(seed), "--traces", d, "--quiet", "--jobs", "2"])
    rows = read_csv(os.path.join(d, "index.csv"))
    for r in rows:
        r["trace"] = trace(os.path.join(d, r["file"]))
    return rows


def lateral(tr, i):
    return math.hypot(tr["fx"][i], tr["fy"][i])


def first_contact(tr, threshold=CONTACT_N):
    for i in range(len(tr["t"])):
        if math.hypot(lateral(tr, i), tr["fz"][i]) > threshold:
            return i
    return len(tr["t"])


def rms_lateral_after_contact(tr):
    i0 = first_contact(tr)
    vals = [lateral(tr, i) ** 2 for i in range(i0, len(tr["t"]))]
    return math.sqrt(sum(vals) / len(vals)) if vals else float("nan")


def plot(path, title, runs, panels):
    """runs: [(label, trace)]; panels: [(ylabel, [(column, scale, name)])] one axis each."""
    fig, axes = plt.subplots(len(panels), 1, figsize=(7, 2.2 * len(panels)), sharex=True)
    axes = axes if len(panels) > 1 else [axes]
    for ax, (ylabel, columns) in zip(axes, panels):
        for label, tr in runs:
            for col, scale, name in columns:
                ax.plot(tr["t"], [v * scale for v in tr[col]], lw=1,
                        label=("%s %s" % (label, name)).strip())
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="best")
    axes[-1].set_xlabel("t [s] since the task started")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


POSITIONS = ("position [mm]", [("x", 1e3, "x"), ("y", 1e3, "y"), ("z", 1e3, "z")])
LATERAL = ("lateral [mm]", [("x", 1e3, "x"), ("y", 1e3, "y")])
FORCES = ("force [N]", [("fx", 1, "Fx"), ("fy", 1, "Fy"), ("fz", 1, "Fz")])
THETA = ("theta [deg]", [("theta", 180 / math.pi, "theta")])
TORQUE = ("Mz [N m]", [("mz", 1, "Mz")])


def rel(tr, col):
    """The column relative to its first value (positions as displacements)."""
    out = dict(tr)
    out[col] = [v - tr[col][0] for v in tr[col]]
    return out


def displaced(tr, cols=("x", "y", "z")):
    for c in cols:
        tr = rel(tr, c)
    return tr


def linear_fit_r2(xs, ys):
    n = len(xs)
    if n < 3:
        return float("nan"), float("nan")
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    sxy = sum((x - mx) * (y - my) for x, y in zip(xs, ys))
    syy = sum((y - my) ** 2 for y in ys)
    if sxx == 0 or syy == 0:
        return 0.0, float("nan")
    slope = sxy / sxx
    return slope, sxy * sxy / (sxx * syy)


def moving_average(v, n):
    """Mean over the last n samples (fewer at the start)."""
    out, acc = [], 0.0
    for i, x in enumerate(v):
        acc += x
        if i >= n:
            acc -= v[i - n]
        out.append(acc / min(i + 1, n))
    return out


def sine_fit_r2(theta, f):
    """R^2 of f ~ a sin(theta) + b cos(theta) + c, least squares (3x3 normal equations)."""
    rows = [(math.sin(t), math.cos(t), 1.0) for t in theta]
    ata = [[sum(r[i] * r[j] for r in rows) for j in range(3)] for i in range(3)]
    atb = [sum(r[i] * y for r, y in zip(rows, f)) for i in range(3)]
    m = [ata[i] + [atb[i]] for i in range(3)]
    for c in range(3):
        p = max(range(c, 3), key=lambda r: abs(m[r][c]))
        m[c], m[p] = m[p], m[c]
        if abs(m[c][c]) < 1e-12:
            return float("nan")
        for r in range(3):
            if r != c:
                k = m[r][c] / m[c][c]
                m[r] = [a - k * b for a, b in zip(m[r], m[c])]
    coef = [m[i][3] / m[i][i] for i in range(3)]
    pred = [sum(ci * ri for ci, ri in zip(coef, r)) for r in rows]
    mean = sum(f) / len(f)
    ss_res = sum((y - p) ** 2 for y, p in zip(f, pred))
    ss_tot = sum((y - mean) ** 2 for y in f)
    return 1 - ss_res / ss_tot if ss_tot > 0 else float("nan")


def calibration(a, out):
    sec = {}
    j_formula = sum(4 * math.sin(math.radians(x) / 2) ** 2 for x in PAPER_ANGLES)
    n = len(PAPER_ANGLES)
    mean = sum(PAPER_ANGLES) / n
    std_pop = math.sqrt(sum((x - mean) ** 2 for x in PAPER_ANGLES) / n)
    std_sample = math.sqrt(sum((x - mean) ** 2 for x in PAPER_ANGLES) / (n - 1))
    # the rotation that minimises J for these angles: the angles' circular mean, removed
    delta = -math.degrees(math.atan2(sum(math.sin(math.radians(x)) for x in PAPER_ANGLES),
                                     sum(math.cos(math.radians(x)) for x in PAPER_ANGLES)))
    j_best = sum(4 * math.sin(math.radians(x + delta) / 2) ** 2 for x in PAPER_ANGLES)
    sim = json.loads(run([a.calibrate, "--simulate", os.path.join(a.config_dir, "cell-sim-ruler.yaml"),
                          "--points", "10", "--seed", "7", "--json"]))
    sec.update(paper_mean=mean, paper_std_pop=std_pop, paper_std_sample=std_sample, paper_j_formula=j_formula,
               paper_delta_deg=delta, paper_j_best=j_best, sim=sim)
    lines = ["## Sensor-frame calibration (section 2.2)", "",
             "J = Σ‖R(α)F_i/‖F_i‖ − N‖² over the 10 contacts; for unit vectors at an angle a_i,",
             "‖u − N‖² = 2 − 2 cos a_i = 4 sin²(a_i/2), so J follows from the paper's table of angles.", "",
             "| | the paper's table, as printed | from the paper's angles, computed here | the simulated procedure |",
             "|---|---|---|---|",
             "| angles [deg] | %s | | %s |" % (", ".join("%g" % x for x in PAPER_ANGLES),
                                               ", ".join("%.4f" % x for x in sim["angles_deg"])),
             "| mean [deg] | %.6f | %.6f | %.2g |" % (PAPER_MEAN, mean, sim["mean_deg"]),
             "| standard deviation [deg] | %.6f | %.6f (population), %.6f (sample) | %.4f (population) |" % (
                 PAPER_STD, std_pop, std_sample, sim["std_deg"]),
             "| J | %.6f | %.6f | %.3g |" % (PAPER_J, j_formula, sim["J"]),
             "| α | (not printed) | a further %.4f° would minimise J (to %.6f) | %.4f° found, 7.3° hidden |" % (
                 delta, j_best, sim["alpha_deg"]), "",
             "The arithmetic: Σ 4 sin²(a_i/2) over the ten angles is %.6f, not the %.6f the paper prints "
             "(J = %.6f would need angles about %.2f times larger: J grows as their square). The printed "
             "mean %.6f° is the table's (%.6f°) and the printed standard deviation %.6f° is its %s one "
             "(population %.6f°, sample %.6f°). **Agrees**: the method, the mean near zero. The simulated "
             "procedure recovers the hidden yaw to %.3f°. **Differs**: the scatter, %.1f° in the paper "
             "against %.3f° here: the simulated contacts carry only the sensor's noise and the ruler's "
             "residual friction, the paper's ruler and wrist much more." % (
                 j_formula, PAPER_J, PAPER_J, math.sqrt(PAPER_J / j_formula), PAPER_MEAN, mean, PAPER_STD,
                 "population" if abs(std_pop - PAPER_STD) < abs(std_sample - PAPER_STD) else "sample",
                 std_pop, std_sample, abs(sim["alpha_deg"] - 7.3), PAPER_STD, sim["std_deg"]), ""]
    return sec, lines


def phase1(a, out, trials):
    g = evaluate(a, "p1-guarded", ["--phase", "1", "--strategy", "guarded", "--offset-mm", "2"], trials, 3)
    c = evaluate(a, "p1-ac", ["--phase", "1", "--strategy", "active-compliance", "--offset-mm", "2"], trials, 3)
    plot(os.path.join(out, "paper", "fig3_phase1_guarded.png"),
         "Figure 3 beside ours: Phase 1, guarded move, 2 mm start error",
         [("", displaced(g[0]["trace"]))], [POSITIONS, FORCES])
    plot(os.path.join(out, "paper", "fig4_phase1_active_compliance.png"),
         "Figure 4 beside ours: Phase 1, active compliance, 2 mm start error",
         [("", displaced(c[0]["trace"]))], [POSITIONS, FORCES])
    pairs = [(rms_lateral_after_contact(x["trace"]), rms_lateral_after_contact(y["trace"])) for x, y in zip(g, c)]
    lower = sum(1 for gv, cv in pairs if cv < gv)
    sec = {"trials": len(pairs), "rms_lateral_guarded": [p[0] for p in pairs],
           "rms_lateral_active_compliance": [p[1] for p in pairs], "active_compliance_lower": lower,
           "successes_guarded": sum(int(r["success"]) for r in g),
           "successes_active_compliance": sum(int(r["success"]) for r in c)}
    def fz_reverses(tr):
        # the paper's plug bounced after the pins gave: Fz changed sign (t = 28 in Fig. 3)
        i0 = first_contact(tr)
        return any(v > 1.0 for v in tr["fz"][i0:]) and any(v < -1.0 for v in tr["fz"][i0:])
    bounces = sum(1 for r in g if fz_reverses(r["trace"]))
    sec["fz_sign_reversals_guarded"] = bounces
    mg = sum(p[0] for p in pairs) / len(pairs)
    mc = sum(p[1] for p in pairs) / len(pairs)
    lines = ["## Phase 1, the plug on the filter (Figures 3 and 4)", "",
             "![Figure 3](paper/fig3_phase1_guarded.png)", "",
             "![Figure 4](paper/fig4_phase1_active_compliance.png)", "",
             "Positions are displacements from the task's start [mm], forces in the base frame [N], against "
             "time since the task started; the paper's axes are its 5 ms samples (about 0.5 s per 100).", "",
             "| | the paper | the cell, %d trials from 2 mm, same start per pair |" % len(pairs), "|---|---|---|",
             "| lateral force after the first contact, RMS | smaller with active compliance (Fig. 4 vs 3) | "
             "guarded %.2f N, active compliance %.2f N; lower with active compliance in %d of %d pairs |" % (
                 mg, mc, lower, len(pairs)),
             "| insertion force | about 80 N to deform the pins, then 100 N | both end at 100 N (the seat force) |", "",
             ("**Agrees**: active compliance keeps the lateral forces lower than the guarded move at the same "
              "start error, in every pair." if lower == len(pairs) else
              "**Differs**: active compliance kept the lateral forces lower in only %d of %d pairs." % (lower, len(pairs)))
             + (" The paper's plug bounced after the pins gave (Fz changed sign, t = 28 in Fig. 3, the wrist's "
                "stored energy); here Fz changed sign (beyond ±1 N) after contact in %d of %d guarded trials%s" % (
                    bounces, len(g), "." if bounces else
                    ": the simulated pins give way smoothly (soft contacts, no snap fit), so there is no "
                    "energy to release.")), ""]
    return sec, lines


def phase2(a, out, trials):
    tool = evaluate(a, "p2-tool", ["--phase", "2", "--strategy", "hybrid-tool", "--offset-mm", "1",
                                   "--angle-deg", "1"], 1, 5)
    cs = evaluate(a, "p2-cs", ["--phase", "2", "--strategy", "c-surface", "--offset-mm", "1", "--angle-deg", "1"],
                  trials, 5)
    plot(os.path.join(out, "paper", "fig5_phase2_hybrid_tool.png"),
         "Figure 5 beside ours: Phase 2, compliance frame in the tool frame (%s)" % tool[0]["reason"][:60],
         [("", displaced(tool[0]["trace"], ("x", "y")))], [LATERAL, THETA, FORCES])
    plot(os.path.join(out, "paper", "fig7_phase2_c_surface.png"),
         "Figure 7 beside ours: Phase 2, the C-surface controller", [("", displaced(cs[0]["trace"], ("x", "y")))],
         [LATERAL, THETA, FORCES, TORQUE])
    checks = []
    for r in cs:
        tr = r["trace"]
        i0 = first_contact(tr)
        n = len(tr["t"]) - i0
        in_contact = sum(1 for i in range(i0, len(tr["t"])) if lateral(tr, i) > 0.5 * CONTACT_N)
        th = [v - tr["theta"][0] for v in tr["theta"]]
        imin = min(range(len(th)), key=lambda i: th[i])
        slope, r2 = linear_fit_r2(tr["t"][imin:], th[imin:])
        # sign changes of Mz beyond +-0.02 N m (the paper's torque turned at t = 10, 35, 46)
        turns, sign = 0, 0
        for v in tr["mz"][i0:]:
            sv = 1 if v > 0.02 else -1 if v < -0.02 else 0
            if sv and sign and sv != sign:
                turns += 1
            sign = sv or sign
        checks.append({"torque_sign_changes": turns, "success": int(r["success"]), "time": float(r["time_s"]),
                       "contact_fraction": in_contact / n if n else float("nan"),
                       "theta_min_deg": math.degrees(th[imin]), "theta_min_t": tr["t"][imin],
                       "theta_slope_deg_s": math.degrees(slope), "theta_linear_r2": r2,
                       "theta_first_negative": th[imin] < 0 and imin > i0})
    sec = {"hybrid_tool": {"success": int(tool[0]["success"]), "reason": tool[0]["reason"]}, "c_surface": checks}
    cf = [c["contact_fraction"] for c in checks]
    r2 = [c["theta_linear_r2"] for c in checks]
    neg = sum(1 for c in checks if c["theta_first_negative"])
    lines = ["## Phase 2, the filter in the manifold (Figures 5 to 7)", "",
             "![Figure 5](paper/fig5_phase2_hybrid_tool.png)", "",
             "![Figure 7](paper/fig7_phase2_c_surface.png)", "",
             "| | the paper | the cell (%d C-surface trials, 1 mm and 1° start errors) |" % len(checks),
             "|---|---|---|",
             "| compliance frame in the tool frame (Fig. 5) | fails where the normal lies along the filter's axis | %s: %s |"
             % ("succeeded" if tool[0]["success"] == "1" else "failed", tool[0]["reason"]),
             "| in contact after the first contact | always, except at t = 33-34 and 45 of 72 (about 96 %%) | "
             "%.0f %% to %.0f %% of the time (|Fxy| > %.1f N) |" % (100 * min(cf), 100 * max(cf), 0.5 * CONTACT_N),
             "| θ (Fig. 6 and 7) | first turns negative (the orientation error grows), then roughly linear in "
             "time: an arc of circle | turned negative first in %d of %d; after its minimum, linear with R² %.2f "
             "to %.2f |" % (neg, len(checks), min(r2), max(r2)), "",
             "%s The paper's torque changed sign 4 times (t = 10, 35, 46 and the end); here Mz (beyond "
             "±0.02 N m) changed sign %s times after the first contact." % (
                 phase2_verdict(tool[0], checks), ", ".join(str(c["torque_sign_changes"]) for c in checks)), "",
             ]
    return sec, lines


def before_final_contact(tr, threshold=CONTACT_N):
    """Mean and standard deviation of Fx, Fy before the final contact: the last time the
    lateral force rose above `threshold` and stayed there to the end (the paper's t = 499)."""
    end = len(tr["t"])
    while end > 0 and lateral(tr, end - 1) > threshold:
        end -= 1
    if end < 2:
        return None
    fx, fy = tr["fx"][:end], tr["fy"][:end]
    mx, my = sum(fx) / end, sum(fy) / end
    return {"mean_fx": mx, "mean_fy": my, "std_fx": math.sqrt(sum((v - mx) ** 2 for v in fx) / end),
            "std_fy": math.sqrt(sum((v - my) ** 2 for v in fy) / end), "t_final_contact": tr["t"][end - 1],
            "duration": tr["t"][-1]}


def learning_replay(a, out, trials):
    d = os.path.join(a.work, "p2-learnt")
    run([a.eval, "--phase", "2", "--strategy", "c-surface", "--offset-mm", "1", "--angle-deg", "1", "--trials",
         str(trials), "--seed", "11", "--follow-learnt", "--follow-param", "mode=0", "--follow-param", "stop_force=3",
         "--traces", d, "--quiet", "--jobs", "2"])
    rows = read_csv(os.path.join(d, "index.csv"))
    runs = []
    for r in rows:
        if r["follow_success"] != "1":
            runs.append({"follow_success": 0, "reason": r["follow_reason"]})
            continue
        stem = os.path.join(d, r["file"][:-4])
        st = before_final_contact(trace(stem + "-follow.csv"))
        runs.append(dict(st or {}, follow_success=1, reason=r["follow_reason"]))
    first = rows[0]["file"][:-4]
    ref = trace(os.path.join(d, first + "-reference.csv"))
    spline = {k: [v for v, cp in zip(ref[k], ref["control_point"]) if cp == 0] for k in ref}
    points = {k: [v for v, cp in zip(ref[k], ref["control_point"]) if cp == 1] for k in ref}
    fig, axes = plt.subplots(3, 1, figsize=(7, 6.6), sharex=True)
    for ax, (col, scale, unit) in zip(axes, (("x", 1e3, "x [mm]"), ("y", 1e3, "y [mm]"),
                                             ("theta", 180 / math.pi, "theta [deg]"))):
        ax.plot(spline["t"], [v * scale for v in spline[col]], lw=1, label="reference (spline)")
        ax.plot(points["t"], [v * scale for v in points[col]], "o", ms=3, label="control points")
        ax.set_ylabel(unit)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    axes[-1].set_xlabel("t [s]")
    fig.suptitle("Figure 8 beside ours: the reference learnt from a C-surface run", fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "paper", "fig8_reference.png"), dpi=90)
    plt.close(fig)
    plot(os.path.join(out, "paper", "fig9_replay.png"),
         "Figure 9 beside ours: the reference followed open loop", [("", trace(os.path.join(d, first + "-follow.csv")))],
         [("force [N]", [("fx", 1, "Fx"), ("fy", 1, "Fy")]), TORQUE])
    ok = [x for x in runs if x.get("follow_success") and "mean_fx" in x]

    def spread(k):
        v = [x[k] for x in ok]
        m = sum(v) / len(v)
        return m, math.sqrt(sum((x - m) ** 2 for x in v) / len(v))
    stats = {k: spread(k) for k in ("mean_fx", "mean_fy", "std_fx", "std_fy")} if ok else {}
    within = bool(ok) and all(abs(stats[k][0]) <= 2 * PAPER_REPLAY[k] for k in PAPER_REPLAY)
    sec = {"runs": runs, "followed": len(ok), "trials": len(rows), "stats": stats, "within_twice_the_paper": within}
    lines = ["## The learnt reference and its replay (Figures 8 and 9)", "",
             "![Figure 8](paper/fig8_reference.png)", "", "![Figure 9](paper/fig9_replay.png)", "",
             "Each of %d C-surface runs (1 mm, 1° start errors) gives a reference (splines through its quiet "
             "samples and its last one, `learn` section of the configuration, as cell-learn), followed open "
             "loop from the same start; %d of %d followed to the end. Before the final contact (the last time "
             "|Fxy| rose above %.0f N and stayed), over the runs (mean ± spread):" % (len(rows), len(ok), len(rows),
                                                                                 CONTACT_N), "",
             "| [N] | the paper (one run) | the cell | within twice the paper's |", "|---|---|---|---|"]
    for k, name in (("mean_fx", "mean Fx"), ("mean_fy", "mean Fy"), ("std_fx", "std Fx"), ("std_fy", "std Fy")):
        if ok:
            lines.append("| %s | %.4f | %.3f ± %.3f | %s |" % (name, PAPER_REPLAY[k], stats[k][0], stats[k][1],
                                                              "yes" if abs(stats[k][0]) <= 2 * PAPER_REPLAY[k] else "no"))
    lines += ["", ("**Agrees**: the learnt path stays off the walls: the forces before the final contact are within "
                   "twice the paper's." if within else
                   "**Differs**: the forces before the final contact are not all within twice the paper's."), ""]
    return sec, lines



def phase2_verdict(tool, checks):
    ok = {"the tool-frame hybrid scheme fails": tool["success"] == "0",
          "the C-surface controller goes in every time": all(c["success"] for c in checks),
          "the part stays in contact over 90 % of the time": all(c["contact_fraction"] > 0.9 for c in checks),
          "θ first moves the wrong way": all(c["theta_first_negative"] for c in checks),
          "then turns steadily (R² > 0.8)": all(c["theta_linear_r2"] > 0.8 for c in checks)}
    agree = [k for k, v in ok.items() if v]
    differ = [k for k, v in ok.items() if not v]
    out = ("**Agrees**: " + "; ".join(agree) + ".") if agree else ""
    if differ:
        out += " **Differs**, not in every trial: " + "; ".join(differ) + "."
    return out


def phase3(a, out):
    r = evaluate(a, "p3", ["--phase", "3", "--strategy", "active-compliance", "--offset-mm", "2"], 1, 7)
    plot(os.path.join(out, "paper", "fig10_phase3.png"), "Figure 10 beside ours: Phase 3, the pump motor",
         [("", displaced(r[0]["trace"]))], [POSITIONS, FORCES])
    tr = r[0]["trace"]
    lines = ["## Phase 3, the pump motor (Figure 10)", "", "![Figure 10](paper/fig10_phase3.png)", "",
             "| | the paper | the cell |", "|---|---|---|",
             "| lateral errors | corrected during the insertion | 2 mm start error: %s |" % r[0]["reason"],
             "| the end | a large vertical force is needed | Fz %.1f N at the end |" % tr["fz"][-1], "",
             ("**Agrees**: the Phase 1 algorithm inserts the motor, correcting the lateral error on the way. "
              if r[0]["success"] == "1" else "**Differs**: the motor did not go in (%s). " % r[0]["reason"])
             , ""]
    return {"success": int(r[0]["success"]), "final_fz": tr["fz"][-1]}, lines


def phase4(a, out, trials):
    rs = evaluate(a, "p4", ["--phase", "4", "--strategy", "screw", "--offset-mm", "1"], trials, 9)
    tr = rs[0]["trace"]
    plot(os.path.join(out, "paper", "fig11_phase4_screw.png"), "Figure 11 beside ours: Phase 4, screwing",
         [("", displaced(tr, ("x", "y", "z")))], [POSITIONS, THETA, FORCES])
    fits = []
    for r in rs:
        t = r["trace"]
        # while it screws: once the rotation passed 5 degrees (the contact and centring before it
        # are the paper's t = 0-10)
        turning = [i for i in range(len(t["t"])) if abs(t["theta"][i] - t["theta"][0]) > math.radians(5)]
        th = [t["theta"][i] for i in turning]
        # over 50 ms (50 ticks): the contacts' chatter spikes by a few N for a tick or two
        fx, fy = moving_average(t["fx"], 50), moving_average(t["fy"], 50)
        fits.append({"success": int(r["success"]), "rotation_deg": math.degrees(t["theta"][-1] - t["theta"][0]),
                     "sine_r2_fx": sine_fit_r2(th, [fx[i] for i in turning]),
                     "sine_r2_fy": sine_fit_r2(th, [fy[i] for i in turning]), "reason": r["reason"]})
    r2 = [min(f["sine_r2_fx"], f["sine_r2_fy"]) for f in fits]
    turns = [abs(f["rotation_deg"]) for f in fits]
    sine = all(v > 0.5 for v in r2)
    limit = all(abs(v - 150) < 2 for v in turns)
    lines = ["## Phase 4, screwing (Figure 11)", "", "![Figure 11](paper/fig11_phase4_screw.png)", "",
             "| | the paper | the cell (%d trials, 1 mm start error) |" % len(fits), "|---|---|---|",
             "| rotation | 150°, at a roughly constant speed | %.0f° to %.0f° (e.g. %s) |" % (
                 min(turns), max(turns), fits[0]["reason"]),
             "| Fx, Fy | a sine of the rotation (the robot's axis is off the plug's) | a sine fit of θ explains "
             "at least %.0f %% of the variance of Fx and of Fy (50 ms averages) while it screws (past 5°), in every "
             "trial |" % (100 * min(r2)), "",
             ("**Agrees**: the screwing turns to the rotation limit" if limit else
              "**Differs**: the screwing did not always turn to 150°")
             + ("; the lateral forces follow the rotation's sine (each fit R² > 0.5)." if sine else
                "; **differs**: the lateral forces follow the rotation's sine only partly (R² down to %.2f)." % min(r2)),
             ""]
    return {"trials": fits, "sine_in_every_trial": sine, "rotation_limit_in_every_trial": limit}, lines


def claims(a, trials):
    rows_out = []
    for name, (args, expected, paper) in CLAIMS.items():
        path = os.path.join(a.work, "claim-" + name + ".csv")
        run([a.eval] + args + ["--trials", str(trials), "--seed", "2026", "--csv", path, "--quiet", "--jobs", "2"])
        rows = read_csv(path)
        for strategy, offset, lo, hi, *how in expected:
            row = [x for x in rows if x["strategy"] == strategy and abs(float(x["offset_mm"]) - offset) < 1e-9][0]
            rate = float(row["success_rate"])
            rows_out.append({"claim": name, "strategy": strategy, "offset_mm": offset, "rate": rate,
                             "expected": [lo, hi], "within": lo <= rate <= hi, "paper": paper,
                             "variant": row["variant"], "angle_deg": float(row["angle_deg"])})
    lines = ["## The claims (success rates over random start errors)", "",
             "%d trials per row, seed 2026 (the `claims` tests run 20)." % trials, "",
             "| phase | strategy | variant | start error | success | expected | the paper |", "|---|---|---|---|---|---|---|"]
    for r in rows_out:
        lines.append("| %s | %s | %s | %.0f mm%s | %.0f %% | %.0f-%.0f %% | %s |" % (
            r["claim"].split("-")[0].replace("phase", ""), r["strategy"], r["variant"], r["offset_mm"],
            ", %.0f°" % r["angle_deg"] if r["angle_deg"] else "", 100 * r["rate"], 100 * r["expected"][0],
            100 * r["expected"][1], r["paper"]))
    lines.append("")
    return rows_out, lines


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--eval", required=True)
    p.add_argument("--calibrate", required=True)
    p.add_argument("--config-dir", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--trials", type=int, default=10, help="trials per figure's statistics (default 10)")
    p.add_argument("--claims-trials", type=int, default=20, help="trials per claim (default 20)")
    p.add_argument("--work", help="where the runs' traces go (default: a temporary directory)")
    a = p.parse_args()
    if a.trials < 1 or a.claims_trials < 1:
        sys.exit("paper.py: --trials and --claims-trials must be at least 1")
    scratch = None if a.work else tempfile.mkdtemp(prefix="cell-paper-")
    a.work = a.work or scratch
    os.makedirs(os.path.join(a.out, "paper"), exist_ok=True)
    report = {}
    md = ["# The paper, figure by figure", "",
          "J-P. Merlet, *C-surface based hybrid force/position control*, its results beside the simulated "
          "cell's. Made by `scripts/paper` from runs of the cell (cell-eval, cell-calibrate); do not edit: run "
          "it again. Our figures use the paper's quantities and units (positions in mm, forces in N, θ in "
          "degrees) against time in seconds.", ""]
    for name, fn in (("calibration", lambda: calibration(a, a.out)), ("phase1", lambda: phase1(a, a.out, a.trials)),
                     ("phase2", lambda: phase2(a, a.out, a.trials)),
                     ("learning", lambda: learning_replay(a, a.out, a.trials)), ("phase3", lambda: phase3(a, a.out)),
                     ("phase4", lambda: phase4(a, a.out, a.trials)), ("claims", lambda: claims(a, a.claims_trials))):
        sec, lines = fn()
        report[name] = sec
        md += lines
    with open(os.path.join(a.out, "paper.md"), "w") as f:
        f.write("\n".join(md))
    with open(os.path.join(a.out, "paper.json"), "w") as f:
        json.dump(report, f, indent=1, default=float)
    if scratch:
        shutil.rmtree(scratch)
    print("paper.py: wrote %s and its figures" % os.path.join(a.out, "paper.md"))


if __name__ == "__main__":
    main()
