#!/usr/bin/env bash
# ersa config prints every setting; --set changes what ersa recognize finds in a session; config.yaml
# is saved next to results and loads back.
set -euo pipefail
ersa="$1"; make_session="$2"; src="$3"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# 1. The resolved configuration has every section and loads back as a scenario.
"$ersa" config "$src/scenarios/dip_or_place.yaml" > "$tmp/config.yaml"
for key in "physics:" "system:" "recognizer:" "programmer:" "motion:" "perception:" "detector:" "checker:" "image_check:" "pin_min_depth_m:"; do
  grep -q "$key" "$tmp/config.yaml" || fail "ersa config lacks $key"
done
"$ersa" config "$tmp/config.yaml" > "$tmp/again.yaml"
cmp "$tmp/config.yaml" "$tmp/again.yaml" || fail "the resolved configuration does not load back to itself"
# (outputs go to files first: grep -q closing a pipe early would fail the pipeline under pipefail)
"$ersa" config "$src/scenarios/dip_or_place.yaml" --set system.recognizer.pin_min_depth_m=0.02 > "$tmp/set.yaml"
grep -q "pin_min_depth_m: 0.02" "$tmp/set.yaml" || fail "--set not applied"
set +e
msg="$("$ersa" config "$src/scenarios/dip_or_place.yaml" --set system.recognizer.pin_depth=1 2>&1)"; rc=$?
set -e
[ "$rc" = 2 ] || fail "unknown --set key: exit $rc"
echo "$msg" | grep -q "system.recognizer.pin_depth: no such setting" || fail "unknown --set key message: $msg"
"$ersa" config --doc > "$tmp/doc.md"
grep -qF '| `system.recognizer.pin_min_depth_m` | number | `0.01` | m |' "$tmp/doc.md" || fail "--doc row"

# 2. A 15-20 mm pin made through the joints: recognized with the defaults (min depth 10 mm), not
#    once the minimum depth is raised to 40 mm.
"$make_session" "$tmp/pin.jsonl" pin_down 3
n_default="$("$ersa" recognize "$tmp/pin.jsonl" | grep -c pin_down || true)"
[ "$n_default" = 1 ] || { "$ersa" recognize --all "$tmp/pin.jsonl"; fail "default recognizer found $n_default pin_down"; }
n_raised="$("$ersa" recognize "$tmp/pin.jsonl" --set system.recognizer.pin_min_depth_m=0.04 --set system.recognizer.pin_max_depth_m=0.2 | grep -c pin_down || true)"
[ "$n_raised" = 0 ] || fail "raised threshold still found $n_raised pin_down"
# The same setting from a scenario's system section.
printf 'version: 1\nsystem:\n  recognizer: {pin_min_depth_m: 0.04}\n' > "$tmp/deep.yaml"
n_file="$("$ersa" recognize "$tmp/pin.jsonl" --scenario "$tmp/deep.yaml" | grep -c pin_down || true)"
[ "$n_file" = 0 ] || fail "system section not used by recognize"

# 3. The generated reference and schemas in docs/ are what the declarations say (no drift).
"$ersa" config --doc | diff -u "$src/docs/configuration.md" - || fail "docs/configuration.md is stale: regenerate with ersa config --doc"
for name in config teach result participant summary calibration; do
  "$ersa" config --schema "$name" | diff -u "$src/docs/schemas/$name.schema.json" - || fail "docs/schemas/$name.schema.json is stale"
done

# 4. What is written validates against its schema: teach.json of a replayed session and
#    config.yaml next to it (jsonschema from Debian's python3-jsonschema).
"$ersa" program "$tmp/pin.jsonl" --scenario "$src/scenarios/dip_or_place.yaml" --out "$tmp/replay" \
  --set system.recognizer.pin_min_depth_m=0.012 > /dev/null
grep -q "pin_min_depth_m: 0.012" "$tmp/replay/config.yaml" || fail "config.yaml does not record the --set"
/usr/bin/python3 - "$tmp/replay" "$src/docs/schemas" <<'PY'
import json, sys, yaml, jsonschema
out, schemas = sys.argv[1], sys.argv[2]
teach = json.load(open(f"{out}/teach.json"))
jsonschema.validate(teach, json.load(open(f"{schemas}/teach.schema.json")))
jsonschema.validate(yaml.safe_load(open(f"{out}/config.yaml")), json.load(open(f"{schemas}/config.schema.json")))
# The shipped calibration file against the schema generated from its declarations.
import os
calib = os.path.join(os.path.dirname(schemas.rstrip("/")), "..", "scenarios", "calibration", "paper.yaml")
jsonschema.validate(yaml.safe_load(open(calib)), json.load(open(f"{schemas}/calibration.schema.json")))
assert teach["source"] == "replay" and teach["gestures_performed"] >= 1, teach
PY
echo "config CLI: ok"
