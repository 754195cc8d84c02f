#!/usr/bin/env python3
"""Validates every shipped program (scenarios/**/*.json with format ersa-program) against
docs/program.schema.json. Exit 0 when all pass; prints each failure with its file and path."""
import glob
import json
import os
import sys

import jsonschema

root = sys.argv[1]
schema = json.load(open(os.path.join(root, "docs", "program.schema.json")))
validator = jsonschema.Draft202012Validator(schema)
files = sorted(glob.glob(os.path.join(root, "scenarios", "**", "*.json"), recursive=True))
checked, failed = 0, 0
for path in files:
    doc = json.load(open(path))
    if not isinstance(doc, dict) or doc.get("format") != "ersa-program":
        continue
    checked += 1
    for err in validator.iter_errors(doc):
        failed += 1
        print(f"{path}: at /{'/'.join(str(p) for p in err.absolute_path)}: {err.message}")
# The schema itself must reject a broken program (so this check can fail).
broken = {"format": "ersa-program", "version": 1, "variables": 1, "initial_state": "a", "states": [{"name": "a"}],
          "transitions": [{"from": "a", "to": "a", "input": "epsilon", "update": {"kind": "save"}}]}
if validator.is_valid(broken):
    print("schema accepts a save without a variable")
    failed += 1
print(f"schema: {checked} program(s) checked, {failed} problem(s)")
sys.exit(1 if failed or checked == 0 else 0)
