#!/usr/bin/env python3
"""compare_study_rows.py A/participants.csv B/participants.csv [--time-tolerance S]

Row by row comparison of two runs of the same study (same participants and seeds) made with
different settings, e.g. the reference stepping and the speed settings (docs/performance.md):
every outcome column must be equal; teaching time may differ by --time-tolerance seconds
(default 30: the stepping moves a pause by a few ms, and a participant waits for arrivals in
steps of 0.25 s). Prints one line per participant and a summary; exit 0 when every row matches.
"""
import csv
import sys

EXACT = ["participant", "profile", "condition", "seed", "test_seed", "status", "pacu_level", "program_quality",
         "hints", "undos", "objects_total", "objects_correct", "end_reason", "errors_total"]


def rows(path):
    with open(path, newline="") as f:
        return {r["participant"]: r for r in csv.DictReader(f)}


def main(argv):
    args = [a for a in argv[1:] if not a.startswith("--")]
    tol = 30.0
    if "--time-tolerance" in argv:
        tol = float(argv[argv.index("--time-tolerance") + 1])
        args = [a for a in args if a != argv[argv.index("--time-tolerance") + 1]]
    if len(args) != 2:
        print(__doc__.strip().splitlines()[0], file=sys.stderr)
        return 2
    a, b = rows(args[0]), rows(args[1])
    both = sorted(set(a) & set(b), key=int)
    same = 0
    worst_dt = 0.0
    for p in both:
        ra, rb = a[p], b[p]
        cols = EXACT + sorted(k for k in ra if k.startswith("errors_") and k != "errors_total")
        diff = [f"{c}: {ra.get(c)} vs {rb.get(c)}" for c in cols if ra.get(c) != rb.get(c)]
        dt = abs(float(ra["teach_time_s"] or 0) - float(rb["teach_time_s"] or 0))
        worst_dt = max(worst_dt, dt)
        if dt > tol:
            diff.append(f"teach_time_s: {ra['teach_time_s']} vs {rb['teach_time_s']}")
        same += not diff
        print(f"p{int(p):04d} {ra['profile']:8s} level {ra['pacu_level']} / {rb['pacu_level']}: " +
              ("same" if not diff else "DIFFERENT: " + "; ".join(diff)))
    print(f"{same}/{len(both)} participants the same (teaching time within {tol:g} s; largest difference {worst_dt:.1f} s); "
          f"{len(a)} and {len(b)} rows")
    return 0 if same == len(both) and both else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
