#!/bin/bash
# A task written by a researcher, in files only: its own fixtures (an arrival tray, a bath and a
# bin, where the study cell has none of them), its own classes and roles composed from the
# registered kinds (dip_and_return into the bath, deliver_into the bin), its plan. The expert
# teaches it from the plan, and the taught program, run on a schedule of both classes, gets every
# object right. Then the mistakes a researcher makes in such files are refused with file, line
# and field (docs/tasks.md, "When a file is wrong").
# Usage: researcher_task_test.sh ERSA_BINARY
set -euo pipefail
ersa="$1"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

cat > "$tmp/wash.yaml" <<'YAML'
version: 1
name: wash_and_bin
random_seed: 4
fixtures:
  - {name: tray, kind: area, center: [0.48, -0.08], size: [0.14, 0.14], line_width: 0.006}
  - {name: bath, kind: container, center: [0.30, 0.38], size: [0.13, 0.13], rim_height: 0.09, colour: [0.6, 0.6, 0.65]}
  - {name: bin, kind: container, center: [0.28, -0.42], size: [0.15, 0.15], rim_height: 0.07, colour: [0.55, 0.5, 0.45]}
object_classes:
  - {name: green, role: washed, shape: cylinder, size: [0.04, 0.06], mass: 0.08, colour: [0.1, 0.75, 0.15], friction: 0.8, symmetry: {continuous: true}}
  - {name: yellow, role: binned, shape: box, size: [0.04, 0.04, 0.04], mass: 0.06, colour: [0.9, 0.8, 0.1], friction: 0.8, symmetry: {continuous: false, period: 1.5707963267948966}}
roles:
  - {name: washed, kind: dip_and_return, fixture: bath, depth: 0.025}
  - {name: binned, kind: deliver_into, fixture: bin}
arrivals: {area: tray, sequence: [green, yellow, green, yellow], position_range: [0.015, 0.015]}
YAML

cat > "$tmp/wash.plan.yaml" <<'YAML'
version: 1
scenario: wash_and_bin
home: {fixture: tray, offset: [-0.10, -0.05, 0.60]}
max_session_time_s: 1500
cases:
  - name: green
    teach_when: {state: start, sees: green}
    steps:
      - {do: absolute_move, label: observe, at: {fixture: tray, offset: [0, 0, 0.50]}}
      - {do: branch, label: green_object, expect: new_input}
      - {do: object_move, label: g_above, at: {object: [0, 0, 0.105]}, align: object}
      - {do: relative_move, label: g_at, at: {object: [0, 0, 0.005]}}
      - {do: gripper, label: g_closed}
      - {do: save, label: g_saved}
      - {do: relative_move, label: g_lifted, at: {object: [0, 0, 0.155]}}
      - {do: absolute_move, label: g_over_bath, at: {fixture: bath, offset: [0, 0, 0.15]}}
      - {do: absolute_move, label: g_in_bath, at: {fixture: bath, offset: [0, 0, -0.005]}}
      - {do: absolute_move, label: g_out, at: {fixture: bath, offset: [0, 0, 0.15]}}
      - {do: absolute_move, label: g_via, at: {fixture: tray, offset: [0, 0, 0.20]}}
      - {do: restore, label: g_restored}
      - {do: gripper, label: g_released}
      - {do: relative_move, label: g_clear, at: {object: [0, 0, 0.155]}}
      - {do: absolute_move, label: g_home, at: {fixture: tray, offset: [0, 0, 0.50]}}
      - {do: link, to: observe}
  - name: yellow
    teach_when: {state: observe, sees: yellow}
    steps:
      - {do: branch, label: yellow_object, expect: new_input}
      - {do: object_move, label: y_above, at: {object: [0, 0, 0.105]}, align: object}
      - {do: relative_move, label: y_at, at: {object: [0, 0, 0.005]}}
      - {do: gripper, label: y_closed}
      - {do: relative_move, label: y_lifted, at: {object: [0, 0, 0.155]}}
      - {do: absolute_move, label: y_over_bin, at: {fixture: bin, offset: [0, 0, 0.10]}}
      - {do: absolute_move, label: y_in_bin, at: {fixture: bin, offset: [0, 0, 0.03]}}
      - {do: gripper, label: y_released}
      - {do: absolute_move, label: y_home, at: {fixture: tray, offset: [0, 0, 0.50]}}
      - {do: link, to: observe}
YAML

cat > "$tmp/test.yaml" <<'YAML'
version: 1
sequence: [yellow, green, green, yellow, green, yellow]
YAML

