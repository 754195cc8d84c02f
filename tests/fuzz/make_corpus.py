#!/usr/bin/env python3
"""Writes the seed corpora of the fuzz targets (tests/fuzz/corpus/NAME/): the shipped files, the
tests' broken-file cases and the hostile inputs of tests/headless/limits_test.sh (small forms of
them). Run from the repository root; the output is checked in, so rerun it only to add seeds."""
import json, os, shutil, glob

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
out = os.path.join(root, "tests", "fuzz", "corpus")

def put(target, name, text):
    d = os.path.join(out, target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "w") as f:
        f.write(text)

def copy(target, pattern):
    for p in sorted(glob.glob(os.path.join(root, pattern))):
        with open(p) as f:
            put(target, os.path.basename(p), f.read())

# ---- program JSON
with open(os.path.join(root, "scenarios/programs/dip_or_place.json")) as f:
    ref = json.load(f)
put("program", "dip_or_place.json", json.dumps(ref, indent=1))
small = {"format": "ersa-program", "version": 1, "variables": 1, "initial_state": "a",
         "states": [{"name": "a"}, {"name": "b", "comment": "c"}],
         "inputs": [{"name": "cube", "conditions": [{"object_class": "place", "region": {"type": "world_box", "min": [0, 0, 0], "max": [1, 1, 1]}}]}],
         "transitions": [{"from": "a", "to": "b", "input": "epsilon", "update": {"kind": "save", "variable": 1}},
                         {"from": "b", "to": "a", "input": "cube", "update": {"kind": "relative_to_object",
                          "pose": {"position": [0, 0, 0.1], "orientation": {"w": 1, "x": 0, "y": 0, "z": 0}, "tool": "closed"}}}]}
put("program", "small.json", json.dumps(small))
def mutated(name, f):
    p = json.loads(json.dumps(small)); f(p); put("program", name, json.dumps(p))
mutated("variables_1e9.json", lambda p: p.update(variables=1000000000))
mutated("comment_in_update.json", lambda p: p["transitions"][0]["update"].update(comment="x"))
mutated("comment_not_string.json", lambda p: p.update(comment=3))
mutated("variable_zero.json", lambda p: p["transitions"][0]["update"].update(variable=0))
mutated("version_big.json", lambda p: p.update(version=4294967297))
mutated("rolled_loop.json", lambda p: p["transitions"][1].update(rolled_loop=True))
mutated("rolled_loop_not_bool.json", lambda p: p["transitions"][1].update(rolled_loop="yes"))
mutated("cone.json", lambda p: p["inputs"][0]["conditions"][0].update(region={"type": "cone", "bearing": [0, 0, 1], "half_angle": 0.3, "range_min": 0.1, "range_max": 0.5}))
put("program", "huge_number.json", json.dumps(small).replace('"variables": 1', '"variables": 1e400'))
put("program", "deep.json", '{"format":"ersa-program","comment":' + "[" * 70 + "]" * 70 + "}")
put("program", "syntax.json", '{"format": "ersa-program", "version": 1,')

# ---- session JSONL
header = {"type": "header", "format": "ersa-session", "version": 1, "robot": "kuka_lwr4_2f85", "rate_hz": 100,
          "scenario": "s.yaml", "seed": 3, "source": "recorded", "profile": "expert"}
def sample(t, g=0.085):
    return {"type": "sample", "t": t, "q": [0.0, 0.5, 0.0, -1.4, 0.0, 1.24, 0.0], "gripper": g}
lines = [header, sample(0.0), sample(0.01, "open"), {"type": "button", "t": 0.01, "button": "GRIPPER"},
         {"type": "event", "t": 0.02, "kind": "object_arrived", "class": "cube", "pose": {"p": [1, 2, 3]}},
         {"type": "annotation", "t_start": 0.0, "t_end": 0.015, "intent": "pin_down", "place": "p1"}, sample(0.03, "closed")]
put("session", "small.jsonl", "".join(json.dumps(l) + "\n" for l in lines))
put("session", "truncated.jsonl", "".join(json.dumps(l) + "\n" for l in lines[:3]) + '{"type":"sample","t":0.0')
put("session", "version_big.jsonl", json.dumps(dict(header, version=4294967297)) + "\n" + json.dumps(sample(0)) + "\n")
put("session", "version_negative.jsonl", json.dumps(dict(header, version=-4294967295)) + "\n")
put("session", "deep_extra.jsonl", json.dumps(header)[:-1] + ',"x":' + "[" * 70 + "]" * 70 + "}\n")
put("session", "huge_number.jsonl", json.dumps(header) + "\n" + json.dumps(sample(0)).replace("0.0,", "1e400,", 1) + "\n")
put("session", "far_time.jsonl", json.dumps(header) + "\n" + json.dumps(sample(0)) + "\n" + json.dumps(sample(1e12)) + "\n")
put("session", "nan.jsonl", json.dumps(header) + "\n" + '{"type":"sample","t":0.5,"q":[NaN,0,0,0,0,0,0],"gripper":0}\n')

