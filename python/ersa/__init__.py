"""ERSA from Python (docs/python.md).

The engine (programs, validator, interpreter, session logs, gesture recognizer) comes from the
C++ module _ersa; results and study rows are plain JSON/CSV files read here.

    import ersa
    p = ersa.load_program("scenarios/programs/dip_or_place.json")
    print(p.validate())
    robot = ersa.KinematicDouble()
    print(ersa.run(p, robot, robot.camera(["dip", "place"]), idle_timeout=5.0)["end"])
"""
import csv
import json
import math
import os


def _find_data_dir():
    # The engine finds the robot model under share/ersa: above the package in an install
    # (PREFIX/lib/python3/dist-packages/ersa -> PREFIX/share/ersa) or in the build tree.
    if os.environ.get("ERSA_DATA_DIR"):
        return
    d = os.path.dirname(os.path.abspath(__file__))
    while True:
        cand = os.path.join(d, "share", "ersa")
        if os.path.isdir(os.path.join(cand, "assets")):
            os.environ["ERSA_DATA_DIR"] = cand
            return
        parent = os.path.dirname(d)
        if parent == d:
            return
        d = parent


_find_data_dir()

from ._ersa import (Detection, MoveOutcome, PerceptionPort, PerceptionResult, Pose, Program,  # noqa: E402
                    RobotPort, load_program, parse_program, read_session, recognize, run)

__all__ = ["Detection", "MoveOutcome", "PerceptionPort", "PerceptionResult", "Pose", "Program", "RobotPort",
           "load_program", "parse_program", "read_session", "recognize", "run", "recognize_session",
           "read_result", "read_rows", "KinematicDouble"]


def recognize_session(path, config=None, all=False):
    """Gestures in a session log file (as `ersa recognize --json`)."""
    s = read_session(path)
    return recognize(s["t"], s["q"], config=config, all=all)


def read_result(path):
    """result.json of `ersa run` as a dict (docs/schemas/result.schema.json)."""
    with open(path) as f:
        r = json.load(f)
    if r.get("format") != "ersa-run-result":
        raise ValueError(f"{path}: not an ersa run result (format {r.get('format')!r})")
    return r


def read_rows(path):
    """participants.csv of `ersa study` as a list of dicts; numbers as int/float, empty cells as None."""
    def value(v):
        if v == "":
            return None
        for conv in (int, float):
            try:
                return conv(v)
            except ValueError:
                pass
        return v
    with open(path, newline="") as f:
        return [{k: value(v) for k, v in row.items()} for row in csv.DictReader(f)]


class KinematicDouble(RobotPort):
    """A robot that reaches every target in the workspace in straight lines at a fixed speed; its
    camera() sees one object at a time at `pickup` until the gripper has closed on it and opened
    again (a stand-in for a real robot, for trying programs without the cell)."""

    def __init__(self, start=None, speed=0.25, reach=1.1):
        super().__init__()
        self._pose = start or Pose((0.5, 0.05, 0.5), (0.0, 1.0, 0.0, 0.0), "open")
        self._t = 0.0
        self.speed, self.reach = speed, reach
        self.moves = []
        self.on_move = []  # called with each reached target (the camera tracks the gripper)

    def current_pose(self):
        return self._pose

    def move_to(self, target):
        p = target.position
        if math.dist(p, (0, 0, 0)) > self.reach or p[2] < 0:
            return MoveOutcome.unreachable
        self._t += math.dist(p, self._pose.position) / self.speed + (0.5 if target.tool != self._pose.tool else 0.0)
        self._pose = target
        self.moves.append(target)
        for f in self.on_move:
            f(target)
        return MoveOutcome.reached

    def now(self):
        return self._t

    def wait(self, seconds):
        self._t += seconds

    def camera(self, classes, pickup=(0.5, 0.0, 0.03)):
        cam = _PickupCamera(self, list(classes), pickup)
        self.on_move.append(cam.moved)
        return cam


class _PickupCamera(PerceptionPort):
    def __init__(self, robot, classes, pickup):
        super().__init__()
        self.robot, self.classes, self.pickup, self.held = robot, classes, pickup, False

    def moved(self, pose):
        near = math.dist(pose.position[:2], self.pickup[:2]) < 0.03
        if not self.held and pose.tool == "closed" and near and self.classes:
            self.held = True
        elif self.held and pose.tool == "open":
            self.held = False
            self.classes.pop(0)

    def perceive(self):
        pose = self.robot.current_pose()
        seen = []
        if self.classes and not self.held:
            cls = self.classes[0]
            seen.append(Detection(cls, self.pickup, symmetry_angle=0.0 if cls == "dip" else math.pi / 2))
        return PerceptionResult(pose.position, pose.quaternion, seen)
