#!/usr/bin/env python3
"""check_layers.py can fail: a world source that includes the task, or an engine source that
includes the world, is named; the same tree without them passes. Usage: check_layers_planted.py SOURCE_DIR"""
import os
import subprocess
import sys
import tempfile

src = sys.argv[1]
check = os.path.join(os.path.dirname(os.path.abspath(__file__)), "check_layers.py")
with tempfile.TemporaryDirectory() as tmp:
    os.makedirs(f"{tmp}/docs")
    with open(f"{src}/docs/design.md", encoding="utf-8") as f, open(f"{tmp}/docs/design.md", "w", encoding="utf-8") as g:
        g.write(f.read())
    for d in ("sim/world", "sim/ersa", "sim/task"):
        os.makedirs(f"{tmp}/{d}")
    open(f"{tmp}/sim/task/ok.cpp", "w").write('#include "world/world.hpp"\n#include "task/roles.hpp"\n')
    clean = subprocess.run([sys.executable, check, tmp], capture_output=True, text=True)
    assert clean.returncode == 0, clean.stdout
    planted = {"sim/world/bad.cpp": ('#include "task/scenario.hpp"\n', "sim/world/bad.cpp:1: includes task/"),
               "sim/ersa/bad.hpp": ('// engine\n#include "world/world.hpp"\n', "sim/ersa/bad.hpp:2: includes world/")}
    for path, (text, want) in planted.items():
        open(f"{tmp}/{path}", "w").write(text)
        r = subprocess.run([sys.executable, check, tmp], capture_output=True, text=True)
        assert r.returncode != 0 and want in r.stdout, f"{path} not named: {r.stdout}"
        os.remove(f"{tmp}/{path}")
print("check_layers names every planted include and passes the clean tree")
