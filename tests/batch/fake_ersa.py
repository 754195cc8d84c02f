#!/usr/bin/python3
"""A stand-in participant for unit tests of the batch runner (ERSA_STUDY_EXE=this file).

Implements just enough of `ersa teach`, `ersa program` and `ersa run` to exercise the runner:
outputs are deterministic functions of the seed. FAKE_ERSA_SLEEP (seconds) slows each stage;
FAKE_ERSA_SPIN=1 makes the teach stage use the CPU without end (to meet its CPU limit);
FAKE_ERSA_COUNT_DIR, when set, gets one file per stage started (to count what was done twice).
FAKE_ERSA_KILL_AT=STAGE:K (with FAKE_ERSA_KILL_ONCE=FILE) is a fault: the first stage STAGE
(teach, program or run) that starts while FILE does not exist creates FILE, writes half of its
K-th output file (1-based) and kills itself with SIGKILL, as a participant killed while writing.
"""
import json
import os
import re
import signal
import sys
import time

_writes = 0


def claim_once(path):
    """True for exactly one of the participants running at once: creating the marker is atomic
    (O_EXCL), where an exists-then-create check let two parallel stages both inject the fault."""
    try:
        os.close(os.open(path, os.O_CREAT | os.O_EXCL | os.O_WRONLY))
        return True
    except FileExistsError:
        return False


def write_out(path, text):
    """Writes one output file; the place where FAKE_ERSA_KILL_AT kills the process."""
    global _writes
    _writes += 1
    kill_at = os.environ.get("FAKE_ERSA_KILL_AT", "")
    once = os.environ.get("FAKE_ERSA_KILL_ONCE")
    if kill_at and once and kill_at == f"{sys.argv[1]}:{_writes}" and claim_once(once):
        with open(path, "w") as f:
            f.write(text[: len(text) // 2])
            f.flush()
            os.fsync(f.fileno())
            os.kill(os.getpid(), signal.SIGKILL)
    with open(path, "w") as f:
        f.write(text)


def arg(name, default=None):
    a = sys.argv
    return a[a.index(name) + 1] if name in a else default


def main():
    cmd = sys.argv[1]
    out = arg("--out")
    os.makedirs(out, exist_ok=True)
    count_dir = os.environ.get("FAKE_ERSA_COUNT_DIR")
    seed = int(arg("--seed", "0"))
    if count_dir:
        os.makedirs(count_dir, exist_ok=True)
        with open(os.path.join(count_dir, f"{cmd}-{os.getpid()}-{time.time_ns()}"), "w") as f:
            f.write(" ".join(sys.argv[1:]))
    time.sleep(float(os.environ.get("FAKE_ERSA_SLEEP", "0")))
    while cmd == "teach" and os.environ.get("FAKE_ERSA_SPIN") == "1":
        pass
    if cmd in ("teach", "program"):
        profile = arg("--profile", "replay")
        if cmd == "program":
            seed = sum(open(sys.argv[2], "rb").read()) % 1000
        hints = seed % 4 if profile != "expert" else 0
        # A design condition that switches the restore-before-save warning off costs a hint.
        sets = [sys.argv[i + 1] for i, a in enumerate(sys.argv[:-1]) if a == "--set"]
        if any(s.endswith("warn_restore_before_save=false") for s in sets):
            hints += 1
        errors = {"forgot_save": seed % 2, "wrong_link": (seed // 2) % 2}
        # A varied profile with a question rate (ersa calibrate's points): hints and forgotten
        # saves follow the profile, so a calibration has something to fit.
        if profile.endswith(".yaml") and os.path.isfile(profile):
            text = open(profile).read()
            ask = re.search(r"ask_probability:\s*([-0-9.eE+]+)", text)
            forgot = re.search(r"forgot_save:\s*([-0-9.eE+]+)", text)
            if ask:
                hints = int(float(ask.group(1)) * 20 + (seed % 100) / 100.0)
                errors = {"forgot_save": int(((seed // 3) % 1000) / 1000.0 < float(forgot.group(1))) if forgot else 0,
                          "wrong_link": int((seed // 11) % 10 == 0)}
        teach = {"teach_time_s": 100.0 + (seed % 97) + 0.25, "hints": hints, "undos": seed % 3,
                 "errors": errors,
                 "hints_by_kind": {"next_action": hints} if hints else {}, "repairs": seed % 2,
                 "outcome": "completed"}
        write_out(os.path.join(out, "teach.json"), json.dumps(teach))
        write_out(os.path.join(out, "program.json"), json.dumps({"seed": seed, "good": seed % 5 != 0}))
        write_out(os.path.join(out, "program.dot"), "digraph p { q0 -> q1; }\n")
        return 0
    if cmd == "run":
        prog = json.load(open(arg("--program")))
        total = 6
        correct = total if prog["good"] else 3
        objects = [{"arrival": i, "class": "dip" if i % 2 == 0 else "place",
                    "outcome": "correct" if (prog["good"] or i % 2 == 0) else "wrong_target"} for i in range(total)]
        # Every dip object is correct, so a bad program is "partial"; the runner recomputes the
        # level from the study's rubric, hints and self-corrections.
        res = {"format": "ersa-run-result", "version": 1, "objects_total": total, "objects_correct": correct,
               "end_reason": "idle", "objects": objects,
               "pacu": {"level": 0, "program": "correct" if prog["good"] else "partial", "note": "fake ersa"}}
        write_out(os.path.join(out, "result.json"), json.dumps(res))
        return 0
    print("fake ersa: unknown command", cmd, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main())
