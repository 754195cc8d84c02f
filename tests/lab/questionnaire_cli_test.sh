#!/usr/bin/env bash
# `ersa questionnaire score` on SUS and raw NASA-TLX answers: the published scores, computed by
# hand in the comments; an answer outside the scale and a missing column are refused with exit 2
# naming the file, line and column.
set -u
ersa="$1"; src="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"
fail=0
check() {  # name, expected, actual
  if [ "$2" == "$3" ]; then echo "ok   $1"; else echo "FAIL $1"; echo "  expected: $2"; echo "  got:      $3"; fail=1; fi
}
cat > "$work/sus.csv" <<'CSV'
participant,sus01,sus02,sus03,sus04,sus05,sus06,sus07,sus08,sus09,sus10
P01,4,2,4,2,4,2,4,2,4,2
P02,2,4,3,3,1,2,2,4,3,5
CSV
# P01: odd items 4-1 = 3 (x5 = 15), even items 5-2 = 3 (x5 = 15): 30 * 2.5 = 75
# P02: odd 1+2+0+1+2 = 6, even 1+2+3+1+0 = 7: 13 * 2.5 = 32.5
out=$("$ersa" questionnaire score "$src/scenarios/questionnaires/sus.yaml" "$work/sus.csv"); rc=$?
check "SUS scores" "participant,sus,sus_missing
P01,75,0
P02,32.5,0" "$out"
check "SUS exit 0" 0 $rc
cat > "$work/tlx.csv" <<'CSV'
participant,mental,physical,temporal,performance,effort,frustration
P01,80,10,60,25,75,30
CSV
# (80 + 10 + 60 + 25 + 75 + 30) / 6 = 280 / 6 = 46.67; written to the output file with -o
"$ersa" questionnaire score "$src/scenarios/questionnaires/nasa_tlx.yaml" "$work/tlx.csv" -o "$work/tlx_scores.csv"; rc=$?
check "TLX exit 0" 0 $rc
tlx=$(sed -n 2p "$work/tlx_scores.csv")
check "TLX row (raw TLX, then the six subscales, then missing)" "P01,46.666666666666664,80,10,60,25,75,30,0" "$tlx"
printf 'participant,mental,physical,temporal,performance,effort,frustration\nP01,80,10,60,25,105,30\n' > "$work/bad.csv"
err=$("$ersa" questionnaire score "$src/scenarios/questionnaires/nasa_tlx.yaml" "$work/bad.csv" 2>&1 >/dev/null); rc=$?
check "outside the scale: exit 2" 2 $rc
check "outside the scale: message" "ersa questionnaire: $work/bad.csv:2:17: item effort: 105 is outside the scale 0..100" "$err"
printf 'participant,mental,physical,temporal,performance,effort\nP01,80,10,60,25,75\n' > "$work/short.csv"
err=$("$ersa" questionnaire score "$src/scenarios/questionnaires/nasa_tlx.yaml" "$work/short.csv" 2>&1 >/dev/null); rc=$?
check "missing column: exit 2" 2 $rc
check "missing column: message" "ersa questionnaire: $work/short.csv:1: missing column 'frustration' (item of questionnaire nasa_tlx; an unanswered item is an empty cell)" "$err"
err=$("$ersa" questionnaire score "$work/none.yaml" "$work/sus.csv" 2>&1 >/dev/null); rc=$?
check "missing questionnaire file: exit 2" 2 $rc
for f in "$src"/scenarios/questionnaires/*.yaml; do
  "$ersa" questionnaire check "$f" > /dev/null || { echo "FAIL $f does not load"; fail=1; }
done
exit $fail
