"""The paper's success-rate tables: many simulated trials, in parallel.

A `kind: trials` sweep runs every method x task x direction x demonstration
(complete, unfinished) x randomization seed as one experiment (experiment.py)
and counts successes, as the paper's Tables I (complete) and II
(unfinished): rows methods, columns the four tasks forward and reverse.
Trials run in worker processes (one per core by default); each returns only
its summary, so a sweep's memory stays small.
"""

import csv
import io
import multiprocessing
import sys
import time
from dataclasses import dataclass, field
from typing import Dict, List

from screwlfd_drake.errors import UserError
from screwlfd_drake.trial.scenario import DIRECTIONS, METHODS
from screwlfd_drake.tasks import TASK_NAMES, task_info
from screwlfd_drake.trial.run import run_trial
from screwlfd_drake.trial.scenario import DemonstrationSource, load_experiment, validate
from screwlfd_drake.paths import EXPERIMENTS_DIR

DEMONSTRATIONS = ("complete", "unfinished")


@dataclass
class TrialSweep:
    """Every method runs every cell; a cell is trials_per_cell seeded trials."""

    kind: str = "trials"
    methods: List[str] = field(default_factory=lambda: list(METHODS))
    tasks: List[str] = field(default_factory=lambda: list(TASK_NAMES))
    directions: List[str] = field(default_factory=lambda: list(DIRECTIONS))
    demonstrations: List[str] = field(default_factory=lambda: list(DEMONSTRATIONS))
    # Fraction of the contact phase an unfinished demonstration keeps, per
    # task (default: the task registry's).
    unfinished_fraction: Dict[str, float] = field(default_factory=lambda: {
        name: task_info(name).unfinished_fraction for name in TASK_NAMES})
    trials_per_cell: int = 5
    first_seed: int = 1
    teacher_seed: int = 0
    # Simulated seconds per trial; 0 keeps the duration of the task's own
    # experiment YAML (experiments/TASK_DIRECTION.yaml).
    duration_s: float = 0.0
    # 0: one worker per core.
    workers: int = 0


def check(sweep: TrialSweep, label):
    def bad(name, message):
        raise UserError(f"{label}: {name}: {message}")

    for name, values, known in (("methods", sweep.methods, METHODS), ("tasks", sweep.tasks, TASK_NAMES),
                                ("directions", sweep.directions, DIRECTIONS),
                                ("demonstrations", sweep.demonstrations, DEMONSTRATIONS)):
        if not values:
            bad(name, "must not be empty")
        for i, v in enumerate(values):
            if v not in known:
                bad(f"{name}[{i}]", f"unknown {v!r} (known: {', '.join(known)})")
    if "unfinished" in sweep.demonstrations:
        for task in sweep.tasks:
            f = sweep.unfinished_fraction.get(task)
            if f is None:
                bad("unfinished_fraction", f"no fraction for task {task!r}")
            if not 0.0 < f < 1.0:
                bad(f"unfinished_fraction.{task}", f"must be in (0, 1), got {f}")
    if sweep.trials_per_cell < 1:
        bad("trials_per_cell", "must be at least 1")
    if sweep.duration_s < 0:
        bad("duration_s", "must be positive (or 0: the task's experiment YAML)")
    if sweep.workers < 0:
        bad("workers", "must be >= 0")


def cells(sweep: TrialSweep):
    """Every trial of the sweep as (method, task, direction, demonstration, seed)."""
    return [(m, task, d, demo, seed)
            for m in sweep.methods for demo in sweep.demonstrations for task in sweep.tasks
            for d in sweep.directions
            for seed in range(sweep.first_seed, sweep.first_seed + sweep.trials_per_cell)]


def experiment_for(sweep: TrialSweep, cell):
    """The Experiment of one cell: the task's own experiment YAML (its station
    and controller settings) with the sweep's method, seed and demonstration."""
    method, task, direction, demonstration, seed = cell
    fraction = sweep.unfinished_fraction[task] if demonstration == "unfinished" else 1.0
    e = load_experiment(EXPERIMENTS_DIR / f"{task}_{direction}.yaml")
    e.method, e.randomization_seed = method, seed
    e.demonstration = DemonstrationSource(teacher_seed=sweep.teacher_seed, unfinished=fraction)
    if sweep.duration_s > 0:
        e.simulation.duration_s = e.controller.supervisor.timeout_s = sweep.duration_s
    return validate(e)


def _run_one(job):
    """One trial in a worker: its summary row (never raises; a crash is a row too)."""
    sweep, cell = job
    method, task, direction, demonstration, seed = cell
    fraction = sweep.unfinished_fraction[task] if demonstration == "unfinished" else 1.0
    row = {"method": method, "task": task, "direction": direction,
           "demonstration": demonstration, "seed": seed, "unfinished_fraction": fraction}
    try:
        r = run_trial(experiment_for(sweep, cell))
        row.update(success=r.success, reason=r.reason, duration_s=round(r.duration_s, 3),
                   peak_force_N=round(r.peak_force_N, 2), peak_torque_Nm=round(r.peak_torque_Nm, 3),
                   theta_reached=" ".join(f"{x:.4g}" for x in r.theta_reached),
                   theta_demonstrated=" ".join(f"{x:.4g}" for x in r.theta_demonstrated),
                   wall_time_s=round(r.wall_time_s, 1))
    except Exception as e:  # a trial that crashes is a failed trial with its reason
        row.update(success=False, reason=f"error: {type(e).__name__}: {e}"[:200])
    return row


