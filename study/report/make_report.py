#!/usr/bin/python3
"""Report of an `ersa study` directory: figures (PNG and SVG) and a self-contained report.html.

Usage: /usr/bin/python3 study/report/make_report.py STUDY_DIR [--no-diagrams] [--lab LAB_DIR]

Reads STUDY_DIR/participants.csv, summary.json, study.json and study.yaml (written by
`ersa study`), writes STUDY_DIR/figures/{pacu_levels,profiles}.{png,svg}, STUDY_DIR/diagrams/
pNNNN.svg (the program diagrams, when Graphviz `dot` is installed; where the scored run failed is
drawn orange) and STUDY_DIR/report.html (with --lab, a real study's participants.csv written by
`ersa lab` side by side with the simulated one, study/report/lab_section.py) (fits 1280 px, wide tables scroll; a failed program's
cause beside its level; groups under 5 shown without a box). Needs Debian's python3 with
matplotlib, numpy and yaml (python3-matplotlib, python3-numpy, python3-yaml); the figures' look
follows the paper's Fig. 3 (one panel per measure, box plots with the mean marked).
"""
import csv
import html
import io
import json
import re
import os
import shutil
import subprocess
import sys

import matplotlib
import yaml

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
import numpy as np  # noqa: E402

MIN_BOX = 5  # fewer participants than this in a group: no box plot, no interval said to mean much
PAPER_PACU_MEAN = 2.43  # Sauer & Henrich (RAAD 2021), n = 7
RUBRIC_NOTE_DEFAULT = ("project's own assumption: MINERIC's exact PAC-U levels are not public")

# Deterministic SVG output: fixed hash salt for element ids, no date in the metadata.
plt.rcParams["svg.hashsalt"] = "ersa-study"
plt.rcParams["font.size"] = 9
plt.rcParams["svg.fonttype"] = "none"  # text stays text: smaller, searchable report
METADATA_SVG = {"Date": None}
METADATA_PNG = {"Software": None}


def num(s):
    if s is None or s == "":
        return None
    try:
        return float(s)
    except ValueError:
        return None


