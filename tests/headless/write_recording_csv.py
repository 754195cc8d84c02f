#!/usr/bin/env python3
"""Independent writer of a 'real robot' recording for the ersa convert test: reads the joint
angles of a session log and writes them the way a lab's logger might: its own column names in
its own order, degrees, epoch milliseconds, an irregular rate (~333 Hz with jitter), and a
separate button file.
    write_recording_csv.py SESSION.jsonl JOINTS.csv BUTTONS.csv
"""
import csv
import json
import math
import random
import sys

src, out_joints, out_buttons = sys.argv[1:4]
samples, buttons = [], []
for line in open(src):
    r = json.loads(line)
    if r.get("type") == "sample":
        samples.append((r["t"], r["q"]))
    elif r.get("type") == "button":
        buttons.append((r["t"], r["button"]))
rng = random.Random(7)
epoch_ms = 1765900000000.0
order = [3, 0, 6, 1, 5, 2, 4]  # the logger's own column order
with open(out_joints, "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["stamp_ms"] + [f"A{j + 1}" for j in order] + ["note"])
    next_t = 0.0
    for t, q in samples:
        if t + 1e-12 < next_t:
            continue
        stamp = epoch_ms + 1000.0 * t
        w.writerow([f"{stamp:.3f}"] + [f"{math.degrees(q[j]):.6f}" for j in order] + ["ok"])
        next_t = t + 0.003 + rng.uniform(-0.0005, 0.0005)
with open(out_buttons, "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["t", "button"])
    for t, b in buttons:
        w.writerow([f"{epoch_ms + 1000.0 * t:.3f}", b.lower()])
