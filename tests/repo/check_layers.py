#!/usr/bin/env python3
"""The layers of docs/design.md hold: every folder of the layer table includes only the project
folders its "includes" column lists (besides its own). The table is the rule; this reads it, then
every #include "X/..." of the folder's sources. Usage: check_layers.py SOURCE_DIR [DESIGN_MD]
"""
import os
import re
import sys

src = sys.argv[1]
design = sys.argv[2] if len(sys.argv) > 2 else os.path.join(src, "docs", "design.md")
# include prefix of each folder (what `#include "PREFIX/..."` names)
PREFIX = {"sim/ersa/": "ersa", "sim/data/": "data", "sim/config/": "config", "sim/robot/": "robot", "sim/world/": "world",
          "sim/task/": "task", "sim/render/": "render", "sim/perception/": "perception", "sim/cell/": "cell",
          "sim/operator/": "operator", "study/": "study", "study/batch/": "batch", "sim/train/": "train"}
rules = {}
for line in open(design, encoding="utf-8"):
    m = re.match(r"\| `([a-z/]+/)` \(`[a-z_, `]+`\) \| .*? \| ([^|]*) \| [^|]* \|\s*$", line)
    if not m or m.group(1) not in PREFIX:
        continue
    col = m.group(2).strip()
    col = re.sub(r"\s*\([^)]*\)", "", col)  # "render (the pinhole model only)": the folder is what counts
    allowed = set() if col.startswith("nothing") or col == "—" else {w.strip() for w in col.split(",")}
    rules[m.group(1)] = allowed | {PREFIX[m.group(1)]}
problems = []
missing = set(PREFIX) - set(rules)
if missing:
    problems.append(f"{design}: no layer row for {sorted(missing)}")
known = set(PREFIX.values())
for folder, allowed in sorted(rules.items()):
    root = os.path.join(src, folder)
    for dirpath, dirnames, files in os.walk(root):
        if folder == "study/" and os.path.relpath(dirpath, root).split(os.sep)[0] == "batch":
            continue  # study/batch/ is its own row
        for f in files:
            if not f.endswith((".cpp", ".hpp")):
                continue
            path = os.path.join(dirpath, f)
            for n, text in enumerate(open(path, encoding="utf-8"), 1):
                m = re.match(r'\s*#include "([a-z_]+)/', text)
                if m and m.group(1) in known and m.group(1) not in allowed:
                    problems.append(f"{os.path.relpath(path, src)}:{n}: includes {m.group(1)}/ ({folder} may include {', '.join(sorted(allowed))})")
for p in problems:
    print("FAIL:", p)
print(f"layers: {len(rules)} folders checked against docs/design.md; {len(problems)} problems")
sys.exit(1 if problems else 0)
