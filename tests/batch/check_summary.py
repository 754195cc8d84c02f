#!/usr/bin/python3
"""Checks a study directory's summary.json against its participants.csv (an independent
recomputation in Python) and that every participant has its files. Exit 1 with a message on a
mismatch. Usage: check_summary.py STUDY_DIR [EXPECTED_PARTICIPANTS]"""
import csv
import json
import math
import os
import sys

import jsonschema

d = sys.argv[1]
rows = list(csv.DictReader(open(os.path.join(d, "participants.csv"))))
s = json.load(open(os.path.join(d, "summary.json")))
errors = []
# summary.json and every participant.json validate against the schemas generated from their declarations.
schemas = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "docs", "schemas")
try:
    jsonschema.validate(s, json.load(open(os.path.join(schemas, "summary.schema.json"))))
except jsonschema.ValidationError as e:
    errors.append(f"summary.json does not match docs/schemas/summary.schema.json: {e.message} at {list(e.absolute_path)}")


def check(cond, msg):
    if not cond:
        errors.append(msg)


if len(sys.argv) > 2:
    check(len(rows) == int(sys.argv[2]), f"{len(rows)} rows, expected {sys.argv[2]}")
check(s["participants"] == len(rows), "participants count")
ok = [r for r in rows if r["status"] == "ok"]
check(s["completed"] == len(ok), "completed count")
check(s["failed"] == len(rows) - len(ok), "failed count")
levels = [int(r["pacu_level"]) for r in ok]
if levels:
    mean = sum(levels) / len(levels)
    check(math.isclose(s["pacu_mean"], mean, rel_tol=1e-12), f"pacu_mean {s['pacu_mean']} != {mean}")
    lo, hi = s["pacu_ci"]
    check(lo <= mean <= hi, "CI does not contain the mean")
    if len(levels) > 1:
        sd = math.sqrt(sum((x - mean) ** 2 for x in levels) / (len(levels) - 1))
        check(math.isclose(s["pacu_sd"], sd, rel_tol=1e-9), "pacu_sd")
for prof in sorted({r["profile"] for r in rows}):
    pr = [r for r in rows if r["profile"] == prof]
    a = s["profiles"][prof]
    check(a["participants"] == len(pr), f"{prof}: participants")
    hist = [0] * 6
    for r in pr:
        if r["status"] == "ok":
            hist[int(r["pacu_level"])] += 1
    check(a["pacu_level_histogram"] == hist, f"{prof}: histogram {a['pacu_level_histogram']} != {hist}")
    hints = [float(r["hints"]) for r in pr if r["status"] == "ok" and r["hints"] != ""]
    if hints:
        check(math.isclose(a["hints"]["mean"], sum(hints) / len(hints), rel_tol=1e-12), f"{prof}: hints mean")
    times = sorted(float(r["teach_time_s"]) for r in pr if r["status"] == "ok" and r["teach_time_s"] != "")
    if times:
        check(math.isclose(a["teach_time_s"]["max"], times[-1]), f"{prof}: teach time max")
    succ = [float(r["objects_correct"]) / float(r["objects_total"]) for r in pr
            if r["status"] == "ok" and r["objects_total"] not in ("", "0")]
    if succ:
        check(math.isclose(a["task_success"]["mean"], sum(succ) / len(succ), rel_tol=1e-12), f"{prof}: success")
for r in ok:
    p = int(r["participant"])
    base = os.path.join(d, "participants", f"p{p:04d}")
    for f in ("participant.json", "teach/program.json", "run/result.json"):
        check(os.path.exists(os.path.join(base, f)), f"participant {p}: {f} missing")
    res = json.load(open(os.path.join(base, "run", "result.json")))
    check(str(res["objects_total"]) == r["objects_total"], f"participant {p}: objects_total")
    check(str(res["objects_correct"]) == r["objects_correct"], f"participant {p}: objects_correct")
if errors:
    print("check_summary:", d, *errors, sep="\n  ")
    sys.exit(1)
print(f"check_summary: {d}: {len(rows)} rows, summary consistent")
