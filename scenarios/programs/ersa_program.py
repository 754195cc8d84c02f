"""Helpers that write reference ERSA programs (scenarios/programs/make_*.py) from a planned layout.

The numbers of the camera mount come from assets/robot/lwr4_2f85.urdf; the input regions are the
cones the programmer makes when it sees the object from the taught pose (docs/programming.md).
Only the standard library is used; output is deterministic.
"""
import json
import math
import os

# --- camera mount (assets/robot/lwr4_2f85.urdf): X_tcp_camera -----------------------------
# gripper_base -> tcp: (0, 0, 0.13); gripper_base -> camera optical: (0.06, 0, 0.0675 + 0.0125), yaw +90 deg
P_TCP_CAMERA = (0.06, 0.0, 0.08 - 0.13)
YAW_TCP_CAMERA = math.pi / 2

CONE_HALF_ANGLE = math.radians(15.0)  # the programmer's default; 20 deg catches the neighbouring cross


def mat_mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def mat_vec(a, v):
    return [sum(a[i][k] * v[k] for k in range(3)) for i in range(3)]


def transpose(a):
    return [[a[j][i] for j in range(3)] for i in range(3)]


def rot_x(t):
    c, s = math.cos(t), math.sin(t)
    return [[1, 0, 0], [0, c, -s], [0, s, c]]


def rot_z(t):
    c, s = math.cos(t), math.sin(t)
    return [[c, -s, 0], [s, c, 0], [0, 0, 1]]


R_DOWN = rot_x(math.pi)               # TCP z (approach) pointing down
Q_DOWN = {"w": 0.0, "x": 1.0, "y": 0.0, "z": 0.0}
Q_IDENTITY = {"w": 1.0, "x": 0.0, "y": 0.0, "z": 0.0}


def r6(v):
    return [round(x, 6) + 0.0 for x in v]


def pose(position, orientation, tool):
    return {"position": r6(position), "orientation": orientation, "tool": tool}


def camera_at(tcp_position):
    p = [tcp_position[i] + mat_vec(R_DOWN, P_TCP_CAMERA)[i] for i in range(3)]
    return p, mat_mul(R_DOWN, rot_z(YAW_TCP_CAMERA))


def cone(tcp_position, object_position, band=(0.65, 1.4)):
    p_cam, R_cam = camera_at(tcp_position)
    v = mat_vec(transpose(R_cam), [object_position[i] - p_cam[i] for i in range(3)])
    r = math.sqrt(sum(x * x for x in v))
    return {"type": "cone", "bearing": r6([x / r for x in v]), "half_angle": round(CONE_HALF_ANGLE, 6),
            "range_min": round(band[0] * r, 4), "range_max": round(band[1] * r, 4)}




def absolute(position, tool):
    return {"kind": "absolute", "pose": pose(position, Q_DOWN, tool)}


def relative(dx, dy, dz, tool):  # offset in the TCP frame (z = approach = down here)
    return {"kind": "relative", "pose": pose((dx, dy, dz), Q_IDENTITY, tool)}


def object_relative(dz, tool):  # TCP above the object's centre by dz, gripper down
    return {"kind": "relative_to_object", "pose": pose((0, 0, dz), Q_DOWN, tool)}


def up(position, dz):
    return (position[0], position[1], position[2] + dz)




class ProgramBuilder:
    """States and transitions in the order they are added (the order a plan teaches them)."""

    def __init__(self):
        self.states, self.transitions, self.inputs = [], [], []

    def state(self, name, position):
        self.states.append({"name": name, "taught_position": r6(position)})
        return name

    def move(self, frm, to, update, inp="epsilon"):
        self.transitions.append({"from": frm, "to": to, "input": inp, "update": update})

    def write(self, path, name, description, variables):
        program = {
            "format": "ersa-program",
            "version": 1,
            "name": name,
            "description": description,
            "variables": variables,
            "initial_state": "start",
            "states": self.states,
            "inputs": self.inputs,
            "transitions": self.transitions,
        }
        with open(path, "w") as f:
            json.dump(program, f, indent=2)
            f.write("\n")
        print(path)
