#!/usr/bin/env bash
# The drift guard of the shipped population (docs/study.md "When the population drifts"): 60 new
# people of scenarios/studies/paper_population.yaml (a base seed that neither the calibration, 7001,
# nor the shipped held-out check, 7002, uses), taught and run with the real cell; fails when their
# mean PAC-U-style level leaves the paper's 2.43 +- 0.35 or forgetting to save is no longer the
# most frequent programming error. A change to the simulated participant that moves the population
# cannot land unnoticed. Usage: population_guard.sh ERSA SOURCE_DIR WORK_DIR [PARTICIPANTS].
set -euo pipefail
ersa=$1 src=$2 work=$3 n=${4:-60}
py=/usr/bin/python3
mkdir -p "$work"
# The shipped file, with only the sample changed: paths made absolute, the count and base seed set.
$py - "$src/scenarios/studies/paper_population.yaml" "$work/guard.yaml" "$n" <<'PY'
import os, sys, yaml
src, out, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
s = yaml.safe_load(open(src))
here = os.path.dirname(os.path.abspath(src))
for k in ("scenario", "rubric"):
    if s.get(k):
        s[k] = os.path.normpath(os.path.join(here, s[k]))
s["name"] = "paper_population_guard"
s["participants"] = n
s["base_seed"] = 7003
yaml.safe_dump(s, open(out, "w"), sort_keys=False)
PY
# Always from scratch: rows of an earlier build must not stand in for this one's.
rm -rf "$work/study"
"$ersa" study "$work/guard.yaml" --out "$work/study" --jobs 2 --no-report
$py "$src/scripts/heldout_check.py" "$work/study" --guard 0.35
