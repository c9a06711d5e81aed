#!/usr/bin/python3
"""scripts/paper.py on a short version (5 trials per figure, 1 per claim) into a scratch
directory: it runs, writes docs/paper.md's sections and figures, and the paper's
observations hold over the random trials:
  - Phase 1 (Figures 3, 4): active compliance keeps the lateral force lower than the guarded
    move from the same start error, in every pair;
  - Phase 2 (Figures 5-7): the tool-frame hybrid scheme fails, the C-surface one succeeds;
    the part is in contact almost always (over 90 % of the time after the first contact);
    theta first turns negative, then grows roughly linearly (R^2 > 0.8);
  - Figures 8 and 9: each learnt reference is followed to its end, and the lateral forces
    before the final contact are within twice the paper's on average over the runs;
  - Phase 4 (Figure 11): each trial screws, and Fx and Fy follow the rotation's sine
    (R^2 > 0.5 each).

  test_paper_doc.py CELL_EVAL CELL_CALIBRATE CONFIG_DIR
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile

here = os.path.dirname(os.path.abspath(__file__))
script = os.path.join(here, "..", "..", "scripts", "paper.py")
cell_eval, cell_calibrate, config_dir = sys.argv[1:4]
out = tempfile.mkdtemp(prefix="cell-paper-doc-")
subprocess.run(["/usr/bin/python3", script, "--eval", cell_eval, "--calibrate", cell_calibrate, "--config-dir",
                config_dir, "--out", out, "--trials", "5", "--claims-trials", "1"], check=True)
failures = []
md = open(os.path.join(out, "paper.md")).read()
for heading in ("## Sensor-frame calibration (section 2.2)", "## Phase 1", "## Phase 2", "## Phase 3", "## Phase 4",
                "## The claims"):
    if heading not in md:
        failures.append("paper.md has no section '%s'" % heading)
for png in ("fig8_reference", "fig9_replay", "fig3_phase1_guarded", "fig4_phase1_active_compliance", "fig5_phase2_hybrid_tool", "fig7_phase2_c_surface",
            "fig10_phase3", "fig11_phase4_screw"):
    path = os.path.join(out, "paper", png + ".png")
    if not os.path.exists(path) or open(path, "rb").read(8) != b"\x89PNG\r\n\x1a\n":
        failures.append("no figure %s" % path)
    elif "paper/%s.png" % png not in md:
        failures.append("paper.md does not show %s" % png)
r = json.load(open(os.path.join(out, "paper.json")))
cal = r["calibration"]
if abs(cal["paper_j_formula"] - 0.0306) > 5e-4:
    failures.append("J from the paper's angles: %.6f, expected 0.0306" % cal["paper_j_formula"])
if abs(cal["sim"]["alpha_deg"] - 7.3) > 0.1:
    failures.append("the simulated calibration found alpha %.3f deg, 7.3 hidden" % cal["sim"]["alpha_deg"])
p1 = r["phase1"]
if p1["active_compliance_lower"] != p1["trials"]:
    failures.append("active compliance's lateral force lower in %d of %d pairs only: guarded %s, AC %s" % (
        p1["active_compliance_lower"], p1["trials"], p1["rms_lateral_guarded"], p1["rms_lateral_active_compliance"]))
p2 = r["phase2"]
if p2["hybrid_tool"]["success"]:
    failures.append("the tool-frame hybrid scheme succeeded")
for k, c in enumerate(p2["c_surface"]):
    if not c["success"]:
        failures.append("c-surface trial %d failed" % k)
    if c["contact_fraction"] <= 0.9:
        failures.append("c-surface trial %d in contact %.0f %% of the time only" % (k, 100 * c["contact_fraction"]))
    if not c["theta_first_negative"]:
        failures.append("c-surface trial %d: theta did not turn negative first (min %.3f deg at %.2f s)" % (
            k, c["theta_min_deg"], c["theta_min_t"]))
    if not c["theta_linear_r2"] > 0.8:
        failures.append("c-surface trial %d: theta after its minimum not linear (R^2 %.2f)" % (k, c["theta_linear_r2"]))
ln = r["learning"]
if ln["followed"] != ln["trials"]:
    failures.append("learnt references followed to the end: %d of %d (%s)" % (
        ln["followed"], ln["trials"], [x["reason"] for x in ln["runs"]]))
if not ln["within_twice_the_paper"]:
    failures.append("the replay's forces before the final contact not within twice the paper's: %s" % ln["stats"])
for k, f in enumerate(r["phase4"]["trials"]):
    if not (f["sine_r2_fx"] > 0.5 and f["sine_r2_fy"] > 0.5):
        failures.append("Phase 4 trial %d: Fx, Fy not a sine of the rotation (R^2 %.2f, %.2f)" % (
            k, f["sine_r2_fx"], f["sine_r2_fy"]))
    if not f["success"]:
        failures.append("Phase 4 trial %d failed: %s" % (k, f["reason"]))
for f in failures:
    print("FAILED: " + f)
if not failures:
    print("paper.md, its figures and the paper's observations: as expected")
    shutil.rmtree(out)
sys.exit(1 if failures else 0)
