#!/usr/bin/env bash
# Installs what is missing, builds, and runs the main job on the default scenario.
# Results go to demo-output/ (override with DEMO_OUT=dir).
set -euo pipefail
cd "$(dirname "$0")"
out="${DEMO_OUT:-demo-output}"

./scripts/install-deps.sh
export LP_NUM_THREADS="${LP_NUM_THREADS:-1}"
cmake --preset default >/dev/null
cmake --build --preset default --target ersa
ersa=build/default/headless/ersa
mkdir -p "$out"

program=scenarios/programs/dip_or_place.json
echo "== 1. The reference program of the dip-or-place study task"
"$ersa" validate "$program" | tail -n 1
"$ersa" validate --json "$program" > "$out/validation.json"
"$ersa" dot "$program" -o "$out/dip_or_place.dot"
dot -Tsvg "$out/dip_or_place.dot" -o "$out/dip_or_place.svg"
dot -Tpng "$out/dip_or_place.dot" -o "$out/dip_or_place.png"

echo
echo "Results:"
echo "  $out/validation.json   diagnostics of the reference program"
echo "  $out/dip_or_place.svg  its diagram (also .png, .dot), drawn like the paper's Fig. 2"
