"""A trial sweep's report from its rows: trials.md, trials.csv, trials.png.

The tables are the paper's Tables I (complete) and II (unfinished): rows
methods, columns the tasks forward and reverse, each cell successes/trials
over the randomization and teacher seeds. The report is built from whatever
rows exist (`screwlfd evaluate --report-only DIR` at any point): a cell not
yet run counts only the trials done, and the heading says how many are.
A sweep with conditions has the tables once per condition, and
robustness.md / robustness.png (evaluation/robustness_report.py). Where the
paper has the same cell (data/paper_results.yaml: its methods and tasks,
5 trials a cell), the cell shows the paper's count beside ours,
`4/5 (5)`, and the plot marks it.
"""

import csv
import functools
import io

import yaml

from screwlfd_drake.paths import DATA_DIR
from screwlfd_drake.tasks import task_info

CSV_FIELDS = ["condition", "method", "task", "direction", "demonstration", "teacher_seed", "seed",
              "unfinished_fraction", "success", "reason", "duration_s", "peak_force_N",
              "peak_torque_Nm", "peak_torque_xy_Nm", "peak_tz_Nm", "theta_reached",
              "theta_demonstrated", "wall_time_s"]


def _select(rows, method, task, direction, demonstration):
    return [r for r in rows if (r["method"], r["task"], r["direction"], r["demonstration"])
            == (method, task, direction, demonstration)]


@functools.lru_cache(maxsize=1)
def _paper():
    return yaml.safe_load((DATA_DIR / "paper_results.yaml").read_text())


def paper_successes(method, task, direction, demonstration):
    """The paper's successes out of 5 in that cell, or None if it has no such cell."""
    cell = _paper()["success"].get(demonstration, {}).get(method, {}).get(direction, {})
    return cell.get(task)


def table(rows, sweep, demonstration, with_paper=True):
    """The paper's table (markdown) of one demonstration kind: successes /
    trials, and the paper's successes out of 5 in brackets where it has the cell."""
    tasks = sweep.tasks
    head = "| Method | " + " | ".join(
        f"{d[:3].title()} {task_info(t).label}" for d in sweep.directions for t in tasks) + " | " + \
        " | ".join(f"{d.title()} total" for d in sweep.directions) + " |"
    lines = [head, "|" + "---|" * (1 + len(tasks) * len(sweep.directions) + len(sweep.directions))]
    for method in sweep.methods:
        cells_ = []
        totals = []
        for d in sweep.directions:
            ok_all = n_all = 0
            papers = []
            for t in tasks:
                sel = _select(rows, method, t, d, demonstration)
                ok = sum(bool(r["success"]) for r in sel)
                paper = paper_successes(method, t, d, demonstration) if with_paper else None
                papers.append(paper)
                cells_.append(f"{ok}/{len(sel)}" + ("" if paper is None else f" ({paper})"))
                ok_all, n_all = ok_all + ok, n_all + len(sel)
            totals.append(f"{ok_all}/{n_all}" + (
                "" if None in papers else f" ({sum(papers)}/{5 * len(papers)})"))
        lines.append(f"| {method} | " + " | ".join(cells_) + " | " + " | ".join(totals) + " |")
    return "\n".join(lines)


def report_files(rows, sweep, command, total=None, stale=0):
    """{file name: (content, binary)} of the sweep's report; `total`: the
    sweep's number of trials, when the rows may be fewer; `stale`: how many
    of the rows are not at the keys today's code plans."""
    seeds = ", ".join(str(s) for s in sweep.teacher_seeds)
    per_cell = sweep.trials_per_cell * len(sweep.teacher_seeds)
    md = ["# Success rates", "",
          f"Produced by `{command}`: {len(rows)} simulated trials, {per_cell} per cell "
          f"(randomization seeds {sweep.first_seed}.."
          f"{sweep.first_seed + sweep.trials_per_cell - 1} x teacher demonstration seed(s) "
          f"{seeds}).", ""]
    if total is not None and len(rows) < total:
        md += [f"**Partial: {len(rows)} of {total} trials done**; cells count the trials done.",
               ""]
    if stale:
        md += [f"**{stale} of these {len(rows)} trials are not at today's keys** (today's "
               "code asks for another configuration, demonstration or model files); "
               f"`{command}` runs them again.", ""]
    with_paper = not sweep.conditions
    if with_paper:
        md += ["In brackets: the paper's successes out of 5 in the same cell (its Tables I "
               "and II), where it has one.", ""]
    for condition in [c.name for c in sweep.conditions] or [None]:
        sel = rows if condition is None else [r for r in rows if r.get("condition") == condition]
        if condition is not None:
            md += [f"# Condition {condition}", ""]
        for demonstration in sweep.demonstrations:
            title = "complete" if demonstration == "complete" else (
                "unfinished (contact phase kept: " + ", ".join(
                    f"{t} {sweep.unfinished_fraction[t]:.0%}" for t in sweep.tasks) + ")")
            md += [f"## Learned from {title} demonstrations", "",
                   table(sel, sweep, demonstration, with_paper), ""]
    failures = [r for r in rows if not r["success"]]
    if failures:
        md += ["## Why trials failed", "",
               "| method | task | direction | demo | teacher seed | seed | reason |",
               "|---|---|---|---|---|---|---|"]
        md += [f"| {r['method']} | {r['task']} | {r['direction']} | {r['demonstration']} | "
               f"{r.get('teacher_seed', '')} | {r['seed']}"
               + (f" [{r['condition']}]" if r.get("condition") else "")
               + f" | {r['reason']} |" for r in failures]
        md.append("")
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=CSV_FIELDS, extrasaction="ignore")
    writer.writeheader()
    writer.writerows(rows)
    files = {"trials.md": ("\n".join(md), False), "trials.csv": (buffer.getvalue(), False),
             "trials.png": (_plot(rows, sweep), True)}
    if sweep.conditions:
        from screwlfd_drake.evaluation.robustness_report import robustness_files
        files.update(robustness_files(rows, sweep, command))
    return files


def _plot(rows, sweep):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    groups = [(d, t) for d in sweep.directions for t in sweep.tasks]
    fig, axes = plt.subplots(1, len(sweep.demonstrations), figsize=(6 * len(sweep.demonstrations), 4),
                             squeeze=False)
    marked = False
    width = 0.8 / len(sweep.methods)
    for ax, demonstration in zip(axes[0], sweep.demonstrations):
        for k, method in enumerate(sweep.methods):
            rates = []
            for d, t in groups:
                sel = _select(rows, method, t, d, demonstration)
                rates.append(np.mean([bool(r["success"]) for r in sel]) if sel else 0.0)
            x = np.arange(len(groups)) + k * width
            ax.bar(x, rates, width, label=method)
            paper = [paper_successes(method, t, d, demonstration) for d, t in groups]
            shown = [(xi, p / 5.0) for xi, p in zip(x, paper) if p is not None]
            if shown and not sweep.conditions:
                ax.scatter(*zip(*shown), marker="_", s=120, color="black", zorder=3,
                           label=None if marked else "paper")
                marked = True
        ax.set_xticks(np.arange(len(groups)) + 0.4 - width / 2)
        ax.set_xticklabels([f"{d[:3]}\n{task_info(t).label}" for d, t in groups], fontsize=8)
        ax.set_ylim(0, 1.05)
        ax.set_ylabel("success rate")
        ax.set_title(f"{demonstration} demonstration")
    # one legend under the panels, where it hides no bar
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=len(labels), fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    out = io.BytesIO()
    fig.savefig(out, format="png", dpi=110)
    plt.close(fig)
    return out.getvalue()
