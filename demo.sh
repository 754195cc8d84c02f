#!/usr/bin/env bash
# Installs what is missing, builds, and runs the main job on the default scenario:
#   1. validates the reference ERSA of the dip-or-place task and draws it,
#   2. renders the study cell from the study and top cameras,
#   3. runs the reference program in the Bullet cell (wrist-camera perception) on an 8-object
#      test schedule and scores every object,
#   4. lets a simulated expert participant teach the task by guiding the arm, then runs and
#      scores the program it taught.
# Results go to demo-output/ (override with DEMO_OUT=dir).
set -euo pipefail
cd "$(dirname "$0")"
out="${DEMO_OUT:-demo-output}"
scenario=scenarios/dip_or_place.yaml
schedule=scenarios/schedules/mixed8_cross1_occupied.yaml
program=scenarios/programs/dip_or_place.json

./scripts/install-deps.sh
export LP_NUM_THREADS="${LP_NUM_THREADS:-1}"
cmake --preset default >/dev/null
cmake --build --preset default --target ersa
ersa=build/default/headless/ersa
mkdir -p "$out"

summary() {  # prints the score line of a result.json
  /usr/bin/python3 -c "import json,sys; r=json.load(open(sys.argv[1])); print(f\"  {r['objects_correct']}/{r['objects_total']} objects correct, run ended: {r['end_reason']}\")" "$1"
}

echo "== 1. The reference program of the dip-or-place study task"
"$ersa" validate "$program" | tail -n 1
"$ersa" validate --json "$program" > "$out/validation.json"
"$ersa" dot "$program" -o "$out/dip_or_place.dot"
dot -Tsvg "$out/dip_or_place.dot" -o "$out/dip_or_place.svg"

echo "== 2. The study cell"
"$ersa" snapshot "$scenario" --camera study --out "$out/cell_study.png"
"$ersa" snapshot "$scenario" --camera top --out "$out/cell_top.png"

echo "== 3. The reference program run in the cell ($schedule)"
"$ersa" run "$scenario" --program "$program" --schedule "$schedule" --out "$out/reference_run"
summary "$out/reference_run/result.json"

echo "== 4. A simulated expert participant teaches the task, then its program is run"
"$ersa" teach "$scenario" --profile expert --seed 1 --out "$out/participant"
"$ersa" run "$scenario" --program "$out/participant/program.json" --schedule "$schedule" --out "$out/participant_run"
summary "$out/participant_run/result.json"

echo
echo "Results in $out/:"
echo "  validation.json, dip_or_place.svg   the reference program's diagnostics and diagram (like the paper's Fig. 2)"
echo "  cell_study.png, cell_top.png        the study cell from the study and top cameras"
echo "  reference_run/                      result.json (per-object outcome and errors), trace.jsonl, keyframes/"
echo "  participant/                        session.jsonl, program.json/.dot, feedback.jsonl, teach.json, keyframes"
echo "  participant_run/                    the taught program run and scored on the same schedule"
echo "  every run directory has config.yaml: the fully resolved configuration it ran with"
echo "  (reproduce: build/default/headless/ersa run DIR/config.yaml ...; settings: docs/configuration.md)"
