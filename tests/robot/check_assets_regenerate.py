#!/usr/bin/env python3
"""Regenerate the assets into a temporary directory and compare byte for byte with the tree."""
import filecmp
import os
import subprocess
import sys
import tempfile

src = sys.argv[1]  # the repository's assets/ directory
with tempfile.TemporaryDirectory() as tmp:
    subprocess.run([sys.executable, os.path.join(src, "generate_assets.py"), tmp], check=True,
                   stdout=subprocess.DEVNULL)
    bad = []
    for root, _, files in os.walk(os.path.join(tmp, "robot")):
        for name in files:
            gen = os.path.join(root, name)
            rel = os.path.relpath(gen, tmp)
            tree = os.path.join(src, rel)
            if not os.path.exists(tree) or not filecmp.cmp(gen, tree, shallow=False):
                bad.append(rel)
    tree_files = set()
    for root, _, files in os.walk(os.path.join(src, "robot")):
        tree_files |= {os.path.relpath(os.path.join(root, n), src) for n in files}
    gen_files = set()
    for root, _, files in os.walk(os.path.join(tmp, "robot")):
        gen_files |= {os.path.relpath(os.path.join(root, n), tmp) for n in files}
    extra = sorted(tree_files - gen_files)
    if bad or extra:
        print("assets differ from generate_assets.py output:", bad, "not generated:", extra)
        print("run: python3 assets/generate_assets.py")
        sys.exit(1)
print("assets up to date")
