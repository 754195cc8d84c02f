#!/usr/bin/env python3
"""check_threshold_literals: no numeric literal that decides a threshold remains in the code of the
recognizer, programmer, detector and task checker outside their config declarations.

Every numeric literal in those .cpp files (comments and strings removed) must be one of the
numbers that are not settings: 0, 1, 2 and small counts, 0.5, unit conversions (60, 180, 360,
1000, 255, 256), pi, and numerical guards far below any physical scale (<= 1e-6) or far above
(>= 1e6). The declarations (the .hpp files with describe()) are where thresholds live.
"""
import re
import sys

SRC = sys.argv[1]
FILES = ["sim/ersa/recognizer.cpp", "sim/ersa/programmer.cpp", "sim/ersa/programmer_gestures.cpp", "sim/ersa/loop_roll.cpp",
         "sim/perception/detector.cpp", "study/task_checker.cpp"]
ALLOWED = {0.0, 1.0, 2.0, 3.0, 4.0, 6.0, 8.0, 0.5, 60.0, 180.0, 360.0, 1000.0, 255.0, 256.0,
           16.0, 32.0, 64.0, 128.0}  # the last: buffer sizes and polygon resolution
PI_DIGITS = "3.14159265358979323846"

def strip(text):
    text = re.sub(r"//[^\n]*", "", text)
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    text = re.sub(r'"(\\.|[^"\\])*"', '""', text)
    text = re.sub(r"'(\\.|[^'\\])'", "''", text)
    return text

NUM = re.compile(r"(?<![\w.])(\d+\.\d*(?:[eE][-+]?\d+)?|\.\d+(?:[eE][-+]?\d+)?|\d+[eE][-+]?\d+|\d+)(?:[fFuUlL]*)(?![\w.])")
bad = []
for f in FILES:
    text = strip(open(f"{SRC}/{f}").read())
    for lineno, line in enumerate(text.split("\n"), 1):
        if line.lstrip().startswith("#include"):
            continue
        for m in NUM.finditer(line):
            s = m.group(1)
            if s == PI_DIGITS:
                continue
            v = float(s)
            if v in ALLOWED or v <= 1e-6 or v >= 1e6:
                continue
            bad.append(f"{f}:{lineno}: literal {s}: {line.strip()}")
if bad:
    print("check_threshold_literals: thresholds outside the declarations:\n  " + "\n  ".join(bad))
    sys.exit(1)
print(f"check_threshold_literals: {len(FILES)} files, no threshold literals outside the declarations")
