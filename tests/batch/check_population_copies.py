#!/usr/bin/python3
"""The design experiments that say they use the population fitted to the paper's study carry a copy
of its `vary` (a study file has no include); this checks every copy against the shipped
scenarios/studies/paper_population.yaml, so a refit cannot leave an experiment on the old fit.
A study file counts as such a copy when its comments name paper_population.yaml.
Usage: check_population_copies.py SOURCE_DIR"""
import glob
import os
import sys

import yaml

src = sys.argv[1]
studies = os.path.join(src, "scenarios", "studies")
shipped = yaml.safe_load(open(os.path.join(studies, "paper_population.yaml")))


def vary_of(study):
    profiles = study["population"]["profiles"]
    return {p["name"]: {k: {kk: vv for kk, vv in v.items()} for k, v in (p.get("vary") or {}).items()} for p in profiles}


want = vary_of(shipped)
failures, checked = [], 0
for f in sorted(glob.glob(os.path.join(studies, "*.yaml"))):
    if os.path.basename(f) == "paper_population.yaml" or "paper_population.yaml" not in open(f).read():
        continue
    got = vary_of(yaml.safe_load(open(f)))
    checked += 1
    for name, vary in got.items():
        if name not in want:
            failures.append(f"{f}: profile '{name}' is not in paper_population.yaml")
            continue
        for key in sorted(set(vary) | set(want[name])):
            if vary.get(key) != want[name].get(key):
                failures.append(f"{f}: population.profiles[{name}].vary.{key} is {vary.get(key)}, "
                                f"paper_population.yaml has {want[name].get(key)}")
if checked == 0:
    failures.append("no study file names paper_population.yaml: nothing was checked")
for m in failures:
    print("FAIL:", m)
print(f"{checked} study file(s) checked against paper_population.yaml")
sys.exit(1 if failures else 0)
