#!/usr/bin/env bash
# --progress (issue 18): with stderr not a terminal, `ersa teach` and `ersa run` say nothing on
# stderr unless asked; with --progress they write progress lines (teach: a line per case and test
# run; run: one every 10 simulated seconds). `ersa study --progress` is checked in
# batch.study_acceptance (a line per finished participant).
set -u
ersa="$1"; root="$2"; tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0
scen="$root/scenarios/dip_or_place.yaml"; prog="$root/scenarios/programs/dip_or_place.json"

"$ersa" run "$scen" --program "$prog" --arrivals dip --out "$tmp/run0" > /dev/null 2> "$tmp/run0.err" || { echo "FAIL: run"; fail=1; }
[ -s "$tmp/run0.err" ] && { echo "FAIL: ersa run wrote on stderr without --progress:"; cat "$tmp/run0.err"; fail=1; }
"$ersa" run "$scen" --program "$prog" --arrivals dip --out "$tmp/run1" --progress > /dev/null 2> "$tmp/run1.err" || { echo "FAIL: run --progress"; fail=1; }
grep -Eq '^ersa run: t=[0-9]+ s, [0-9]+ transitions, 1/1 arrived$' "$tmp/run1.err" || { echo "FAIL: no run progress line:"; cat "$tmp/run1.err"; fail=1; }
grep -q $'\r' "$tmp/run1.err" && { echo "FAIL: carriage returns in a log"; fail=1; }
cmp -s "$tmp/run0/result.json" "$tmp/run1/result.json" || { echo "FAIL: --progress changed result.json"; fail=1; }

"$ersa" teach "$scen" --profile expert --seed 1 --no-keyframes --out "$tmp/teach" --progress > /dev/null 2> "$tmp/teach.err" || { echo "FAIL: teach --progress"; fail=1; }
for want in 'case dip, ' 'case place, ' ', 1 test runs$'; do
  grep -Eq "^ersa teach: t=[0-9]+ s, .*$want" "$tmp/teach.err" || { echo "FAIL: no teach progress line with '$want':"; cat "$tmp/teach.err"; fail=1; }
done
lines=$(wc -l < "$tmp/teach.err")
[ "$lines" -le 40 ] || { echo "FAIL: $lines progress lines for one session (a line per case, test run and 30 s expected)"; fail=1; }

[ $fail = 0 ] && echo "ok: progress on stderr only when asked, the results unchanged"
exit $fail
