#!/usr/bin/env bash
# batch.calibrate_tiny: `ersa calibrate` end to end with the real `ersa teach` and
# `ersa run` on a tiny budget (two parameters of the shipped paper calibration, one round of two
# points and the check, two participants each, a fixed seed); its population file loads as a study.
# Usage: calibrate_tiny.sh ERSA SOURCE_DIR WORK_DIR.
set -euo pipefail
ersa=$1 src=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }

# The shipped calibration with a tiny design (same base study, parameters and targets).
sed -e 's|^study: paper_base.yaml|study: '"$src"'/scenarios/calibration/paper_base.yaml|' \
    -e 's|^  rounds: .*|  rounds: 1|' -e 's|^  points_per_round: .*|  points_per_round: 2|' \
    -e '/^design:/,/^targets:/s|^  participants: .*|  participants: 2|' \
    -e 's|^  population: .*|  population: pop/tiny_population.yaml|' \
    "$src/scenarios/calibration/paper.yaml" > "$work/tiny.yaml"
grep -q "points_per_round: 2" "$work/tiny.yaml" || fail "the tiny calibration file was not made"

"$ersa" calibrate "$work/tiny.yaml" --out "$work/out" --jobs 2 > "$work/stdout" 2> "$work/stderr" \
  || { cat "$work/stderr"; fail "ersa calibrate"; }
grep -q "^ersa calibrate: fitted recovery.ask_probability=" "$work/stdout" || { cat "$work/stdout"; fail "result line"; }
for f in fit.json fit_report.md calibration.yaml points/r1p1.study.yaml points/r1p2.study.yaml; do
  [ -s "$work/out/$f" ] || fail "$f missing"
done
/usr/bin/python3 - "$work/out" <<'PY'
import json, sys, glob, os
out = sys.argv[1]
fit = json.load(open(f"{out}/fit.json"))
ids = [p["id"] for p in fit["points"]]
assert ids == ["r1p1", "r1p2", "check"], ids
for p in fit["points"]:
    assert p["stats"]["participants"] == 2, p
    assert all(0 <= l <= 5 for l in p["stats"]["levels"]), p
# Real sessions ran: every participant has a teach.json and a result.json, and the question rate
# made the participants ask the researcher before steps.
questions = 0
for d in glob.glob(f"{out}/points/*/participants/p*"):
    part = json.load(open(f"{d}/participant.json"))
    assert part["status"] == "ok", (d, part.get("reason"))
    assert os.path.isfile(f"{d}/teach/teach.json") and os.path.isfile(f"{d}/run/result.json"), d
    session = open(f"{d}/teach/session.jsonl").read()
    questions += session.count("question before step")
assert questions > 0, "no participant asked a question"
assert fit["parameters"][0]["key"] == "recovery.ask_probability"
assert 0.0 <= fit["parameters"][0]["fitted"] <= 0.25
print(f"calibration: {len(ids)} points, {questions} questions asked; fitted",
      {p["key"]: p["fitted"] for p in fit["parameters"]})
PY
# The population file loads as a study (paths relative to where it was written).
# Written under --out; the file output.population names (the shipped one, in a real calibration) is not touched.
[ ! -e "$work/pop/tiny_population.yaml" ] || fail "the calibration wrote outside --out (output.population)"
grep -q "^ersa calibrate: to make it the shipped population, rerun with --population $work/pop/tiny_population.yaml" "$work/stdout" \
  || { cat "$work/stdout"; fail "no hint how to ship the fit"; }
"$ersa" study "$work/out/tiny_population.yaml" --check > "$work/pop.resolved" || fail "the fitted population does not load as a study"
grep -q "participants: 200" "$work/pop.resolved" || fail "population size"
grep -q "recovery.ask_probability" "$work/pop.resolved" || fail "fitted parameter missing in the population"
echo "calibrate_tiny: ok"
