#!/usr/bin/env python3
"""The tasks that ship beside dip-or-place, each from its files alone: the reference program gets
every object of the test schedule right; the expert teaches it from its plan with ten seeds, each
time the reference structure (teach.json's comparison) and a program that gets every object right;
the typical and novice participants finish a session on it. Usage: shipped_tasks_test.py ERSA SRC
"""
import json
import os
import subprocess
import sys
import tempfile

ersa, src = sys.argv[1], sys.argv[2]
TASKS = [  # scenario, test schedule, reference program
    ("sort_two_bins", "sort_two_bins_mixed8"),
    ("two_baths", "two_baths_mixed8"),
]
failures = []


def run(args):
    return subprocess.run([ersa] + args, capture_output=True, text=True)


def all_correct(result_json, what):
    r = json.load(open(result_json))
    bad = [(o["arrival"], o["class"], o["outcome"], o["detail"]) for o in r["objects"] if o["outcome"] != "correct"]
    if bad or r["objects_total"] != 8:
        failures.append(f"{what}: {r['objects_correct']}/{r['objects_total']} correct: {bad}")


with tempfile.TemporaryDirectory() as tmp:
    for name, schedule in TASKS:
        scenario = f"{src}/scenarios/{name}.yaml"
        sched = f"{src}/scenarios/schedules/{schedule}.yaml"
        ref = f"{src}/scenarios/programs/{name}.json"
        out = f"{tmp}/{name}_ref"
        p = run(["run", scenario, "--program", ref, "--schedule", sched, "--out", out])
        if not os.path.exists(f"{out}/result.json"):
            failures.append(f"{name}: reference run wrote no result: {p.stderr[-400:]}")
            continue
        all_correct(f"{out}/result.json", f"{name} reference program")
        for seed in range(1, 11):
            t = f"{tmp}/{name}_expert{seed}"
            p = run(["teach", scenario, "--profile", "expert", "--seed", str(seed), "--out", t, "--no-keyframes"])
            if p.returncode != 0:
                failures.append(f"{name} expert seed {seed}: teach exit {p.returncode}: {p.stderr[-400:]}")
                continue
            ref_cmp = json.load(open(f"{t}/teach.json"))["reference"]
            if not ref_cmp.get("same_structure"):
                failures.append(f"{name} expert seed {seed}: not the reference structure: {ref_cmp.get('differences')}")
            run(["run", scenario, "--program", f"{t}/program.json", "--schedule", sched, "--out", f"{t}/run"])
            all_correct(f"{t}/run/result.json", f"{name} expert seed {seed}")
        for profile in ("typical", "novice"):
            t = f"{tmp}/{name}_{profile}"
            p = run(["teach", scenario, "--profile", profile, "--seed", "3", "--out", t, "--no-keyframes"])
            if p.returncode != 0 or not os.path.exists(f"{t}/program.json"):
                failures.append(f"{name} {profile}: no session: exit {p.returncode}: {p.stderr[-400:]}")
        print(f"{name}: checked")

for f in failures:
    print("FAIL:", f)
sys.exit(1 if failures else 0)
