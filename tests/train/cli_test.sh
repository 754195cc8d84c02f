#!/usr/bin/env bash
# ersa train on bad input: a clear message naming what is wrong and exit 2, never a hang.
set -u
ersa="$1"; scenario="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"
fail=0
expect() {  # expect WHAT PATTERN -- command...
  local what="$1" pattern="$2"; shift 3
  local out rc
  out=$(timeout 60 "$@" 2>&1); rc=$?
  if [ "$rc" -eq 2 ] && grep -q -- "$pattern" <<<"$out"; then echo "ok   $what"; else echo "FAIL $what (exit $rc): $out"; fail=1; fi
}
expect "missing scenario" "/nonexistent.yaml" -- "$ersa" train /nonexistent.yaml --out "$work/a"
expect "bad --bind" "--bind nonsense" -- "$ersa" train "$scenario" --bind nonsense --out "$work/b"
expect "bad --port" "--port" -- "$ersa" train "$scenario" --port 70000 --out "$work/c"
printf 'version: 1\nsteps:\n  - id: a\n    title: A\n    text: t\n    pass: {feedback: shout}\n' > "$work/tut.yaml"
expect "bad tutorial file names the line" "tut.yaml:6" -- "$ersa" train "$scenario" --tutorial-file "$work/tut.yaml" --out "$work/d"
expect "missing page" "index.html" -- "$ersa" train "$scenario" --web-root "$work/nowhere" --out "$work/e"
# A port already in use: a first server holds it.
"$ersa" train "$scenario" --port 0 --out "$work/f" --quit-after 60 > "$work/first.log" 2>&1 &
first=$!
port=""
for _ in $(seq 1 300); do
  port=$(sed -n 's|.*open http://127.0.0.1:\([0-9]*\)/.*|\1|p' "$work/first.log")
  [ -n "$port" ] && break
  sleep 0.1
done
if [ -n "$port" ]; then
  expect "port in use" "cannot listen on 127.0.0.1:$port" -- "$ersa" train "$scenario" --port "$port" --out "$work/g"
else
  echo "FAIL the first server printed no URL"; fail=1
fi
kill -INT "$first" 2>/dev/null; wait "$first"; rc=$?
if [ "$rc" -eq 0 ]; then echo "ok   Ctrl-C ends the server with exit 0"; else echo "FAIL Ctrl-C exit $rc"; fail=1; fi
[ -s "$work/f/session.jsonl" ] && [ -s "$work/f/teach.json" ] && echo "ok   outputs written" || { echo "FAIL outputs missing"; fail=1; }
exit $fail
