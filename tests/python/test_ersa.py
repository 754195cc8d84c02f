"""import ersa: the Python binding against the shipped program, a gesture session made through
the robot's joints, and the Python-side readers. Run by ctest (python.binding) with the build
tree's python/ on PYTHONPATH; MAKE_SESSION and ERSA_SOURCE_DIR from the test's environment."""
import json
import math
import os
import subprocess
import tempfile
import unittest

import numpy as np

import ersa

SRC = os.environ["ERSA_SOURCE_DIR"]
PROGRAM = os.path.join(SRC, "scenarios", "programs", "dip_or_place.json")


class Programs(unittest.TestCase):
    def test_shipped_program_loads_and_validates(self):
        p = ersa.load_program(PROGRAM)
        with open(PROGRAM) as f:
            raw = json.load(f)
        self.assertEqual(len(p.transitions), len(raw["transitions"]))
        self.assertIn("observe", p.states)
        self.assertEqual([d for d in p.validate() if d["severity"] == "error"], [])

    def test_broken_program_names_the_field(self):
        with self.assertRaises(ValueError) as e:
            ersa.parse_program('{"format": "ersa-program", "version": 1, "variables": 0, "initial_state": "a", "states": 3, "inputs": [], "transitions": []}')
        self.assertIn("states", str(e.exception))

    def test_restore_before_save_is_an_error(self):
        with open(PROGRAM) as f:
            raw = json.load(f)
        for t in raw["transitions"]:  # drop every save: the restores now come first
            if t["update"]["kind"] == "save":
                t["update"] = {"kind": "relative", "pose": {"position": [0, 0, 0], "orientation": {"w": 1, "x": 0, "y": 0, "z": 0}, "tool": t["update"].get("tool", "open")}}
        codes = {d["code"] for d in ersa.parse_program(json.dumps(raw)).validate()}
        self.assertTrue(any("restore" in c for c in codes), codes)


class Running(unittest.TestCase):
    def test_both_cases_on_the_kinematic_double(self):
        p = ersa.load_program(PROGRAM)
        robot = ersa.KinematicDouble()
        r = ersa.run(p, robot, robot.camera(["dip", "place", "dip"]), idle_timeout=5.0)
        self.assertEqual(r["end"], "idle", r["message"])
        visited = {s["to"] for s in r["trace"]}
        self.assertTrue(any(v.startswith("dip") for v in visited), visited)
        self.assertTrue(any(v.startswith("place") for v in visited), visited)
        self.assertTrue(all(s["outcome"] == "reached" for s in r["trace"]))
        self.assertGreater(len(robot.moves), 20)

    def test_a_python_robot_that_cannot_reach(self):
        class Stuck(ersa.RobotPort):
            def __init__(self):
                super().__init__()
                self.t = 0.0

            def current_pose(self):
                return ersa.Pose((0.5, 0.05, 0.5), (0, 1, 0, 0))

            def move_to(self, target):
                return ersa.MoveOutcome.unreachable

            def now(self):
                return self.t

            def wait(self, s):
                self.t += s

        class Blind(ersa.PerceptionPort):
            def perceive(self):
                return ersa.PerceptionResult((0, 0, 1), (1, 0, 0, 0), [])

        r = ersa.run(ersa.load_program(PROGRAM), Stuck(), Blind(), idle_timeout=1.0)
        self.assertEqual(r["end"], "move_failed")
        self.assertEqual(r["trace"][-1]["outcome"], "unreachable")

    def test_bad_pose_arguments(self):
        with self.assertRaises(ValueError):
            ersa.Pose((0, 0, 0), (1, 0, 0, 0), "half")


class Sessions(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.pin = os.path.join(cls.tmp.name, "pin.jsonl")
        subprocess.run([os.environ["MAKE_SESSION"], cls.pin, "pin_down", "3"], check=True)

    def test_session_as_arrays(self):
        s = ersa.read_session(self.pin)
        self.assertEqual(s["q"].ndim, 2)
        self.assertEqual(s["q"].shape, (len(s["t"]), 7))
        self.assertTrue(np.all(np.diff(s["t"]) > 0))
        self.assertGreater(s["header"]["rate_hz"], 0)

    def test_recognizer_and_its_thresholds(self):
        found = [g["kind"] for g in ersa.recognize_session(self.pin)]
        self.assertEqual(found, ["pin_down"])
        deeper = ersa.recognize_session(self.pin, config={"pin_min_depth_m": 0.04, "pin_max_depth_m": 0.2})
        self.assertEqual([g["kind"] for g in deeper], [])
        with self.assertRaises(ValueError):
            ersa.recognize_session(self.pin, config={"pin_depth": 1})

    def test_missing_session_names_the_file(self):
        with self.assertRaises(ValueError) as e:
            ersa.read_session(os.path.join(self.tmp.name, "none.jsonl"))
        self.assertIn("none.jsonl", str(e.exception))


class Files(unittest.TestCase):
    def test_rows_and_results(self):
        with tempfile.TemporaryDirectory() as d:
            rows = os.path.join(d, "participants.csv")
            with open(rows, "w") as f:
                f.write("participant,profile,pacu_level,hints\n1,novice,3,\n2,expert,5,0\n")
            r = ersa.read_rows(rows)
            self.assertEqual(r[0]["pacu_level"], 3)
            self.assertIsNone(r[0]["hints"])
            res = os.path.join(d, "result.json")
            with open(res, "w") as f:
                json.dump({"format": "other"}, f)
            with self.assertRaises(ValueError):
                ersa.read_result(res)


if __name__ == "__main__":
    unittest.main()
