"""The paper's claims as cell-eval runs, with the success rates they must reach: checked by
tests/sim/test_paper_claims.py (label claims), tabulated in docs/paper.md by scripts/paper.py.
"""

# claim: (cell-eval arguments, [(strategy, offset_mm, min_rate, max_rate[, how it fails])], what the
# paper says); "how it fails" is the start of the row's example failure reason
CLAIMS = {
    "phase1-guarded": (["--phase", "1", "--strategy", "guarded", "--offset-mm", "2,4"],
                       [("guarded", 2.0, 0.9, 1.0), ("guarded", 4.0, 0.0, 0.3)],
                       "2.3.1: the guarded move fails only beyond 3 mm of lateral error"),
    "phase1-active-compliance": (["--phase", "1", "--strategy", "active-compliance", "--offset-mm", "2,4"],
                                 [("active-compliance", 2.0, 0.9, 1.0), ("active-compliance", 4.0, 0.9, 1.0)],
                                 "2.3.2: no failure with errors up to 4 mm"),
    "phase2": (["--phase", "2", "--strategy", "c-surface,hybrid-fixed,hybrid-tool", "--offset-mm", "1",
                "--angle-deg", "1"],
               [("c-surface", 1.0, 0.8, 1.0), ("hybrid-fixed", 1.0, 0.0, 0.2), ("hybrid-tool", 1.0, 0.0, 0.2)],
               "2.4: the C-surface controller succeeds where fixed and tool compliance frames fail"),
    "phase3-clean": (["--phase", "3", "--strategy", "active-compliance", "--offset-mm", "2"],
                     [("active-compliance", 2.0, 0.9, 1.0)],
                     "2.5: the pump motor goes in with the Phase 1 algorithm, lateral errors corrected"),
    "phase3-dust": (["--phase", "3", "--variant", "dust", "--strategy", "active-compliance", "--offset-mm", "0,2"],
                    [("active-compliance", 0.0, 0.0, 0.1, "jammed"), ("active-compliance", 2.0, 0.0, 0.1, "jammed")],
                    "2.5: with plastic dust in the slide, the slide bends and the motor cannot be inserted"),
    "phase4-screw": (["--phase", "4", "--strategy", "screw", "--offset-mm", "1"],
                     [("screw", 1.0, 0.9, 1.0)],
                     "2.6: the screwing primitive screws (to its 150 degree rotation limit)"),
}
