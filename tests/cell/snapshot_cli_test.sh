#!/usr/bin/env bash
# `ersa snapshot`: frames and sidecars for each camera, --joints, --depth, and exit 2 with a clear
# message on bad joints, unknown cameras and unreadable scenarios.
set -u
ersa="$1"; root="$2"; tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
scn="$root/scenarios/dip_or_place.yaml"
fail=0
expect() {  # expect CODE DESCRIPTION -- command...
  local want=$1 what=$2; shift 3
  "$@" >"$tmp/out" 2>"$tmp/err"; local got=$?
  if [ "$got" != "$want" ]; then echo "FAIL: $what: exit $got, want $want"; cat "$tmp/out" "$tmp/err"; fail=1;
  else echo "ok: $what"; fi
}
err_has() { grep -q -- "$1" "$tmp/err" || { echo "FAIL: stderr lacks '$1': $(cat "$tmp/err")"; fail=1; }; }
check_json() {  # check_json FILE KIND WIDTH HEIGHT
  /usr/bin/python3 - "$@" <<'PY' || { echo "FAIL: sidecar $1"; fail=1; }
import json, sys
j = json.load(open(sys.argv[1]))
assert j["format"] == "ersa-camera-frame" and j["kind"] == sys.argv[2], j
assert j["width"] == int(sys.argv[3]) and j["height"] == int(sys.argv[4]), j
assert len(j["X_world_camera"]["position"]) == 3 and len(j["X_world_camera"]["quaternion_wxyz"]) == 4
PY
}
png_size() { /usr/bin/python3 -c "import struct,sys; d=open(sys.argv[1],'rb').read(33); print(*struct.unpack('>II', d[16:24]), d[24], d[25])" "$1"; }

expect 0 "study snapshot" -- "$ersa" snapshot "$scn" --camera study --out "$tmp/study.png"
check_json "$tmp/study.json" colour 1024 768
[ "$(png_size "$tmp/study.png")" = "1024 768 8 2" ] || { echo "FAIL: study.png is $(png_size "$tmp/study.png")"; fail=1; }
expect 0 "top snapshot" -- "$ersa" snapshot "$scn" --camera top --out "$tmp/top.png"
check_json "$tmp/top.json" colour 640 480
obs="0,-0.6,0,1.4,0,-1.1415926535897931,0"   # robot-model.md: TCP at (0.58, 0, 0.27) pointing down
expect 0 "wrist snapshot with depth and joints" -- "$ersa" snapshot "$scn" --camera wrist --out "$tmp/wrist.png" \
  --depth "$tmp/wrist_depth.png" --joints "$obs" --seed 3
check_json "$tmp/wrist.json" colour 640 480
check_json "$tmp/wrist_depth.json" depth 640 480
[ "$(png_size "$tmp/wrist_depth.png")" = "640 480 16 0" ] || { echo "FAIL: depth png is $(png_size "$tmp/wrist_depth.png")"; fail=1; }
# Same seed: same bytes; the sidecar pose follows the joints.
expect 0 "wrist snapshot again" -- "$ersa" snapshot "$scn" --camera wrist --out "$tmp/wrist2.png" \
  --depth "$tmp/wrist_depth2.png" --joints "$obs" --seed 3
cmp -s "$tmp/wrist_depth.png" "$tmp/wrist_depth2.png" || { echo "FAIL: depth not reproducible"; fail=1; }
cmp -s "$tmp/wrist.png" "$tmp/wrist2.png" || { echo "FAIL: colour not reproducible"; fail=1; }

# Default pose: where a session starts (the plan's home over the table): the wrist camera sees the
# workspace (the table, the arrival rectangle), not a uniform background as at initial_q.
expect 0 "wrist snapshot at home" -- "$ersa" snapshot "$scn" --camera wrist --out "$tmp/wrist_home.png"
expect 0 "wrist snapshot at initial_q" -- "$ersa" snapshot "$scn" --camera wrist --pose initial --out "$tmp/wrist_initial.png"
/usr/bin/python3 - "$tmp/wrist_home" "$tmp/wrist_initial" <<'PY' || fail=1
import json, os, sys
home, initial = sys.argv[1:3]
pose = json.load(open(home + ".json"))["X_world_camera"]
p = pose["position"]
w, x, y, z = pose["quaternion_wxyz"]
# The camera's optical axis (its +z) in the world: the third column of the rotation.
axis = (2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y))
size_home, size_initial = os.path.getsize(home + ".png"), os.path.getsize(initial + ".png")
print(f"wrist at home: camera at {[round(v, 3) for v in p]}, axis {[round(v, 2) for v in axis]}, png {size_home} B; at initial_q png {size_initial} B")
# Over the table (x 0.2..0.8 m, |y| < 0.6 m, up to 0.8 m high) looking down; an image with
# content (the uniform frame at initial_q compresses to 2.5 kB, the workspace to 7 kB).
ok = 0.2 < p[0] < 0.8 and abs(p[1]) < 0.6 and 0.2 < p[2] < 0.8 and axis[2] < -0.8 and size_home > 2 * size_initial
if not ok: print("FAIL: the wrist camera at home does not look down on the workspace"); sys.exit(1)
PY
expect 2 "unknown pose" -- "$ersa" snapshot "$scn" --camera wrist --pose nowhere --out "$tmp/x.png"
expect 2 "six joints" -- "$ersa" snapshot "$scn" --camera wrist --out "$tmp/x.png" --joints 0,0,0,0,0,0
err_has "got 6 values"
expect 2 "joint beyond its limit" -- "$ersa" snapshot "$scn" --out "$tmp/x.png" --joints 0,0,0,3.0,0,0,0
err_has "q4 = 3 rad is outside the joint limits"
expect 2 "not a number" -- "$ersa" snapshot "$scn" --out "$tmp/x.png" --joints 0,0,x,0,0,0,0
err_has "'x' is not a number"
expect 2 "unknown camera" -- "$ersa" snapshot "$scn" --camera side --out "$tmp/x.png"
err_has "unknown camera 'side' (known: wrist, study, top)"
expect 2 "missing scenario" -- "$ersa" snapshot "$tmp/none.yaml" --out "$tmp/x.png"
err_has "none.yaml"
printf 'version: 1\ntable: {sise: [1, 1]}\n' > "$tmp/bad.yaml"
expect 2 "broken scenario" -- "$ersa" snapshot "$tmp/bad.yaml" --out "$tmp/x.png"
err_has "bad.yaml:2"
expect 2 "no --out" -- "$ersa" snapshot "$scn"
expect 2 "unwritable output" -- "$ersa" snapshot "$scn" --out /proc/none/x.png
[ -e "$tmp/x.png" ] && { echo "FAIL: an image was written on error"; fail=1; }
expect 0 "help" -- "$ersa" snapshot --help
exit $fail
