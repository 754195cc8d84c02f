#!/usr/bin/env python3
"""Writes dip_or_place.json, the reference ERSA for the study task, from the cell's planned layout.

The reference program is what a competent participant teaches (docs/programming.md and docs/operator.md):
observe; branch on the object type; dip branch: object-relative pick, save, absolute dip moves,
restore, release, back to observe; place branch: object-relative pick, go to the rightmost cross,
loop of relative moves while the cross is occupied, place, back to observe.

Numbers come from scenarios/dip_or_place.yaml (layout) and assets/robot/lwr4_2f85.urdf (camera
mount). Rerun after changing either:  python3 scenarios/programs/make_dip_or_place.py
Only the standard library is used; output is deterministic.
"""
import os
import sys

# --- layout (world frame: origin at the robot base on the table top, z up) ---------------
OBSERVE = (0.50, 0.05, 0.50)          # TCP above the arrival rectangle, gripper down
RECT_CENTRE = (0.50, 0.05)
CONTAINER = (0.35, 0.40)              # centre of the green container
RIM_Z = 0.10                          # container rim height
CROSS_RIGHTMOST = (0.30, -0.30)
CROSS_STEP_Y = -0.10                  # next cross to the left (operator's left is -y)
DIP_HALF_HEIGHT = 0.03                # red cylinder, 60 mm tall; object frame at its centre
PLACE_HALF_HEIGHT = 0.02              # blue cube, 40 mm
GRASP_ABOVE_CENTRE = 0.005            # TCP 5 mm above the object's centre: pads clear the table
APPROACH = 0.10                       # pre-grasp height above the grasp pose
LIFT = 0.15
DIP_TCP_Z = RIM_Z - 0.04 + DIP_HALF_HEIGHT + GRASP_ABOVE_CENTRE  # cylinder bottom 40 mm below the rim
ABOVE_CONTAINER_Z = 0.25
CROSS_CHECK_Z = 0.24                  # TCP height when looking at a cross (cube held); lower cuts the cube at the image border
PLACE_CLEARANCE = 0.002

# --- the programs' helpers (camera mount, cones, updates): ersa_program.py -----------------
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from ersa_program import ProgramBuilder, absolute, cone, object_relative, relative, up  # noqa: E402

prog = ProgramBuilder()
state, move, inputs = prog.state, prog.move, prog.inputs

obs = OBSERVE
dip_obj = (RECT_CENTRE[0], RECT_CENTRE[1], DIP_HALF_HEIGHT)
place_obj = (RECT_CENTRE[0], RECT_CENTRE[1], PLACE_HALF_HEIGHT)

state("start", obs)
state("observe", obs)
move("start", "observe", absolute(obs, "open"))

inputs += [
    {"name": "dip_object", "conditions": [{"object_class": "dip", "region": cone(obs, dip_obj), "reference_yaw": 0.0}]},
    {"name": "place_object", "conditions": [{"object_class": "place", "region": cone(obs, place_obj), "reference_yaw": 0.0}]},
]

# Dip branch.
g = up(dip_obj, GRASP_ABOVE_CENTRE)
state("dip_above", up(g, APPROACH))
move("observe", "dip_above", object_relative(GRASP_ABOVE_CENTRE + APPROACH, "open"), "dip_object")
state("dip_at", g)
move("dip_above", "dip_at", relative(0, 0, APPROACH, "open"))
state("dip_closed", g)
move("dip_at", "dip_closed", relative(0, 0, 0, "closed"))
state("dip_saved", g)
move("dip_closed", "dip_saved", {"kind": "save", "variable": 1})
state("dip_lifted", up(g, LIFT))
move("dip_saved", "dip_lifted", relative(0, 0, -LIFT, "closed"))
over = (CONTAINER[0], CONTAINER[1], ABOVE_CONTAINER_Z)
state("dip_over_container", over)
move("dip_lifted", "dip_over_container", absolute(over, "closed"))
dip = (CONTAINER[0], CONTAINER[1], DIP_TCP_Z)
state("dip_in_container", dip)
move("dip_over_container", "dip_in_container", absolute(dip, "closed"))
state("dip_out", over)
move("dip_in_container", "dip_out", absolute(over, "closed"))
via = (RECT_CENTRE[0], RECT_CENTRE[1], 0.20)
state("dip_via", via)
move("dip_out", "dip_via", absolute(via, "closed"))
state("dip_restored", g)
move("dip_via", "dip_restored", {"kind": "restore", "variable": 1})
state("dip_released", g)
move("dip_restored", "dip_released", relative(0, 0, 0, "open"))
state("dip_clear", up(g, LIFT))
move("dip_released", "dip_clear", relative(0, 0, -LIFT, "open"))
state("dip_home", obs)
move("dip_clear", "dip_home", absolute(obs, "open"))
move("dip_home", "observe", relative(0, 0, 0, "open"))  # link (circle gesture)

# Place branch.
g = up(place_obj, GRASP_ABOVE_CENTRE)
state("place_above", up(g, APPROACH))
move("observe", "place_above", object_relative(GRASP_ABOVE_CENTRE + APPROACH, "open"), "place_object")
state("place_at", g)
move("place_above", "place_at", relative(0, 0, APPROACH, "open"))
state("place_closed", g)
move("place_at", "place_closed", relative(0, 0, 0, "closed"))
state("place_lifted", up(g, LIFT))
move("place_closed", "place_lifted", relative(0, 0, -LIFT, "closed"))
check = (CROSS_RIGHTMOST[0], CROSS_RIGHTMOST[1], CROSS_CHECK_Z)
state("cross_check", check)
move("place_lifted", "cross_check", absolute(check, "closed"))
occupant = (CROSS_RIGHTMOST[0], CROSS_RIGHTMOST[1], PLACE_HALF_HEIGHT)
inputs.append({"name": "cross_occupied",
               "conditions": [{"object_class": "place", "region": cone(check, occupant), "reference_yaw": 0.0}]})
nxt = (check[0], check[1] + CROSS_STEP_Y, check[2])
state("cross_next", nxt)
# TCP y is world -y when the gripper points down: one cross to the left is +0.10 in the TCP frame.
move("cross_check", "cross_next", relative(0, -CROSS_STEP_Y, 0, "closed"), "cross_occupied")
move("cross_next", "cross_check", relative(0, 0, 0, "closed"))  # link: loop back
drop = CROSS_CHECK_Z - (PLACE_HALF_HEIGHT + GRASP_ABOVE_CENTRE + PLACE_CLEARANCE)
at = (check[0], check[1], check[2] - drop)
state("cross_at", at)
move("cross_check", "cross_at", relative(0, 0, drop, "closed"), "s0")
state("cross_released", at)
move("cross_at", "cross_released", relative(0, 0, 0, "open"))
state("cross_clear", up(at, LIFT))
move("cross_released", "cross_clear", relative(0, 0, -LIFT, "open"))
state("place_home", obs)
move("cross_clear", "place_home", absolute(obs, "open"))
move("place_home", "observe", relative(0, 0, 0, "open"))  # link (circle gesture)

prog.write(os.path.join(os.path.dirname(os.path.abspath(__file__)), "dip_or_place.json"), "dip_or_place",
           "Reference automaton of the study task: dip red cylinders and put them back at their pickup "
           "pose; place blue cubes on the first free cross from the right. Generated by "
           "make_dip_or_place.py from the planned cell layout.", 1)