def load(dir_):
    with open(os.path.join(dir_, "participants.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    with open(os.path.join(dir_, "summary.json")) as f:
        summary = json.load(f)
    meta = {}
    if os.path.exists(os.path.join(dir_, "study.json")):
        with open(os.path.join(dir_, "study.json")) as f:
            meta = json.load(f)
    return rows, summary, meta


def profiles_of(rows, dir_=None):
    """Profiles in the study file's population order (expert, typical, novice as written), then
    any others (e.g. replay) sorted."""
    seen = []
    for r in rows:
        if r["profile"] not in seen:
            seen.append(r["profile"])
    doc = study_file(dir_)
    population = doc.get("population") if isinstance(doc.get("population"), dict) else {}
    listed = population.get("profiles") or doc.get("profiles") or []
    order = [str(p.get("name")) for p in listed if isinstance(p, dict)]
    return [p for p in order if p in seen] + sorted(p for p in seen if p not in order)


def study_file(dir_):
    """The resolved study file (study.yaml, read with a YAML library); {} when absent or unreadable."""
    path = os.path.join(dir_, "study.yaml") if dir_ else None
    if not path or not os.path.exists(path):
        return {}
    try:
        with open(path) as f:
            doc = yaml.safe_load(f)
    except yaml.YAMLError:
        return {}
    return doc if isinstance(doc, dict) else {}


def is_paper_task(dir_):
    """The paper's figures (PAC-U mean 2.43, n = 7) are for its dip-or-place task: a study of another
    task (another scenario name) is not compared with them."""
    scenario = str(study_file(dir_).get("scenario", ""))
    if not scenario:
        return True
    path = scenario if os.path.isabs(scenario) else os.path.join(dir_, scenario)
    try:
        with open(path) as f:
            doc = yaml.safe_load(f) or {}
        return (doc.get("name") if isinstance(doc, dict) else None) in (None, "dip_or_place")
    except (OSError, yaml.YAMLError):
        return os.path.basename(scenario) == "dip_or_place.yaml"


def without_machine_paths(text, dir_):
    """The study file as shown in the report: absolute paths of this machine shortened to what
    follows the checkout (scenarios/..., tests/...) or to the file name, so a report can be shared."""
    def short(m):
        path = m.group(0)
        for anchor in ("/scenarios/", "/tests/", "/assets/", "/share/ersa/"):
            i = path.rfind(anchor)
            if i >= 0:
                return path[i + 1:] if anchor != "/share/ersa/" else path[i + len(anchor):]
        return os.path.basename(path)
    return re.sub(r"(?<![\w.])/(?:[\w.+-]+/)+[\w.+-]+", short, text)


def save(fig, dir_, name):
    os.makedirs(os.path.join(dir_, "figures"), exist_ok=True)
    base = os.path.join(dir_, "figures", name)
    fig.savefig(base + ".png", dpi=150, metadata=METADATA_PNG)
    fig.savefig(base + ".svg", metadata=METADATA_SVG)
    plt.close(fig)
    return base + ".svg"


def fig_levels(rows, profiles, dir_, summary):
    fig, ax = plt.subplots(figsize=(5.0, 3.2), layout="constrained")
    levels = np.arange(6)
    bottom = np.zeros(6)
    colours = plt.cm.tab10.colors
    for i, p in enumerate(profiles):
        counts = np.zeros(6)
        for r in rows:
            v = num(r["pacu_level"])
            if r["profile"] == p and r["status"] == "ok" and v is not None:
                counts[int(v)] += 1
        ax.bar(levels, counts, bottom=bottom, color=colours[i % 10], label=p, edgecolor="black", linewidth=0.5)
        bottom += counts
    failed = sum(1 for r in rows if r["status"] != "ok")
    mean = summary.get("pacu_mean")
    if mean is not None:
        ax.axvline(mean, color="black", linestyle="-", linewidth=1.2, label=f"simulated mean {mean:.2f}")
    if is_paper_task(dir_):
        ax.axvline(PAPER_PACU_MEAN, color="grey", linestyle="--", linewidth=1.2,
                   label=f"paper mean {PAPER_PACU_MEAN} (n = 7)")
    ax.set_xticks(levels)
    ax.set_xlabel("PAC-U-style level (project's own rubric)")
    ax.set_ylabel("participants")
    title = f"PAC-U-style level, n = {len(rows) - failed}"
    if failed:
        title += f" ({failed} failed, not shown)"
    ax.set_title(title)
    ax.set_ylim(0, max(1.0, bottom.max()) * 1.45)  # headroom for the legend
    ax.yaxis.set_major_locator(matplotlib.ticker.MaxNLocator(integer=True))
    ax.legend(fontsize=7, frameon=False, loc="upper left", ncol=2)
    return save(fig, dir_, "pacu_levels")


def fig_profiles(rows, profiles, dir_):
    measures = [
        ("pacu_level", "PAC-U-style level\n(higher is better)", lambda r: num(r["pacu_level"]), (-0.3, 5.3)),
        ("teach_time_s", "teaching time [s]", lambda r: num(r["teach_time_s"]), None),
        ("hints", "hints", lambda r: num(r["hints"]), None),
        ("success", "task success [%]\n(objects correct)",
         lambda r: (100.0 * num(r["objects_correct"]) / num(r["objects_total"])
                    if num(r["objects_total"]) else None), (-5, 105)),
    ]
    fig, axes = plt.subplots(1, len(measures), figsize=(2.1 * len(measures) + 0.6, 3.4), layout="constrained")
    rng = np.random.default_rng(7)  # jitter of the points only
    for ax, (key, label, get, ylim) in zip(axes, measures):
        data = []
        for p in profiles:
            vals = [get(r) for r in rows if r["profile"] == p and r["status"] == "ok"]
            data.append([v for v in vals if v is not None])
        positions = np.arange(1, len(profiles) + 1)
        # A box needs a few participants: smaller groups show their dots (and the mean) only.
        nonempty = [d if len(d) >= MIN_BOX else [np.nan] for d in data]
        for x, d in zip(positions, data):
            if 0 < len(d) < MIN_BOX:
                ax.scatter([x], [float(np.mean(d))], marker="D", s=25, facecolor="white", edgecolor="black", zorder=4)
        ax.boxplot(nonempty, positions=positions, widths=0.55, showmeans=True, medianprops={"color": "black"},
                   meanprops={"marker": "D", "markerfacecolor": "white", "markeredgecolor": "black",
                              "markersize": 5},
                   flierprops={"marker": ""})
        for x, d in zip(positions, data):
            if d:
                ax.scatter(x + rng.uniform(-0.12, 0.12, len(d)), d, s=10, color="tab:blue", alpha=0.6, zorder=3)
        if key == "pacu_level" and is_paper_task(dir_):
            ax.axhline(PAPER_PACU_MEAN, color="grey", linestyle="--", linewidth=1)
            ax.text(0.5, PAPER_PACU_MEAN + 0.08, "paper", color="grey", fontsize=7)
        ax.set_xticks(positions)
        labels = []
        for p in profiles:
            nf = sum(1 for r in rows if r["profile"] == p and r["status"] != "ok")
            n_ok = sum(1 for r in rows if r["profile"] == p and r["status"] == "ok")
            tick = f"{p}\n({nf} failed)" if nf else p
            labels.append(tick + (f"\nn = {n_ok}: no box" if n_ok < MIN_BOX else ""))
        ax.set_xticklabels(labels, rotation=30 if len(profiles) > 3 else 0, fontsize=8)
        top = max((max(d) for d in data if d), default=1.0)
        if key in ("teach_time_s", "hints"):  # counts and durations: from 0, as in the paper's panels
            ylim = (-0.05 * max(top, 1.0) if key == "hints" else 0, max(top, 1.0) * 1.15 + (0.5 if key == "hints" else 0))
        ax.set_title(label, fontsize=9)
        if ylim:
            ax.set_ylim(*ylim)
        if key in ("pacu_level", "hints"):
            ax.yaxis.set_major_locator(matplotlib.ticker.MaxNLocator(integer=True))
        ax.grid(axis="y", linewidth=0.3)
    fig.suptitle("Per profile (box: quartiles, line: median, diamond: mean, dots: participants)", fontsize=9)
    return save(fig, dir_, "profiles")


def inline_svg(path):
    with open(path) as f:
        text = f.read()
    start = text.find("<svg")
    return text[start:] if start >= 0 else text


# The diagrams' edge colours (sim/ersa/dot.cpp, after the paper's Fig. 2) and the failure mark.
LEGEND = [("#2e9e3e", "absolute move"), ("#2b5fd9", "relative move"), ("#d62728", "move relative to the object"),
          ("#17becf", "save"), ("#c41fc4", "restore"), ("black", "gripper / no update")]
FAIL_COLOUR = "#ff7f0e"


def run_failure(dir_, p):
    """What went wrong in participant p's scored run: (cause text, the failing transition as (index,
    from, to) or None, the state a failed run stopped in or None); (None, None, None) for a run that
    handled every object."""
    base = os.path.join(dir_, "participants", f"p{p:04d}", "run")
    try:
        with open(os.path.join(base, "result.json")) as f:
            res = json.load(f)
    except (OSError, ValueError):
        return None, None, None
    end, total, correct = res.get("end_reason", ""), res.get("objects_total", 0), res.get("objects_correct", 0)
    if correct == total and end in ("final", "idle"):
        return None, None, None
    parts = []
    if end not in ("final", "idle"):
        parts.append(f"{end}: {res.get('end_message', '')}".strip(": "))
    wrong = {}
    for o in res.get("objects", []):
        if o.get("outcome") != "correct":
            key = f"{o.get('class', '?')} {o.get('outcome', '?')}"
            wrong[key] = wrong.get(key, 0) + 1
    if wrong:
        parts.append(f"{correct}/{total} correct; " + ", ".join(f"{k} ×{n}" if n > 1 else k for k, n in wrong.items()))
    transition, state = None, None
    try:
        with open(os.path.join(base, "trace.jsonl")) as f:
            steps = [json.loads(line) for line in f if line.strip()]
    except (OSError, ValueError):
        steps = []
    fired = [s for s in steps if "transition" in s]
    failed = [s for s in fired if s.get("outcome") not in (None, "reached")]
    # A program error names its transition: "transition #10 (dip_via --epsilon/restore--> dip_restored): ..."
    named = re.match(r"transition #(\d+) \((\S+) --.*?--> (\S+)\)", res.get("end_message", ""))
    if failed:
        transition = (failed[-1]["transition"], failed[-1].get("from"), failed[-1].get("to"))
    elif named:
        transition = (int(named.group(1)), named.group(2), named.group(3))
    else:
        state = fired[-1]["to"] if fired else None  # where the run stopped
    return "; ".join(parts), transition, state


def marked_dot(text, transition, state):
    """program.dot with the failing transition ((index, from, to): the edge between those states,
    the index choosing among parallel ones) or the state the run ended in drawn thick orange."""
    node_of = dict((m.group(2), m.group(1)) for m in re.finditer(r'^\s*(\w+) \[label="([^"]*)"', text, re.M))
    lines = text.splitlines()
    edges = []  # (line number, transition ordinal, from node, to node)
    for i, line in enumerate(lines):
        m = re.match(r"^\s*(\w+) -> (\w+) \[", line)
        if m and m.group(1) != "__start":
            edges.append((i, len(edges), m.group(1), m.group(2)))
    mark = None
    if transition is not None:
        index, frm, to = transition
        pair = [e for e in edges if e[2] == node_of.get(frm) and e[3] == node_of.get(to)]
        mark = next((e[0] for e in pair if e[1] == index), pair[0][0] if pair else None)
    if mark is not None:
        lines[mark] = lines[mark].replace("];", f', color="{FAIL_COLOUR}", fontcolor="{FAIL_COLOUR}", penwidth=3.5];')
    elif state is not None and state in node_of:
        for i, line in enumerate(lines):
            if re.match(rf"^\s*{re.escape(node_of[state])} \[", line):
                lines[i] = line.replace("];", f', color="{FAIL_COLOUR}", penwidth=3.5];')
    return "\n".join(lines) + "\n"


def make_diagrams(dir_, rows):
    """program.dot -> diagrams/pNNNN.svg when Graphviz is there, the failing transition (or the
    state a failed run stopped in) marked; returns {participant: relpath}."""
    dot = shutil.which("dot")
    out = {}
    for r in rows:
        p = int(r["participant"])
        src = os.path.join(dir_, "participants", f"p{p:04d}", "teach", "program.dot")
        if not os.path.exists(src):
            continue
        rel = f"participants/p{p:04d}/teach/program.dot"
        if dot:
            os.makedirs(os.path.join(dir_, "diagrams"), exist_ok=True)
            dst = os.path.join(dir_, "diagrams", f"p{p:04d}.svg")
            _, transition, state = run_failure(dir_, p)
            with open(src) as f:
                text = marked_dot(f.read(), transition, state)
            # Drawn again only when what is drawn changed (a rerun of the report on a large study).
            dot_copy = os.path.join(dir_, "diagrams", f"p{p:04d}.dot")
            same = False
            if os.path.exists(dst) and os.path.exists(dot_copy):
                with open(dot_copy) as f:
                    same = f.read() == text
            if not same:
                res = subprocess.run([dot, "-Tsvg", "-o", dst], input=text.encode(), capture_output=True, timeout=60)
                if res.returncode == 0:
                    with open(dot_copy, "w") as f:
                        f.write(text)
            if os.path.exists(dst) and os.path.exists(dot_copy):
                rel = f"diagrams/p{p:04d}.svg"
        out[p] = rel
    return out


def legend_html():
    items = "".join(f'<span class="key"><span style="background:{c}"></span>{html.escape(t)}</span>' for c, t in LEGEND)
    return (f'<p class="legend">Program diagrams: {items}<span class="key"><span style="background:{FAIL_COLOUR};'
            f'height:5px"></span>where the scored run failed (the transition, or the state it stopped in)</span></p>')


def keyframe_links(dir_, p):
    """Links to the keyframes of teaching and of the test run (directories or first/last image)."""
    links = []
    for stage in ("teach", "run"):
        base = os.path.join(dir_, "participants", f"p{p:04d}", stage)
        for sub in ("keyframes", "frames"):
            d = os.path.join(base, sub)
            if os.path.isdir(d):
                imgs = sorted(f for f in os.listdir(d) if f.lower().endswith(".png"))
                rel = f"participants/p{p:04d}/{stage}/{sub}/"
                links.append(f'<a href="{html.escape(rel)}">{stage} keyframes ({len(imgs)})</a>')
                break
    return " · ".join(links) if links else "—"


def replay_commands(dir_, p):
    """`ersa replay` commands (run from the study folder) for the participant's recorded session
    and run (`ersa study --motion HZ` records them); the replay is a page the command serves."""
    cmds = []
    # What `ersa replay` needs (a crashed stage leaves a partial folder: no command for it).
    needs = {"teach": ("motion.jsonl", "program.json", "scenario.yaml", "feedback.jsonl"),
             "run": ("motion.jsonl", "program.json", "scenario.yaml", "trace.jsonl")}
    for stage in ("teach", "run"):
        rel = f"participants/p{p:04d}/{stage}"
        if all(os.path.exists(os.path.join(dir_, rel, f)) for f in needs[stage]):
            cmds.append(f'<code title="run in the study folder; open the URL it prints">ersa replay {html.escape(rel)}</code>')
    return "<br>".join(cmds) if cmds else "—"


def replay_note(dir_, rows):
    any_motion = any(replay_commands(dir_, int(r["participant"])) != "—" for r in rows)
    if any_motion:
        return ("A participant's session or scored run is watched in the training page with a time slider: run the "
                "<em>replay</em> column's command in the study folder and open the URL it prints.")
    return "No replays: the study was run without <code>--motion HZ</code> (e.g. <code>ersa study FILE --motion 10</code> records them)."


def fmt(v, digits=2):
    if v is None:
        return "—"
    if isinstance(v, float):
        return f"{v:.{digits}f}"
    return str(v)


def stat_cell(d, digits=2, median=False):
    if not d or d.get("n", 0) == 0:
        return "—"
    if median:
        return f"{fmt(d['median'], digits)} [{fmt(d['q1'], digits)}, {fmt(d['q3'], digits)}]"
    s = fmt(d["mean"], digits)
    if d.get("sd") is not None:
        s += f" ± {fmt(d['sd'], digits)}"
    if d["n"] < 2:
        s += f"<br><small>n = {d['n']}: no interval</small>"
    elif d.get("ci"):
        s += f"<br><small>CI {fmt(d['ci'][0], digits)} – {fmt(d['ci'][1], digits)}"
        s += f" (n = {d['n']}: rough)</small>" if d["n"] < MIN_BOX else "</small>"
    return s


def profile_table(summary):
    out = ["<table><tr><th>profile</th><th>n</th><th>failed</th><th>PAC-U-style level<br>mean ± sd</th>"
           "<th>level histogram<br>0 1 2 3 4 5</th><th>teaching time [s]<br>median [q1, q3]</th>"
           "<th>hints<br>mean ± sd</th><th>undos<br>mean ± sd</th><th>task success<br>mean ± sd</th>"
           "<th>teaching errors (total per type)</th></tr>"]
    groups = list(summary.get("profiles", {}).items()) + [("all", summary.get("overall", {}))]
    for name, a in groups:
        errs = ", ".join(f"{html.escape(k)}: {int(v['total'])}" for k, v in a.get("errors", {}).items()) or "—"
        hist = " ".join(str(c) for c in a.get("pacu_level_histogram", []))
        cls = ' class="total"' if name == "all" else ""
        out.append(
            f"<tr{cls}><td>{html.escape(name)}</td><td>{a.get('participants', 0)}</td><td>{a.get('failed', 0)}</td>"
            f"<td>{stat_cell(a.get('pacu_level'))}</td><td><code>{hist}</code></td>"
            f"<td>{stat_cell(a.get('teach_time_s'), 1, median=True)}</td><td>{stat_cell(a.get('hints'))}</td>"
            f"<td>{stat_cell(a.get('undos'))}</td><td>{stat_cell(a.get('task_success'))}</td><td>{errs}</td></tr>")
    out.append("</table>")
    return "\n".join(out)


def group_table(groups, label):
    out = [f"<table><tr><th>{label}</th><th>n</th><th>failed</th><th>PAC-U-style level<br>mean ± sd</th>"
           "<th>level histogram<br>0 1 2 3 4 5</th><th>correct programs</th><th>teaching time [s]<br>median [q1, q3]</th>"
           "<th>hints<br>mean ± sd</th><th>hints by kind</th><th>repairs<br>mean</th><th>outcomes</th>"
           "<th>teaching errors (total per type)</th></tr>"]
    for name, a in groups:
        errs = ", ".join(f"{html.escape(k)}: {int(v['total'])}" for k, v in a.get("errors", {}).items()) or "—"
        kinds = ", ".join(f"{html.escape(k)}: {v}" for k, v in a.get("hints_by_kind", {}).items()) or "—"
        outs = ", ".join(f"{html.escape(k)}: {v}" for k, v in a.get("outcomes", {}).items()) or "—"
        hist = " ".join(str(c) for c in a.get("pacu_level_histogram", []))
        rep = a.get("repairs")
        out.append(
            f"<tr><td>{html.escape(name)}</td><td>{a.get('participants', 0)}</td><td>{a.get('failed', 0)}</td>"
            f"<td>{stat_cell(a.get('pacu_level'))}</td><td><code>{hist}</code></td><td>{a.get('correct_programs', 0)}</td>"
            f"<td>{stat_cell(a.get('teach_time_s'), 1, median=True)}</td><td>{stat_cell(a.get('hints'))}</td>"
            f"<td>{kinds}</td><td>{fmt(rep.get('mean')) if rep and rep.get('n') else '—'}</td><td>{outs}</td><td>{errs}</td></tr>")
    out.append("</table>")
    return "\n".join(out)


def scipy_check(rows, c):
    """The same two tests recomputed with SciPy (when installed), shown beside the summary's."""
    try:
        import numpy as np
        from scipy import stats
    except ImportError:
        return "SciPy not installed (python3-scipy)"
    def lv(cond):
        return np.array([int(r["pacu_level"]) for r in rows if r.get("condition") == cond and r["status"] == "ok"
                         and r["pacu_level"] != ""], dtype=float)
    a, b = lv(c["a"]), lv(c["b"])
    if len(a) == 0 or len(b) == 0:
        return "—"
    if np.all(np.concatenate([a, b]) == a[0]):
        mw = 1.0
    else:
        mw = stats.mannwhitneyu(a, b, method="asymptotic").pvalue
    exact = c.get("permutation", "").startswith("exact")
    perm = stats.permutation_test(
        (a, b), lambda x, y, axis: np.abs(np.mean(x, axis=axis) - np.mean(y, axis=axis)),
        permutation_type="independent", alternative="greater", vectorized=True,
        n_resamples=np.inf if exact else 20000, random_state=1).pvalue
    return f"permutation p {perm:.4f}{' (exact)' if exact else ''}, Mann-Whitney p {mw:.4f}"


def design_section(summary, rows):
    comps = summary.get("comparisons")
    if not comps:
        return ""
    groups = [(c, summary["conditions"][c]) for c in summary.get("condition_order", [])]
    paired = any("paired" in c for c in comps)
    design = ("<p>Paired: participants <i>p</i> with the same ⌊(<i>p</i> − 1) / <i>k</i>⌋ are one simulated person "
              "(same seed, profile draws and test), taught once in each of the <i>k</i> conditions; the comparison "
              "per person is below the between-groups one.</p>" if paired else
              "<p>Between groups: participant <i>p</i> is in condition (<i>p</i> − 1) mod <i>k</i> of the study file.</p>")
    out = ["<h2>Design experiment</h2>", design,
           group_table(groups, "condition"),
           "<table><tr><th>a vs b</th><th>n<sub>a</sub>, n<sub>b</sub></th><th>mean level a − b</th><th>95 % CI</th>"
           "<th>permutation p</th><th>Mann-Whitney p</th><th>SciPy (same data)</th></tr>"]
    for c in comps:
        ci = c.get("ci") or [None, None]
        out.append(f"<tr><td>{html.escape(c['a'])} vs {html.escape(c['b'])}</td><td>{c.get('n_a')}, {c.get('n_b')}</td>"
                   f"<td>{fmt(c.get('difference'))}</td><td>{fmt(ci[0])} – {fmt(ci[1])}</td>"
                   f"<td>{fmt(c.get('p_permutation'), 4)}<br><small>{html.escape(c.get('permutation', ''))}</small></td>"
                   f"<td>{fmt(c.get('p_mann_whitney'), 4)}</td><td>{html.escape(scipy_check(rows, c))}</td></tr>")
    out.append("</table>")
    out.append("<h3>Power of a real study</h3><p>Probability that a real study with <i>n</i> participants per group, "
               "drawn from the simulated groups, detects the difference (two-sided Mann-Whitney U, α 0.05).</p>")
    ns = [p["n_per_group"] for p in comps[0].get("power", [])]
    out.append("<table><tr><th>a vs b</th>" + "".join(f"<th>n = {n}</th>" for n in ns) + "</tr>")
    for c in comps:
        out.append(f"<tr><td>{html.escape(c['a'])} vs {html.escape(c['b'])}</td>"
                   + "".join(f"<td>{fmt(p['power'])}</td>" for p in c.get("power", [])) + "</tr>")
    out.append("</table>")
    if paired:
        out.append("<h3>Per person (paired)</h3><table><tr><th>a vs b</th><th>persons</th><th>mean of a − b</th>"
                   "<th>95 % CI</th><th>higher / same / lower in a</th><th>sign-flip p</th><th>Wilcoxon p</th>"
                   + "".join(f"<th>power, {p['participants']} within-subject</th>" for p in comps[0]["paired"].get("power", []))
                   + "</tr>")
        for c in comps:
            pr = c.get("paired")
            if not pr:
                continue
            ci = pr.get("ci") or [None, None]
            out.append(f"<tr><td>{html.escape(c['a'])} vs {html.escape(c['b'])}</td><td>{pr.get('persons')}</td>"
                       f"<td>{fmt(pr.get('mean_difference'))}</td><td>{fmt(ci[0])} – {fmt(ci[1])}</td>"
                       f"<td>{pr.get('higher_in_a', '—')} / {pr.get('same', '—')} / {pr.get('lower_in_a', '—')}</td>"
                       f"<td>{fmt(pr.get('p_sign_flip'), 4)}</td><td>{fmt(pr.get('p_wilcoxon'), 4)}</td>"
                       + "".join(f"<td>{fmt(p['power'])}</td>" for p in pr.get("power", [])) + "</tr>")
        out.append("</table>")
    out.append(f"<p><small>{html.escape(summary.get('comparison_method', ''))}</small></p>")
    return "\n".join(out)


def participant_table(dir_, rows, diagrams):
    err_cols = [c for c in (rows[0].keys() if rows else []) if c.startswith("errors_") and c != "errors_total"]
    head = ("<tr><th>#</th><th>profile</th><th>seed</th><th>status</th><th>level</th><th>hints</th><th>undos</th>"
            "<th>teach time [s]</th><th>objects</th><th>end</th>"
            + "".join(f"<th>{html.escape(c[7:])}</th>" for c in err_cols)
            + "<th>program diagram</th><th>keyframes</th><th>replay</th><th>files</th></tr>")
    out = ['<div class="wide"><table>', head]
    for r in rows:
        p = int(r["participant"])
        status = html.escape(r["status"])
        if r["status"] != "ok":
            status = f'<span class="bad" title="{html.escape(r["reason"])}">failed</span><br><small>{html.escape(r["reason"])}</small>'
        objects = f"{r['objects_correct']}/{r['objects_total']}" if r["objects_total"] else "—"
        diag = f'<a href="{html.escape(diagrams[p])}">program</a>' if p in diagrams else "—"
        cause = run_failure(dir_, p)[0] if r["status"] == "ok" else None
        level = r["pacu_level"] or "—"
        if cause:
            level += '<br><small class="cause">' + html.escape(cause) + "</small>"
        out.append(
            f"<tr><td>{p}</td><td>{html.escape(r['profile'])}</td><td>{r['seed']}</td><td>{status}</td>"
            f"<td>{level}</td><td>{r['hints'] or '—'}</td><td>{r['undos'] or '—'}</td>"
            f"<td>{fmt(num(r['teach_time_s']), 1)}</td><td>{objects}</td><td>{html.escape(r['end_reason']) or '—'}</td>"
            + "".join(f"<td>{r[c] or '—'}</td>" for c in err_cols)
            + f"<td>{diag}</td><td>{keyframe_links(dir_, p)}</td><td class=\"cmd\">{replay_commands(dir_, p)}</td>"
            f'<td><a href="participants/p{p:04d}/">directory</a></td></tr>')
    out.append("</table></div>")
    return "\n".join(out)


CSS = """
body{font-family:sans-serif;margin:1em 2em;max-width:1240px;color:#222}
.wide{overflow-x:auto;max-width:100%} .wide table{margin:0.5em 0}
td.cmd{text-align:left;white-space:nowrap}
small.cause{color:#a33;display:inline-block;max-width:22em;text-align:left}
.legend .key{display:inline-block;margin-right:1.2em;white-space:nowrap}
.legend .key span{display:inline-block;width:1.6em;height:3px;vertical-align:middle;margin-right:0.35em}
table{border-collapse:collapse;margin:1em 0;font-size:90%}
th,td{border:1px solid #bbb;padding:3px 7px;text-align:right;vertical-align:top}
th{background:#eee} td:nth-child(2){text-align:left}
tr.total td{font-weight:bold;background:#f6f6f6}
.bad{color:#b00;font-weight:bold} .note{background:#fff8dc;border:1px solid #e0c060;padding:0.6em 1em}
figure{display:inline-block;margin:0.5em 1em 0.5em 0} figure svg{max-width:100%;height:auto}
code{font-size:95%}
"""


def main(argv):
    if len(argv) < 2 or argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(argv) >= 2 else 2
    dir_ = argv[1]
    rows, summary, meta = load(dir_)
    profiles = profiles_of(rows, dir_)
    svg_levels = fig_levels(rows, profiles, dir_, summary)
    svg_profiles = fig_profiles(rows, profiles, dir_)
    diagrams = {} if "--no-diagrams" in argv else make_diagrams(dir_, rows)
    lab_html = ""
    if "--lab" in argv:
        i = argv.index("--lab")
        if i + 1 >= len(argv):
            print("make_report.py: --lab needs the directory ersa lab wrote", file=sys.stderr)
            return 2
        sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
        import lab_section
        try:
            lab_html = lab_section.section(rows, argv[i + 1], dir_, num, fmt, save, inline_svg)
        except (OSError, ValueError) as e:
            print(f"make_report.py: --lab: {e}", file=sys.stderr)
            return 2
    version = ""
    if os.path.exists(os.path.join(dir_, "version.txt")):
        with open(os.path.join(dir_, "version.txt")) as f:
            version = f.read().strip()
    study_yaml = ""
    if os.path.exists(os.path.join(dir_, "study.yaml")):
        with open(os.path.join(dir_, "study.yaml")) as f:
            study_yaml = without_machine_paths(f.read(), dir_)
    rubric_note = summary.get("rubric_note") or RUBRIC_NOTE_DEFAULT
    ci = summary.get("pacu_ci")
    headline = (f"PAC-U-style level mean <b>{fmt(summary.get('pacu_mean'))}</b>"
                + (f" (sd {fmt(summary.get('pacu_sd'))}, 95 % CI {fmt(ci[0])} – {fmt(ci[1])})" if ci else "")
                + f" over {summary.get('completed', 0)} completed participants"
                + (f"; <span class='bad'>{summary.get('failed')} failed</span>" if summary.get("failed") else "")
                + (f". The paper's seven participants: {PAPER_PACU_MEAN}." if is_paper_task(dir_) else
                   ". (The paper's figures are for its dip-or-place task, not this one.)"))
    name = html.escape(summary.get("study") or meta.get("name", "study"))
    doc = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>ERSA study {name}</title><style>{CSS}</style></head>
<body>
<h1>ERSA simulated study: {name}</h1>
<p>{summary.get('participants', 0)} participants · base seed {meta.get('base_seed', '?')} ·
fingerprint <code>{html.escape(str(meta.get('fingerprint', '?')))}</code> · {html.escape(version)}
{' · replayed sessions from <code>' + html.escape(meta['replay']) + '</code>' if meta.get('replay') else ''}</p>
<p>{headline}</p>
<p class="note"><b>Scoring rubric — the project's own assumption.</b>
{html.escape(rubric_note if "own assumption" not in rubric_note else rubric_note.split(":", 1)[-1].strip())}.
Levels: 5 correct program (all test objects handled) without hints, 4 with one hint, 3 with two or three,
2 with four or more, 1 partially correct (at least one object type handled), 0 no working program
(default rubric, docs/scoring.md; a study may name its own rubric file).
Confidence intervals: {html.escape(summary.get('ci_method', ''))}.</p>
<h2>Figures</h2>
<figure>{inline_svg(svg_levels)}<figcaption>Distribution of the PAC-U-style level
(<a href="figures/pacu_levels.png">PNG</a>, <a href="figures/pacu_levels.svg">SVG</a>)</figcaption></figure>
<figure>{inline_svg(svg_profiles)}<figcaption>Per profile, in the manner of the paper's Fig. 3
(<a href="figures/profiles.png">PNG</a>, <a href="figures/profiles.svg">SVG</a>)</figcaption></figure>
<h2>Per profile</h2>
{profile_table(summary)}
{design_section(summary, rows)}
{lab_html}
<h2>Participants</h2>
<p>Rows as in <a href="participants.csv">participants.csv</a>; summary in <a href="summary.json">summary.json</a>.
Program diagrams and keyframes link into the study directory (keep it together with this file).
{replay_note(dir_, rows)}</p>
{legend_html() if diagrams else ""}
{participant_table(dir_, rows, diagrams)}
<h2>Study file (resolved)</h2>
<pre>{html.escape(study_yaml)}</pre>
</body></html>
"""
    tmp = os.path.join(dir_, "report.html.tmp")
    with open(tmp, "w") as f:
        f.write(doc)
    os.replace(tmp, os.path.join(dir_, "report.html"))
    print(os.path.join(dir_, "report.html"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