# ---- YAML readers: shipped files and the broken-file cases of the tests
copy("scenario", "scenarios/dip_or_place.yaml")
copy("scenario", "tests/task/data/*.yaml")
put("scenario", "dup_key.yaml", "version: 1\nname: a\nname: b\n")
put("scenario", "huge_number.yaml", "version: 1\nphysics:\n  dt: 1e400\n")
put("scenario", "arrivals_2e9.yaml", "version: 1\narrivals: {mode: random, count: 2000000000}\n")
put("scenario", "dt_tiny.yaml", "version: 1\nphysics: {dt: 1.0e-12}\n")
put("scenario", "camera_huge.yaml", "version: 1\ncameras: [{name: big, width: 60000, height: 60000, pose: {xyz: [0, 0, 1]}}]\n")
put("scenario", "mass_huge.yaml", "version: 1\nobject_classes: [{name: dip, role: dip, shape: cylinder, mass: 1.0e300}, {name: place, mass: 1.0e-12}]\n")
put("scenario", "system.yaml", "version: 1\nsystem:\n  run: {time_limit: 100000}\n  recognizer: {}\n")
put("scenario", "deep.yaml", "version: 1\nname: " + "[" * 60 + "]" * 60 + "\n")
copy("plan", "scenarios/dip_or_place.plan.yaml")
copy("profile", "scenarios/profiles/*.yaml")
copy("schedule", "scenarios/schedules/*.yaml")
copy("rubric", "scenarios/rubric.yaml")
copy("study", "scenarios/studies/*.yaml")
copy("study", "tests/batch/data/*.yaml")
# a path component longer than NAME_MAX: reported by the reader, not thrown out of it (the long run's find)
put("study", "crash_name_too_long.yaml", "version: 1\nscenario: " + "a" * 300 + ".yaml\nparticipants: 1\nbase_seed: 1\n"
    "population: {profiles: [expert]}\n")
# ---- the training server's messages (one per line, one connection)
msgs = ['{"type":"grab","seq":1,"point":[0.4,0.0,0.5]}', '{"type":"drag","seq":2,"offset":[0,0,-0.03],"twist":0.2}',
        '{"type":"release","seq":3}', '{"type":"button","seq":4,"button":"VARIABLE"}', '{"type":"hint","seq":5}',
        '{"type":"tutorial","seq":6,"action":"next"}', '{"type":"score","seq":7}', '{"type":"ping","seq":8,"t":1.5}']
put("train_message", "session.txt", "\n".join(msgs) + "\n")
put("train_message", "bad.txt", '{"type":"drag","offset":[0,0,0]}\n{"type":"drag","seq":5,"offset":[0,0,0]}\n{"seq":1e400}\n' + "[" * 70 + "\n")
put("train_message", "replay.txt", '{"type":"seek","seq":1,"t":12.5}\n{"type":"play","seq":2,"playing":true,"speed":4}\n'
    '{"type":"play","seq":3,"playing":false}\n{"type":"seek","seq":4,"t":"x"}\n')
# ---- motion recordings (ersa run --motion; docs/formats/motion.md)
mh = '{"type":"header","format":"ersa-motion","version":1,"rate_hz":25,"joints":["a1","a2","a3","a4","a5","a6","a7"],"classes":["dip","place"]}'
mf = '{"t":0.04,"q":[0,0.5,0,-1.4,0,1.24,0],"finger":0.04,"objects":[[1,1,0.5,0.05,0.02,0,0,0,1]]}'
frames = [mf.replace('0.04', '%.2f' % (0.04 * (k + 1)), 1) for k in range(20)]
put("motion", "run.jsonl", mh + "\n" + "\n".join(frames) + "\n")
put("motion", "small.jsonl", mh + "\n" + mf + "\n")
put("motion", "non_monotonic.jsonl", mh + "\n" + mf + "\n" + mf + "\n")
put("motion", "bad_class.jsonl", mh + "\n" + mf.replace("[1,1,", "[1,7,") + "\n")
put("motion", "bad_quat.jsonl", mh + "\n" + mf.replace(",0,0,0,1]]", ",0,0,0,3]]") + "\n")
put("motion", "no_header.jsonl", mf + "\n")
put("motion", "huge_t.jsonl", mh + "\n" + mf.replace("0.04", "1e400", 1) + "\n")
# ---- program versions (ersa teach/train/program: programs.jsonl; docs/formats/programs.md)
import json as _json
_ref = _json.load(open(os.path.join(root, "scenarios", "programs", "dip_or_place.json")))
def _cut(n):
    p = dict(_ref)
    p["transitions"] = _ref["transitions"][:n]
    return p
_lines = [_json.dumps({"t": 0.5 * k, "program": _cut(k)}, separators=(",", ":")) for k in range(0, 28, 3)]
put("program_history", "session.jsonl", "\n".join(_lines) + "\n")
put("program_history", "small.jsonl", _lines[0] + "\n" + _lines[1] + "\n")
put("program_history", "back.jsonl", _lines[2] + "\n" + _lines[1] + "\n")
put("program_history", "unknown.jsonl", '{"t":1,"program":{},"x":2}\n{"t":"1"}\n[1]\n' + "[" * 70 + "\n")
print("corpora in", out)
