"""The report's section for a real study beside the simulated one (make_report.py STUDY_DIR --lab
LAB_DIR): LAB_DIR is what `ersa lab` wrote (participants.csv with `ersa study`'s columns and the
questionnaires' scores). One table of every shared measure, simulated and real side by side
(n, mean, sd, median), the questionnaires' scores of the real participants, a figure of the
PAC-U-style level of both, and the real participants' rows."""
import csv
import html
import os
import statistics

import matplotlib.pyplot as plt

MEASURES = [("pacu_level", "PAC-U-style level"), ("hints", "hints"), ("undos", "UNDO presses"),
            ("teach_time_s", "teaching time [s]"), ("objects_correct", "objects handled correctly")]
FIXED = {"participant", "profile", "condition", "seed", "test_seed", "status", "reason", "pacu_level", "program_quality",
         "hints", "undos", "teach_time_s", "objects_total", "objects_correct", "end_reason", "errors_total", "session"}


def load_lab(lab_dir):
    path = os.path.join(lab_dir, "participants.csv")
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if rows and "pacu_level" not in rows[0]:
        raise ValueError(f"{path}: not a participants.csv of ersa lab (no pacu_level column)")
    return rows


def questionnaire_columns(rows):
    if not rows:
        return []
    return [c for c in rows[0].keys() if c not in FIXED and not c.startswith("errors_") and not c.endswith("_missing")]


def values(rows, col, num):
    return [v for v in (num(r.get(col)) for r in rows if r.get("status") == "ok") if v is not None]


def stats_cells(v, fmt):
    if not v:
        return "<td>0</td><td>–</td><td>–</td><td>–</td>"
    sd = statistics.stdev(v) if len(v) > 1 else None
    return (f"<td>{len(v)}</td><td>{fmt(statistics.mean(v))}</td><td>{fmt(sd) if sd is not None else '–'}</td>"
            f"<td>{fmt(statistics.median(v))}</td>")


def fig_side_by_side(sim_rows, lab_rows, dir_, num, save):
    fig, ax = plt.subplots(figsize=(4.2, 2.6))
    data = [values(sim_rows, "pacu_level", num), values(lab_rows, "pacu_level", num)]
    labels = [f"simulated (n = {len(data[0])})", f"lab (n = {len(data[1])})"]
    for i, d in enumerate(data):
        if len(d) >= 5:
            ax.boxplot([d], positions=[i], widths=0.5, showmeans=True)
        ax.plot([i] * len(d), d, "o", alpha=0.5, color="C0" if i == 0 else "C1")
        if d:
            ax.plot([i], [statistics.mean(d)], "D", color="k")
    ax.set_xticks([0, 1])
    ax.set_xticklabels(labels)
    ax.set_xlim(-0.6, 1.6)
    ax.set_ylim(-0.3, 5.3)
    ax.set_ylabel("PAC-U-style level")
    fig.tight_layout()
    return save(fig, dir_, "lab_vs_simulated")


def section(sim_rows, lab_dir, dir_, num, fmt, save, inline_svg):
    lab_rows = load_lab(lab_dir)
    svg = fig_side_by_side(sim_rows, lab_rows, dir_, num, save)
    out = ["<h2>Real participants beside the simulated ones</h2>",
           f"<p>Real study: <code>{html.escape(os.path.basename(os.path.normpath(lab_dir)))}/participants.csv</code> "
           f"(written by <code>ersa lab</code>; {len(lab_rows)} participants). Hints of real participants are the researcher's "
           "answers in the console, counted into the level as the simulated researcher's are; teaching errors are the "
           "simulator's annotations and stay empty for people.</p>",
           "<table><tr><th rowspan='2'>measure</th><th colspan='4'>simulated</th><th colspan='4'>lab</th></tr>"
           "<tr><th>n</th><th>mean</th><th>sd</th><th>median</th><th>n</th><th>mean</th><th>sd</th><th>median</th></tr>"]
    for col, label in MEASURES:
        out.append(f"<tr class='lab-measure' data-measure='{col}'><td>{html.escape(label)}</td>"
                   f"{stats_cells(values(sim_rows, col, num), fmt)}{stats_cells(values(lab_rows, col, num), fmt)}</tr>")
    out.append("</table>")
    qcols = questionnaire_columns(lab_rows)
    if qcols:
        out.append("<h3>Questionnaires (lab)</h3><table><tr><th>score</th><th>n</th><th>mean</th><th>sd</th><th>median</th></tr>")
        for c in qcols:
            out.append(f"<tr class='lab-questionnaire' data-score='{html.escape(c)}'><td>{html.escape(c)}</td>"
                       f"{stats_cells(values(lab_rows, c, num), fmt)}</tr>")
        out.append("</table>")
    out.append(f"<figure>{inline_svg(svg)}<figcaption>PAC-U-style level, simulated and real "
               "(box for groups of 5 or more; diamond: mean)</figcaption></figure>")
    head = ["participant", "status", "pacu_level", "program_quality", "hints", "teach_time_s", "objects_correct"] + qcols
    out.append("<h3>Lab participants</h3><div class='wide'><table><tr>" + "".join(f"<th>{html.escape(h)}</th>" for h in head) + "</tr>")
    for r in lab_rows:
        out.append("<tr class='lab-row'>" + "".join(f"<td>{html.escape(r.get(h, ''))}</td>" for h in head) + "</tr>")
    out.append("</table></div>")
    return "\n".join(out)
