#!/usr/bin/env bash
# Exit codes and messages of `ersa validate` and `ersa dot` on good, invalid and broken input.
set -u
ersa="$1"; root="$2"; tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0
expect() {  # expect CODE DESCRIPTION -- command...
  local want=$1 what=$2; shift 3
  "$@" >"$tmp/out" 2>"$tmp/err"; local got=$?
  if [ "$got" != "$want" ]; then echo "FAIL: $what: exit $got, want $want"; cat "$tmp/out" "$tmp/err"; fail=1;
  else echo "ok: $what"; fi
}
ref="$root/scenarios/programs/dip_or_place.json"
# The version names the commit the binary was built from (what a study's version.txt keeps).
expect 0 "--version" -- "$ersa" --version
grep -Eq '^ersa [0-9]+\.[0-9]+\.[0-9]+ \(commit ([0-9a-f]{7,}(-dirty)?|unknown)\)$' "$tmp/out" \
  || { echo "FAIL: --version without the commit: $(cat "$tmp/out")"; fail=1; }
expect 0 "reference program is valid" -- "$ersa" validate "$ref"
expect 0 "--json" -- "$ersa" validate --json "$ref"
/usr/bin/python3 -c "import json,sys; d=json.load(open('$tmp/out')); sys.exit(0 if d['valid'] else 1)" || { echo "FAIL: --json output"; fail=1; }
/usr/bin/python3 - "$ref" "$tmp/nosave.json" <<'PY'
import json, sys
p = json.load(open(sys.argv[1]))
for t in p["transitions"]:
    if t["update"]["kind"] == "save":  # a save turned into a plain relative move: restore before save
        t["update"] = {"kind": "relative", "pose": {"position": [0, 0, 0], "orientation": {"w": 1, "x": 0, "y": 0, "z": 0}, "tool": "closed"}}
json.dump(p, open(sys.argv[2], "w"))
PY
expect 1 "restore before save is invalid" -- "$ersa" validate "$tmp/nosave.json"
grep -q "restore_before_save" "$tmp/out" || { echo "FAIL: diagnostic code missing"; fail=1; }
printf '{"format": "ersa-program",\n "version": 1,\n oops }' > "$tmp/bad.json"
expect 2 "malformed JSON" -- "$ersa" validate "$tmp/bad.json"
grep -q "line 3" "$tmp/err" || { echo "FAIL: no line number in: $(cat "$tmp/err")"; fail=1; }
expect 2 "missing file" -- "$ersa" validate "$tmp/none.json"
expect 2 "no arguments" -- "$ersa" validate
expect 2 "unknown subcommand" -- "$ersa" frobnicate
grep -q "unknown command 'frobnicate' (commands: validate" "$tmp/err" || { echo "FAIL: unknown command not named: $(cat "$tmp/err")"; fail=1; }
# The same short options everywhere: -o/--out, -s/--seed, -j/--jobs.
for c in run teach program snapshot train convert study; do
  "$ersa" "$c" --help > "$tmp/h" 2>&1 || true
  grep -q -- "-o,--out" "$tmp/h" || { echo "FAIL: ersa $c has no -o,--out"; fail=1; }
done
for c in run teach snapshot train; do
  "$ersa" "$c" --help > "$tmp/h" 2>&1 || true
  grep -q -- "-s,--seed" "$tmp/h" || { echo "FAIL: ersa $c has no -s,--seed"; fail=1; }
done
expect 0 "help" -- "$ersa" --help
expect 0 "dot" -- "$ersa" dot "$ref" -o "$tmp/ref.dot"
grep -q "digraph" "$tmp/ref.dot" || { echo "FAIL: dot output"; fail=1; }
if command -v dot >/dev/null; then
  expect 0 "graphviz renders the diagram" -- dot -Tsvg "$tmp/ref.dot" -o "$tmp/ref.svg"
fi
# recognize: a still arm has no gestures; a broken log names its line.
{
  echo '{"type":"header","format":"ersa-session","version":1,"robot":"kuka_lwr4_2f85","rate_hz":100,"scenario":"x","seed":1,"source":"recorded"}'
  for i in $(seq 0 200); do
    printf '{"type":"sample","t":%s,"q":[0,0.5,0,-1.2,0,1.0,0],"gripper":0.085}\n' "$(awk "BEGIN{print $i/100}")"
  done
} > "$tmp/still.jsonl"
expect 0 "recognize a still arm" -- "$ersa" recognize --json "$tmp/still.jsonl"
[ "$(tr -d ' \n' < "$tmp/out")" = "[]" ] || { echo "FAIL: gestures found in a still arm: $(cat "$tmp/out")"; fail=1; }
{ head -n 3 "$tmp/still.jsonl"; echo '{"type":"sample","t":0.005,"q":[0,0.5,0,-1.2,0,1.0,0],"gripper":0.085}'; } > "$tmp/unordered.jsonl"
expect 2 "recognize an unordered log" -- "$ersa" recognize "$tmp/unordered.jsonl"
grep -q "unordered.jsonl:4" "$tmp/err" || { echo "FAIL: no line number in: $(cat "$tmp/err")"; fail=1; }
exit $fail