def run(sweep: TrialSweep):
    """All trials of the sweep, in parallel, with a progress line per trial."""
    jobs = [(sweep, c) for c in cells(sweep)]
    workers = sweep.workers or multiprocessing.cpu_count()
    print(f"trials sweep: {len(jobs)} trials on {workers} worker(s)", file=sys.stderr, flush=True)
    start = time.perf_counter()
    rows = []
    context = multiprocessing.get_context("spawn")  # Drake objects do not survive a fork
    with context.Pool(workers, maxtasksperchild=8) as pool:
        for row in pool.imap_unordered(_run_one, jobs):
            rows.append(row)
            elapsed = time.perf_counter() - start
            eta = elapsed / len(rows) * (len(jobs) - len(rows))
            print(f"  [{len(rows)}/{len(jobs)}] {row['method']} {row['task']} {row['direction']} "
                  f"{row['demonstration']} seed {row['seed']}: "
                  f"{'success' if row['success'] else 'fail'} ({row['reason']}); "
                  f"{elapsed / 60:.1f} min, about {eta / 60:.1f} min to go",
                  file=sys.stderr, flush=True)
    order = {c: i for i, c in enumerate(cells(sweep))}
    rows.sort(key=lambda r: order[(r["method"], r["task"], r["direction"], r["demonstration"],
                                   r["seed"])])
    return rows


def table(rows, sweep: TrialSweep, demonstration):
    """The paper's table (markdown) of one demonstration kind: successes / trials."""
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
            for t in tasks:
                sel = [r for r in rows if (r["method"], r["task"], r["direction"],
                                           r["demonstration"]) == (method, t, d, demonstration)]
                ok = sum(bool(r["success"]) for r in sel)
                cells_.append(f"{ok}/{len(sel)}")
                ok_all, n_all = ok_all + ok, n_all + len(sel)
            totals.append(f"{ok_all}/{n_all}")
        lines.append(f"| {method} | " + " | ".join(cells_) + " | " + " | ".join(totals) + " |")
    return "\n".join(lines)


def report_files(rows, sweep: TrialSweep, command):
    """{file name: (content, binary)} of the sweep's report."""
    md = ["# Success rates", "",
          f"Produced by `{command}`: {len(rows)} simulated trials, "
          f"{sweep.trials_per_cell} per cell (randomization seeds {sweep.first_seed}.."
          f"{sweep.first_seed + sweep.trials_per_cell - 1}), teacher demonstration seed "
          f"{sweep.teacher_seed}.", ""]
    for demonstration in sweep.demonstrations:
        title = "complete" if demonstration == "complete" else (
            "unfinished (contact phase kept: " + ", ".join(
                f"{t} {sweep.unfinished_fraction[t]:.0%}" for t in sweep.tasks) + ")")
        md += [f"## Learned from {title} demonstrations", "", table(rows, sweep, demonstration), ""]
    failures = [r for r in rows if not r["success"]]
    if failures:
        md += ["## Why trials failed", "", "| method | task | direction | demo | seed | reason |",
               "|---|---|---|---|---|---|"]
        md += [f"| {r['method']} | {r['task']} | {r['direction']} | {r['demonstration']} | "
               f"{r['seed']} | {r['reason']} |" for r in failures]
        md.append("")
    buffer = io.StringIO()
    fields = ["method", "task", "direction", "demonstration", "seed", "unfinished_fraction",
              "success", "reason", "duration_s", "peak_force_N", "peak_torque_Nm",
              "theta_reached", "theta_demonstrated", "wall_time_s"]
    writer = csv.DictWriter(buffer, fieldnames=fields, extrasaction="ignore")
    writer.writeheader()
    writer.writerows(rows)
    return {"trials.md": ("\n".join(md), False), "trials.csv": (buffer.getvalue(), False),
            "trials.png": (_plot(rows, sweep), True)}


def _plot(rows, sweep):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    groups = [(d, t) for d in sweep.directions for t in sweep.tasks]
    fig, axes = plt.subplots(1, len(sweep.demonstrations), figsize=(6 * len(sweep.demonstrations), 4),
                             squeeze=False)
    width = 0.8 / len(sweep.methods)
    for ax, demonstration in zip(axes[0], sweep.demonstrations):
        for k, method in enumerate(sweep.methods):
            rates = []
            for d, t in groups:
                sel = [r for r in rows if (r["method"], r["task"], r["direction"],
                                           r["demonstration"]) == (method, t, d, demonstration)]
                rates.append(np.mean([bool(r["success"]) for r in sel]) if sel else 0.0)
            ax.bar(np.arange(len(groups)) + k * width, rates, width, label=method)
        ax.set_xticks(np.arange(len(groups)) + 0.4 - width / 2)
        ax.set_xticklabels([f"{d[:3]}\n{task_info(t).label}" for d, t in groups], fontsize=8)
        ax.set_ylim(0, 1.05)
        ax.set_ylabel("success rate")
        ax.set_title(f"{demonstration} demonstration")
        ax.legend(fontsize=7)
    fig.tight_layout()
    out = io.BytesIO()
    fig.savefig(out, format="png", dpi=110)
    plt.close(fig)
    return out.getvalue()
