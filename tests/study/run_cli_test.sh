#!/usr/bin/env bash
# `ersa run`: a real run in the cell writes result.json with the documented keys and exits 0;
# bad input exits 2 naming the problem; a run whose program fails still exits 0 (the run was
# carried out) and names the failure.
set -u
ersa="$1"; root="$2"; tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0
scen="$root/scenarios/dip_or_place.yaml"; prog="$root/scenarios/programs/dip_or_place.json"
"$ersa" run "$scen" --program "$prog" --arrivals dip --out "$tmp/one" > "$tmp/out" 2> "$tmp/err"
code=$?
[ $code = 0 ] || { echo "FAIL: run exit $code"; cat "$tmp/err"; fail=1; }
/usr/bin/python3 - "$tmp/one" <<'PY' || fail=1
import json, os, sys
d = sys.argv[1]
r = json.load(open(os.path.join(d, "result.json")))
for k in ("objects_total", "objects_correct", "end_reason", "objects"):
    assert k in r, f"result.json lacks {k}"
assert r["objects_total"] == 1 and r["objects_correct"] == 1, r
o = r["objects"][0]
assert o["class"] == "dip" and o["outcome"] == "correct", o
assert os.path.getsize(os.path.join(d, "trace.jsonl")) > 0
assert os.path.exists(os.path.join(d, "scenario.yaml")) and os.path.exists(os.path.join(d, "seed.txt"))
assert any(f.endswith(".png") for f in os.listdir(os.path.join(d, "keyframes")))
print("ok: one dip object run, scored and recorded")
PY
expect2() {
  "$@" > "$tmp/o" 2> "$tmp/e"; local c=$?
  if [ $c != 2 ]; then echo "FAIL: exit $c, want 2: $*"; cat "$tmp/e"; fail=1; else echo "ok: exit 2: $(head -c 160 "$tmp/e")"; fi
}
expect2 "$ersa" run "$scen" --program "$tmp/none.json" --out "$tmp/x"
expect2 "$ersa" run "$scen" --program "$prog" --arrivals dip,teapot --out "$tmp/x"
expect2 "$ersa" run "$tmp/none.yaml" --program "$prog" --out "$tmp/x"
exit $fail
