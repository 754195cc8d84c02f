#!/usr/bin/python3
"""The drift guard can fail (scripts/heldout_check.py --guard): on hand-made study folders it passes a
population at the paper's level with the paper's top error, exits 1 for a drifted mean level and
for another most frequent programming error, and 2 for a participant without a level. Without
these, batch.population_guard passing would not show that it could fail.
Usage: heldout_guard_fixtures.py SOURCE_DIR WORK_DIR"""
import csv
import json
import os
import shutil
import subprocess
import sys

src, work = sys.argv[1], sys.argv[2]
check = os.path.join(src, "scripts", "heldout_check.py")
COLS = ["participant", "profile", "condition", "seed", "test_seed", "status", "reason", "pacu_level", "program_quality", "hints",
        "undos", "teach_time_s", "objects_total", "objects_correct", "end_reason", "errors_total", "errors_botched_gesture",
        "errors_forgot_branch", "errors_forgot_save", "errors_wrong_link", "session"]


def folder(name, levels, errors, failed=0):
    """levels: one per participant; errors: {type: count per participant}; `failed` more rows without a level."""
    d = os.path.join(work, name)
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    rows = []
    for i, lv in enumerate(levels + [None] * failed, start=1):
        ok = lv is not None
        r = {c: "" for c in COLS}
        r.update(participant=i, profile="typical", seed=i, test_seed=1, status="ok" if ok else "failed",
                 reason="" if ok else "teach: crashed", pacu_level="" if not ok else lv, hints=2 if ok else "",
                 undos=0, teach_time_s=240.0 if ok else "")
        for k, v in errors.items():
            r["errors_" + k] = v if ok else ""
        rows.append(r)
        t = os.path.join(d, "participants", f"p{i:04d}", "teach")
        os.makedirs(t)
        json.dump({"outcome": "completed"}, open(os.path.join(t, "teach.json"), "w"))
    with open(os.path.join(d, "participants.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLS)
        w.writeheader()
        w.writerows(rows)
    json.dump({"overall": {"pacu_level": {"ci": [2.0, 3.0]}}}, open(os.path.join(d, "summary.json"), "w"))
    return d


def guard(d):
    return subprocess.run(["/usr/bin/python3", check, d, "--guard", "0.35", "--draws", "200"], capture_output=True, text=True)


paper_errors = {"forgot_save": 1, "wrong_link": 0, "forgot_branch": 0, "botched_gesture": 2}
cases = [
    ("at the paper", folder("good", [2, 2, 3, 2, 3, 2, 3, 2, 2, 3], paper_errors), 0, "guard: mean level within"),
    ("drifted mean", folder("drifted", [4, 4, 3, 4, 4, 3, 4, 4, 4, 3], paper_errors), 1, "mean level 3.700 is outside 2.43 +- 0.35"),
    ("wrong top error", folder("ranking", [2, 2, 3, 2, 3, 2, 3, 2, 2, 3], {"forgot_save": 0, "wrong_link": 1, "forgot_branch": 0}), 1,
     "forgetting to save is no longer the most frequent programming error"),
    ("a failed participant", folder("failed", [2, 2, 3, 2, 3, 2, 3, 2, 2], paper_errors, failed=1), 2, "1 participant(s) failed"),
]
failures = 0
for what, d, want, text in cases:
    r = guard(d)
    ok = r.returncode == want and text in r.stdout
    print(("ok  " if ok else "FAIL") + f" {what}: exit {r.returncode} (want {want}), '{text}' " + ("found" if text in r.stdout else "missing"))
    if not ok:
        failures += 1
        print(r.stdout + r.stderr)
sys.exit(1 if failures else 0)