"$ersa" config "$tmp/wash.yaml" --task > "$tmp/task.txt" || fail "ersa config --task refused the task"
grep -q "washed: dip_and_return with fixture bath" "$tmp/task.txt" || fail "config --task does not show the role: $(cat "$tmp/task.txt")"
grep -q "tray .*objects arrive here" "$tmp/task.txt" || fail "config --task does not name the arrival area"

"$ersa" teach "$tmp/wash.yaml" --profile expert --seed 5 --out "$tmp/teach" --no-keyframes > "$tmp/teach.log" 2>&1 ||
  { cat "$tmp/teach.log"; fail "the expert did not teach the task"; }
"$ersa" run "$tmp/wash.yaml" --program "$tmp/teach/program.json" --schedule "$tmp/test.yaml" --out "$tmp/run" > "$tmp/run.log" 2>&1 || true
/usr/bin/python3 - "$tmp/run/result.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
bad = [(o["arrival"], o["class"], o["outcome"], o["detail"]) for o in r["objects"] if o["outcome"] != "correct"]
assert r["objects_total"] == 6, r["objects_total"]
assert not bad and r["objects_correct"] == 6, f"not every object correct: {bad}"
roles = {o["class"]: o["role"] for o in r["objects"]}
assert roles == {"green": "washed", "yellow": "binned"}, roles
assert all("dipped" in o for o in r["objects"] if o["class"] == "green"), "dip_and_return objects report dipped"
assert not any("expected_cross" in o for o in r["objects"]), "no role of this task has marks"
PY

# The mistakes: each refused with its file, line and field.
expect_refused() {  # FILE EXPECTED-TEXT COMMAND...
  local file="$1" want="$2"; shift 2
  if "$@" > "$tmp/out.txt" 2>&1; then fail "accepted: $file"; fi
  grep -qF "$want" "$tmp/out.txt" || fail "for $file expected '$want', got: $(cat "$tmp/out.txt")"
}
sed 's/fixture: bin}/fixture: bucket}/' "$tmp/wash.yaml" > "$tmp/bad_fixture.yaml"
expect_refused bad_fixture "bad_fixture.yaml:13:49: roles[1].fixture" "$ersa" config "$tmp/bad_fixture.yaml"
expect_refused bad_fixture "roles[1].fixture: unknown fixture 'bucket'" "$ersa" config "$tmp/bad_fixture.yaml"
sed 's/kind: deliver_into/kind: deliver_to/' "$tmp/wash.yaml" > "$tmp/bad_kind.yaml"
expect_refused bad_kind "roles[1].kind: expected 'dip_and_return', 'place_on_first_free', 'deliver_into', got 'deliver_to'" "$ersa" config "$tmp/bad_kind.yaml"
sed 's/role: binned/role: binnd/' "$tmp/wash.yaml" > "$tmp/bad_role.yaml"
expect_refused bad_role "object_classes[1].role: unknown role 'binnd'" "$ersa" config "$tmp/bad_role.yaml"
sed 's/sequence: \[green, yellow/sequence: [green, purple/' "$tmp/wash.yaml" > "$tmp/bad_class.yaml"
expect_refused bad_class "arrivals.sequence[1]: unknown object class 'purple'" "$ersa" config "$tmp/bad_class.yaml"
sed 's/fixture: bin, offset: \[0, 0, 0.10\]/fixture: bucket, offset: [0, 0, 0.10]/' "$tmp/wash.plan.yaml" > "$tmp/bad_place.plan.yaml"
expect_refused bad_place "bad_place.plan.yaml:33: case 'yellow' step 'y_over_bin': scenario 'wash_and_bin' has no fixture 'bucket'" \
  "$ersa" teach "$tmp/wash.yaml" --plan "$tmp/bad_place.plan.yaml" --profile expert --seed 1 --out "$tmp/bad_teach"
sed 's/offset: \[0, 0, 0.10\]}}/offset: [0, 0, 1.40]}}/' "$tmp/wash.plan.yaml" > "$tmp/far.plan.yaml"
expect_refused far "far.plan.yaml:33: case 'yellow' step 'y_over_bin' at (0.280, -0.420, 1.470) is out of the arm's reach" \
  "$ersa" teach "$tmp/wash.yaml" --plan "$tmp/far.plan.yaml" --profile expert --seed 1 --out "$tmp/far_teach"
echo "PASS: a researcher's task taught and scored; its mistakes refused with file, line and field"
