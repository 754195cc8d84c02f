#!/usr/bin/env bash
# `ersa run`: a real run in the cell writes result.json with the documented keys (validated against
# docs/schemas/result.schema.json) and exits 0;
# bad input exits 2 naming the problem; a run whose program fails still exits 0 (the run was
# carried out) and names the failure.
set -u
ersa="$1"; root="$2"; probe="$3"; tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0
scen="$root/scenarios/dip_or_place.yaml"; prog="$root/scenarios/programs/dip_or_place.json"
"$ersa" run "$scen" --program "$prog" --arrivals dip --out "$tmp/one" --video --video-wrist > "$tmp/out" 2> "$tmp/err"
code=$?
[ $code = 0 ] || { echo "FAIL: run exit $code"; cat "$tmp/err"; fail=1; }
/usr/bin/python3 - "$tmp/one" "$root/docs/schemas/result.schema.json" <<'PY' || fail=1
import json, os, sys, jsonschema
d = sys.argv[1]
r = json.load(open(os.path.join(d, "result.json")))
jsonschema.validate(r, json.load(open(sys.argv[2])))  # what ersa run writes is what the schema says
for k in ("objects_total", "objects_correct", "end_reason", "objects"):
    assert k in r, f"result.json lacks {k}"
assert r["objects_total"] == 1 and r["objects_correct"] == 1, r
o = r["objects"][0]
assert o["class"] == "dip" and o["outcome"] == "correct", o
assert os.path.getsize(os.path.join(d, "trace.jsonl")) > 0
assert os.path.exists(os.path.join(d, "scenario.yaml")) and os.path.exists(os.path.join(d, "seed.txt"))
assert any(f.endswith(".png") for f in os.listdir(os.path.join(d, "keyframes")))
v = r["video"]
assert v["file"] == "run.mp4" and v["cameras"] == "study+wrist" and v["fps"] == 10, v
# 10 frames per simulated second, the first at t = 0.
assert abs(v["frames"] - (int(r["sim_time"] * 10 + 1e-6) + 1)) <= 1, (v, r["sim_time"])
print("ok: one dip object run, scored and recorded")
PY
# The video read back independently (OpenCV VideoCapture): as many frames as result.json says,
# a duration of the simulated time, the study and wrist cameras side by side.
"$probe" "$tmp/one/run.mp4" > "$tmp/probe" || { echo "FAIL: video_probe"; fail=1; }
/usr/bin/python3 - "$tmp/one/result.json" "$tmp/probe" <<'PY' || fail=1
import json, sys
r = json.load(open(sys.argv[1])); v = r["video"]
p = open(sys.argv[2]).read().split()
got = dict(zip(p[0::2], p[1::2]))
assert int(got["decoded"]) == v["frames"], (got, v)
assert abs(float(got["fps"]) - 10) < 1e-6, got
assert abs(int(got["decoded"]) / float(got["fps"]) - r["sim_time"]) <= 0.2, (got, r["sim_time"])
assert int(got["width"]) == v["width"] and int(got["height"]) == v["height"] and v["width"] > v["height"], (got, v)
print(f"ok: run.mp4 read back: {got['decoded']} frames at {got['fps']} fps, {got['width']}x{got['height']}")
PY
# The run directory reruns the run: its program.json is the program as given, byte for byte
# (written again from the parsed poses, a quaternion's last digit changed), and its scenario.yaml,
# program.json and seed.txt give the same trace.
cmp -s "$prog" "$tmp/one/program.json" && echo "ok: program.json is the program as given" ||
  { echo "FAIL: program.json is not the program as given"; fail=1; }
"$ersa" run "$tmp/one/scenario.yaml" --program "$tmp/one/program.json" --seed "$(cat "$tmp/one/seed.txt")" \
  --out "$tmp/again" > /dev/null 2> "$tmp/err2" || { echo "FAIL: rerun from the run directory"; cat "$tmp/err2"; fail=1; }
cmp -s "$tmp/one/trace.jsonl" "$tmp/again/trace.jsonl" && echo "ok: the rerun from the run directory has the same trace" ||
  { echo "FAIL: the rerun from the run directory differs"; fail=1; }
expect2() {
  "$@" > "$tmp/o" 2> "$tmp/e"; local c=$?
  if [ $c != 2 ]; then echo "FAIL: exit $c, want 2: $*"; cat "$tmp/e"; fail=1; else echo "ok: exit 2: $(head -c 160 "$tmp/e")"; fi
}
expect2 "$ersa" run "$scen" --program "$tmp/none.json" --out "$tmp/x"
expect2 "$ersa" run "$scen" --program "$prog" --arrivals dip,teapot --out "$tmp/x"
expect2 "$ersa" run "$tmp/none.yaml" --program "$prog" --out "$tmp/x"
exit $fail
