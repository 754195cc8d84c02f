#!/usr/bin/python3
"""The held-out check of the calibration (docs/study.md "Calibration to the paper's study") on a
finished study folder: the targets of scenarios/calibration/paper.yaml measured on its rows.
With --guard BAND it is also the suite's drift guard (tests/batch/population_guard.sh): exit 1 when
the mean level leaves the paper's 2.43 +- BAND or forgetting to save is no longer the most frequent
programming error, exit 2 when a participant failed or the folder cannot be read.
Usage: heldout_check.py STUDY_DIR [--draws N] [--seed S] [--guard BAND]"""
import argparse
import csv
import json
import os
import statistics as st

import numpy as np

ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
ap.add_argument("dir")
ap.add_argument("--draws", type=int, default=20000, help="groups of 7 drawn for the mean of 7 (default 20000)")
ap.add_argument("--seed", type=int, default=7, help="seed of those draws (default 7)")
ap.add_argument("--guard", type=float, metavar="BAND",
                help="exit 1 when the mean level is outside 2.43 +- BAND or forgot_save is not the most frequent programming error")
a = ap.parse_args()
PAPER_MEAN = 2.43  # scenarios/calibration/paper.yaml, targets.mean_level
guard_failures = []

rows = list(csv.DictReader(open(os.path.join(a.dir, "participants.csv"))))
ok = [r for r in rows if r["status"] == "ok" and r["pacu_level"] != ""]
if not ok:
    raise SystemExit(f"heldout_check: {a.dir}/participants.csv: no participant with a level")
if a.guard is not None and len(ok) != len(rows):
    print(f"heldout_check: {len(rows) - len(ok)} participant(s) failed or have no level (see participants.csv)")
    raise SystemExit(2)
lv = np.array([int(r["pacu_level"]) for r in ok], dtype=float)
print(f"{len(rows)} participants, {len(ok)} with a level, {len(rows) - len(ok)} failed")
summary = json.load(open(os.path.join(a.dir, "summary.json")))
ci = summary["overall"]["pacu_level"]["ci"]
print(f"mean level {lv.mean():.3f} (sd {lv.std(ddof=1):.2f}; summary.json interval {ci[0]:.2f}-{ci[1]:.2f}); wanted 2.43 +- 0.2: "
      + ("met" if abs(lv.mean() - PAPER_MEAN) <= 0.2 else "NOT met"))
if a.guard is not None and abs(lv.mean() - PAPER_MEAN) > a.guard:
    guard_failures.append(f"mean level {lv.mean():.3f} is outside {PAPER_MEAN} +- {a.guard:g}")
rng = np.random.default_rng(a.seed)
m7 = rng.choice(lv, size=(a.draws, 7), replace=True).mean(axis=1)
q1, q3 = np.percentile(m7, [25, 75])
pct = 100.0 * np.mean(m7 < 2.43) + 50.0 * np.mean(m7 == 2.43)
print(f"mean of 7 ({a.draws} draws with replacement, seed {a.seed}): quartiles {q1:.2f}-{q3:.2f}; 2.43 at percentile {pct:.0f}: "
      + ("met" if q1 <= 2.43 <= q3 else "NOT met"))
print("levels 0-5:", [int(np.sum(lv == k)) for k in range(6)])
errs = [c for c in rows[0] if c.startswith("errors_") and c != "errors_total"]
per = {}
for c in errs:
    vals = [float(r[c]) for r in ok if r[c] != ""]
    per[c[7:]] = (sum(vals) / len(ok), sum(1 for v in vals if v > 0))
# Gesture slips (near misses, and with an interface's gestures the confused ones) are interaction
# slips, not programming errors: outside the ranking, as in scenarios/calibration/paper.yaml.
SLIPS = ("botched_gesture", "confused_gesture")
prog = sorted(((k, v) for k, v in per.items() if k not in SLIPS), key=lambda kv: -kv[1][0])
print("programming errors per participant:", " > ".join(f"{k} {v[0]:.3f} ({v[1]} with one)" for k, v in prog),
      "; wanted forgot_save > wrong_link > forgot_branch:",
      "met" if [k for k, _ in prog][:3] == ["forgot_save", "wrong_link", "forgot_branch"] else "NOT met")
if a.guard is not None and (not prog or prog[0][0] != "forgot_save" or (len(prog) > 1 and prog[1][1][0] >= prog[0][1][0])):
    guard_failures.append("forgetting to save is no longer the most frequent programming error: "
                          + ", ".join(f"{k} {v[0]:.3f}" for k, v in prog))
if "botched_gesture" in per:
    print(f"botched gestures (outside the ranking): {per['botched_gesture'][0]:.3f} per participant")
hints = [int(r["hints"]) for r in ok if r["hints"] != ""]
print(f"asked for hints: {sum(1 for h in hints if h > 0)}/{len(hints)} (median {st.median(hints):g})")
outcomes = {}
for r in ok:
    p = int(r["participant"])
    t = json.load(open(os.path.join(a.dir, "participants", f"p{p:04d}", "teach", "teach.json")))
    outcomes[t.get("outcome", "?")] = outcomes.get(t.get("outcome", "?"), 0) + 1
print("outcomes:", outcomes, "; every participant finishes:", "met" if set(outcomes) == {"completed"} else "NOT met")
tt = [float(r["teach_time_s"]) for r in ok if r["teach_time_s"] != ""]
print(f"median teaching time {st.median(tt):.0f} s (reported; no target: docs/study.md)")
if a.guard is not None:
    if guard_failures:
        print("DRIFT: the simulated population no longer matches the paper:")
        for f in guard_failures:
            print("  " + f)
        print("Refit it: docs/study.md, 'When the population drifts'.")
        raise SystemExit(1)
    print(f"guard: mean level within {PAPER_MEAN} +- {a.guard:g} and forgot_save the most frequent programming error")
