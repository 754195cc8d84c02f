#!/usr/bin/python3
"""Per-condition split of a study directory with conditions: the participants who forgot a save
vs the others (mean level, gave-ups), and who had the grasp re-taught after a rewind. Used for
docs/study.md (warning_ab). Usage: /usr/bin/python3 scripts/split_by_forgotten_save.py STUDY_DIR"""
import json, os, sys, glob
import numpy as np
d = sys.argv[1]
rows = []
for f in sorted(glob.glob(os.path.join(d, "participants", "p[0-9][0-9][0-9][0-9]", "participant.json"))):
    rows.append(json.load(open(f)))
print(len(rows), "participants")
for cond in sorted({r.get("condition") for r in rows if r.get("condition")}):
    rs = [r for r in rows if r.get("condition") == cond and r["status"] == "ok"]
    lv = np.array([r["pacu_level"] for r in rs], float)
    fs = [r for r in rs if r["errors"].get("forgot_save", 0) > 0]
    nf = [r for r in rs if r["errors"].get("forgot_save", 0) == 0]
    out = {}
    for r in rs: out[r["outcome"]] = out.get(r["outcome"], 0) + 1
    hist = np.bincount(lv.astype(int), minlength=6)
    print(f"{cond}: n {len(rs)} mean {lv.mean():.3f} hist {list(hist)} correct {sum(r['program_quality']=='correct' for r in rs)} outcomes {out}")
    print(f"   forgot save: {len(fs)} mean {np.mean([r['pacu_level'] for r in fs]) if fs else float('nan'):.2f} gave up {sum(r['outcome']=='gave_up' for r in fs)}; others {len(nf)} mean {np.mean([r['pacu_level'] for r in nf]):.2f}")
    print(f"   hints {np.mean([r['hints'] for r in rs]):.2f} repairs {np.mean([r.get('repairs',0) for r in rs]):.2f} undos {np.mean([r['undos'] for r in rs]):.2f} teach {np.mean([r['teach_time_s'] for r in rs]):.0f} s")
regrasp = []
for f in sorted(glob.glob(os.path.join(d, "participants", "p[0-9][0-9][0-9][0-9]", "teach", "teach.json"))):
    t = json.load(open(f))
    if any("undid the grasp" in n for n in t.get("notes", [])): regrasp.append(f.split("/")[-3])
print("regrasp in", len(regrasp), regrasp)
gave = [(f.split("/")[-3], json.load(open(f)).get("gave_up")) for f in sorted(glob.glob(os.path.join(d, "participants", "p[0-9][0-9][0-9][0-9]", "teach", "teach.json"))) if json.load(open(f)).get("outcome") == "gave_up"]
print("gave up:", gave)
# Among those who forgot a save: test runs, repairs, teaching time, hints (teach.json).
for cond in sorted({r.get("condition") for r in rows if r.get("condition")}):
    fs = []
    for f in sorted(glob.glob(os.path.join(d, "participants", "p[0-9][0-9][0-9][0-9]", "participant.json"))):
        r = json.load(open(f))
        if r.get("condition") == cond and r["status"] == "ok" and r["errors"].get("forgot_save", 0) > 0:
            r["teach"] = json.load(open(f.replace("participant.json", os.path.join("teach", "teach.json"))))
            fs.append(r)
    if fs:
        print(f"{cond} forgetters: test runs {np.mean([r['teach'].get('test_runs', 0) for r in fs]):.2f}, "
              f"repairs {np.mean([r['teach'].get('repairs', 0) for r in fs]):.2f}, teaching {np.mean([r['teach_time_s'] for r in fs]):.0f} s, "
              f"hints {np.mean([r['hints'] for r in fs]):.2f}")
# Who got the restore-before-save warning at all (feedback.jsonl), per condition and split.
for cond in sorted({r.get("condition") for r in rows if r.get("condition")}):
    got = {True: 0, False: 0}
    for r in rows:
        if r.get("condition") != cond or r["status"] != "ok":
            continue
        fb = os.path.join(d, "participants", "p%04d" % r["participant"], "teach", "feedback.jsonl")
        warned = any(e.get("kind") == "warning" and e.get("code") == "restore_before_save"
                     for e in (json.loads(l) for l in open(fb) if l.strip()))
        got[r["errors"].get("forgot_save", 0) > 0] += warned
    print(f"{cond}: restore-before-save warning in the feedback of {got[True]} who forgot a save, {got[False]} others")
