#!/usr/bin/python3
"""Checks a study's design-experiment statistics (summary.json "conditions" and "comparisons")
against SciPy, recomputed from participants.csv: the exact permutation test
(scipy.stats.permutation_test, every split), the Mann-Whitney U test
(scipy.stats.mannwhitneyu, asymptotic), the percentile-bootstrap interval of the difference
(scipy.stats.bootstrap; a different random stream, so within a tolerance) and the per-condition
level histograms. Exit 1 with the mismatches. Usage: check_design_stats.py STUDY_DIR"""
import csv
import json
import math
import os
import sys

import numpy as np
from scipy import stats

d = sys.argv[1]
rows = list(csv.DictReader(open(os.path.join(d, "participants.csv"))))
s = json.load(open(os.path.join(d, "summary.json")))
errors = []


def check(cond, msg):
    if not cond:
        errors.append(msg)


def levels(cond):
    return np.array([int(r["pacu_level"]) for r in rows
                     if r["condition"] == cond and r["status"] == "ok" and r["pacu_level"] != ""], dtype=float)


for cond in s.get("condition_order", []):
    hist = [0] * 6
    for v in levels(cond):
        hist[int(v)] += 1
    check(s["conditions"][cond]["pacu_level_histogram"] == hist, f"{cond}: histogram")

for c in s.get("comparisons", []):
    a, b = levels(c["a"]), levels(c["b"])
    name = f'{c["a"]} vs {c["b"]}'
    check(math.isclose(c["difference"], a.mean() - b.mean(), abs_tol=1e-12), f"{name}: difference")

    def stat(x, y, axis):
        return np.abs(np.mean(x, axis=axis) - np.mean(y, axis=axis))

    if c["permutation"].startswith("exact"):
        perm = stats.permutation_test((a, b), stat, permutation_type="independent", alternative="greater",
                                      n_resamples=np.inf, vectorized=True)
        check(math.isclose(c["p_permutation"], perm.pvalue, abs_tol=1e-12),
              f"{name}: p_permutation {c['p_permutation']} != scipy {perm.pvalue}")
    else:
        perm = stats.permutation_test((a, b), stat, permutation_type="independent", alternative="greater",
                                      n_resamples=20000, vectorized=True, random_state=1)
        check(abs(c["p_permutation"] - perm.pvalue) < 0.02, f"{name}: p_permutation {c['p_permutation']} vs {perm.pvalue}")
    if np.all(np.concatenate([a, b]) == a[0]):
        check(c["p_mann_whitney"] == 1.0, f"{name}: all tied, p_mann_whitney must be 1")
    else:
        mw = stats.mannwhitneyu(a, b, method="asymptotic")
        check(math.isclose(c["p_mann_whitney"], mw.pvalue, rel_tol=1e-9, abs_tol=1e-12),
              f"{name}: p_mann_whitney {c['p_mann_whitney']} != scipy {mw.pvalue}")
    boot = stats.bootstrap((a, b), lambda x, y, axis: np.mean(x, axis=axis) - np.mean(y, axis=axis),
                           method="percentile", n_resamples=20000, vectorized=True, random_state=1)
    lo, hi = c["ci"]
    tol = 0.05 * max(1.0, (a.std() + b.std()))
    check(abs(lo - boot.confidence_interval.low) <= tol and abs(hi - boot.confidence_interval.high) <= tol,
          f"{name}: ci {c['ci']} vs scipy [{boot.confidence_interval.low}, {boot.confidence_interval.high}]")
    check(all(0.0 <= p["power"] <= 1.0 for p in c["power"]), f"{name}: power out of [0, 1]")
    if "paired" in c:  # design: paired: participants with the same (p - 1) // n are one person
        n = len(s["condition_order"])
        by = {}
        for r in rows:
            if r["status"] == "ok" and r["pacu_level"] != "":
                by.setdefault((int(r["participant"]) - 1) // n, {})[r["condition"]] = int(r["pacu_level"])
        dd = np.array([v[c["a"]] - v[c["b"]] for _, v in sorted(by.items()) if c["a"] in v and c["b"] in v], dtype=float)
        pr = c["paired"]
        check(pr["persons"] == len(dd), f"{name}: paired persons {pr['persons']} != {len(dd)}")
        check(math.isclose(pr["mean_difference"], dd.mean(), abs_tol=1e-12), f"{name}: paired mean_difference")
        if np.any(dd != 0):
            w = stats.wilcoxon(dd, zero_method="wilcox", correction=False, method="approx")
            check(math.isclose(pr["p_wilcoxon"], w.pvalue, rel_tol=1e-9, abs_tol=1e-12),
                  f"{name}: p_wilcoxon {pr['p_wilcoxon']} != scipy {w.pvalue}")
        else:
            check(pr["p_wilcoxon"] == 1.0, f"{name}: every difference 0, p_wilcoxon must be 1")
        if pr["sign_flip"].startswith("exact"):
            sf = stats.permutation_test((dd,), lambda x, axis: np.abs(np.mean(x, axis=axis)), permutation_type="samples",
                                        alternative="greater", n_resamples=np.inf, vectorized=True)
            check(math.isclose(pr["p_sign_flip"], sf.pvalue, abs_tol=1e-12), f"{name}: p_sign_flip {pr['p_sign_flip']} != scipy {sf.pvalue}")
        check(pr["higher_in_a"] + pr["lower_in_a"] + pr["same"] == len(dd), f"{name}: paired counts")

if errors:
    print("check_design_stats:", "; ".join(errors), file=sys.stderr)
    sys.exit(1)
print(f"check_design_stats: {len(s.get('comparisons', []))} comparison(s) agree with SciPy {stats.__name__}")
