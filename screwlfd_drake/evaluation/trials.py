"""The paper's success-rate tables: many simulated trials, resumable, on any backend.

A `kind: trials` sweep runs every [condition x] method x task x direction x
demonstration (complete, unfinished) x teacher seed x randomization seed as
one experiment (the task's experiments/TASK_DIRECTION.yaml with the cell's
changes) and counts successes, as the paper's Tables I (complete) and II
(unfinished). Conditions (evaluation/conditions.py) override the station
and scale the fixture error; without them a cell's condition is None.

`run(sweep, out_dir, backend)`:
1. reads out_dir/trials.jsonl (trial_rows.py) and skips every trial whose
   key is there (crashed ones too, unless retry_errors);
2. records the teacher demonstrations the remaining trials need that are
   neither bundled nor cached (teacher/cache.py), on the backend; a failed
   one makes its trials error rows;
3. runs the remaining trials on the backend (backends.py), appending each
   row as it finishes, with a progress bar (done/total, successes, ETA);
4. returns the latest row of every cell done, in the sweep's order.
Each worker returns only its row, so a sweep's memory stays small.
"""

import copy
import dataclasses
import socket
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List, Optional

from screwlfd_drake.errors import UserError
from screwlfd_drake.evaluation import conditions as conditions_
from screwlfd_drake.evaluation import trial_rows
from screwlfd_drake.evaluation.conditions import Condition
from screwlfd_drake.evaluation.trial_rows import RowWriter, is_error, trial_key
from screwlfd_drake.paths import EXPERIMENTS_DIR
from screwlfd_drake.tasks import ALL_TASK_NAMES, TASK_NAMES, demonstrated_task, task_info
from screwlfd_drake.teacher import cache
from screwlfd_drake.trial.scenario import (DIRECTIONS, METHODS, DemonstrationSource,
                                           load_experiment, validate)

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
    # Teacher demonstrations to learn from: every cell runs each of them.
    # Bundled seeds (0-4) are read from data/, others recorded by the
    # simulated teacher once and cached (teacher/cache.py).
    teacher_seeds: List[int] = field(default_factory=lambda: [0])
    # Simulated seconds per trial; 0 keeps the duration of the task's own
    # experiment YAML (experiments/TASK_DIRECTION.yaml).
    duration_s: float = 0.0
    # 0: one worker per core.
    workers: int = 0
    # Read by load_sweep from the YAML's `conditions:` (evaluation/conditions.py).
    conditions: List[Condition] = field(default_factory=list, metadata={"yaml": False})


def check(sweep: TrialSweep, label):
    def bad(name, message):
        raise UserError(f"{label}: {name}: {message}")

    for name, values, known in (("methods", sweep.methods, METHODS), ("tasks", sweep.tasks, ALL_TASK_NAMES),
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
    if not sweep.teacher_seeds:
        bad("teacher_seeds", "must not be empty")
    for i, seed in enumerate(sweep.teacher_seeds):
        if seed < 0:
            bad(f"teacher_seeds[{i}]", f"must be >= 0, got {seed}")
        if seed in sweep.teacher_seeds[:i]:
            bad(f"teacher_seeds[{i}]", f"{seed} is listed twice")
    if sweep.trials_per_cell < 1:
        bad("trials_per_cell", "must be at least 1")
    if sweep.duration_s < 0:
        bad("duration_s", "must be positive (or 0: the task's experiment YAML)")
    if sweep.workers < 0:
        bad("workers", "must be >= 0")


def cells(sweep: TrialSweep):
    """Every trial of the sweep as (method, task, direction, demonstration,
    teacher seed, randomization seed, condition name or None)."""
    names = [c.name for c in sweep.conditions] or [None]
    return [(m, task, d, demo, teacher, seed, condition)
            for condition in names for m in sweep.methods for demo in sweep.demonstrations for task in sweep.tasks
            for d in sweep.directions for teacher in sweep.teacher_seeds
            for seed in range(sweep.first_seed, sweep.first_seed + sweep.trials_per_cell)]


_BASE = {}


def _task_experiment(task, direction):
    path = EXPERIMENTS_DIR / f"{task}_{direction}.yaml"
    stamp = path.stat().st_mtime_ns
    if _BASE.get(path, (None,))[0] != stamp:
        _BASE[path] = (stamp, load_experiment(path))
    return _BASE[path][1]


def experiment_for(sweep: TrialSweep, cell):
    """The Experiment of one cell: the task's own experiment YAML (its station
    and controller settings) with the sweep's method, seed and demonstration."""
    method, task, direction, demonstration, teacher, seed, condition = cell
    fraction = sweep.unfinished_fraction[task] if demonstration == "unfinished" else 1.0
    e = copy.deepcopy(_task_experiment(task, direction))
    if condition is not None:
        conditions_.apply(e, next(c for c in sweep.conditions if c.name == condition), seed)
    e.method, e.randomization_seed = method, seed
    e.demonstration = DemonstrationSource(teacher_seed=teacher, unfinished=fraction)
    if sweep.duration_s > 0:
        e.simulation.duration_s = e.controller.supervisor.timeout_s = sweep.duration_s
    return validate(e)


def experiment_dict(e):
    d = dataclasses.asdict(e)
    d.pop("base_dir", None)
    return d


@dataclass
class Job:
    """One trial as sent to a worker."""
    sweep: TrialSweep
    cell: tuple
    key: str
    demonstration_id: str
    # A teacher recording that is not bundled: (version, npz bytes), so a
    # worker on another machine learns from the same demonstration.
    recording: Optional[tuple] = None


def base_row(job: Job):
    task, demonstration, condition = job.cell[1], job.cell[3], job.cell[6]
    fraction = job.sweep.unfinished_fraction[task] if demonstration == "unfinished" else 1.0
    row = dict(zip(trial_rows.CELL_FIELDS, job.cell))
    if condition is None:
        del row["condition"]   # rows of a sweep without conditions stay as they were
    row.update(unfinished_fraction=fraction, key=job.key,
               demonstration_id=job.demonstration_id)
    return row


def error_row(job: Job, reason):
    row = base_row(job)
    row.update(success=False, reason=f"error: {reason}"[:300],
               experiment=experiment_dict(experiment_for(job.sweep, job.cell)),
               host=socket.gethostname(), finished_at=_now())
    return row


def _now():
    return time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())


def run_one(job: Job):
    """One trial in a worker: its row (never raises; a crash is a row too)."""
    from screwlfd_drake.trial.run import run_trial

    row = base_row(job)
    try:
        e = experiment_for(job.sweep, job.cell)
        row["experiment"] = experiment_dict(e)
        if job.recording is not None:
            version, data = job.recording
            path = cache.materialize(*_teacher(job.cell), version, data)
            e.demonstration.file = str(path)
        r = run_trial(e)
        row.update(success=r.success, reason=r.reason, duration_s=round(r.duration_s, 3),
                   peak_force_N=round(r.peak_force_N, 2), peak_torque_Nm=round(r.peak_torque_Nm, 3),
                   **peak_torques(r.log["wrench_E"]),
                   ft_tare=[round(float(x), 5) for x in r.log.get("ft_tare", [])],
                   theta_reached=" ".join(f"{x:.4g}" for x in r.theta_reached),
                   theta_demonstrated=" ".join(f"{x:.4g}" for x in r.theta_demonstrated),
                   wall_time_s=round(r.wall_time_s, 1))
        if r.close_offsets:   # the regrasping tasks': how far each close was off
            row.update(close_offset_max_mm=round(max(o[0] for o in r.close_offsets), 3),
                       close_offset_max_deg=round(max(o[1] for o in r.close_offsets), 2))
    except Exception as e:  # a trial that crashes is a failed trial with its reason
        row.update(success=False, reason=f"error: {type(e).__name__}: {e}"[:300])
    row.update(host=socket.gethostname(), finished_at=_now())
    return row


def peak_torques(wrench_E):
    """The peaks of the two torques the safety limits bound: perpendicular
    to the tool's z axis (torque_limit_Nm) and about it (tz_limit_Nm)."""
    import numpy as np
    if len(wrench_E) == 0:
        return {"peak_torque_xy_Nm": 0.0, "peak_tz_Nm": 0.0}
    return {"peak_torque_xy_Nm": round(float(np.max(np.linalg.norm(wrench_E[:, :2], axis=1))), 3),
            "peak_tz_Nm": round(float(np.max(np.abs(wrench_E[:, 2]))), 3)}


def record_one(task_seed):
    """A teacher recording in a worker: its npz bytes (TeacherFailed if its check fails)."""
    task, seed = task_seed
    return cache.teacher_demonstration_path(task, seed, quiet=True).read_bytes()


def _teacher(cell):
    """(task, seed) of the teacher demonstration a cell learns from."""
    return demonstrated_task(cell[1]), cell[4]


def plan(sweep: TrialSweep, rows, retry_errors=False):
    """(jobs of every cell, the ones still to run)."""
    done = {r["key"] for r in rows if not (retry_errors and is_error(r))}
    ids = {}
    jobs = []
    for cell in cells(sweep):
        teacher = _teacher(cell)
        if teacher not in ids:
            ids[teacher] = cache.demonstration_id(*teacher)
        e = experiment_for(sweep, cell)
        key = trial_key(conditions_.key_dict(experiment_dict(e)), ids[teacher], cell[6])
        jobs.append(Job(sweep, cell, key, ids[teacher]))
    return jobs, [j for j in jobs if j.key not in done]


def plan_text(sweep: TrialSweep, rows, retry_errors=False):
    """What running the sweep over `rows` would do, without running it: how
    many trials are done at today's keys, which remain per method, task and
    direction, and the robot time their cells' older rows simulated."""
    jobs, todo = plan(sweep, rows, retry_errors)
    planned = {j.key for j in jobs}
    latest = trial_rows.latest_by_cell(rows)
    lines = [f"{len(jobs)} trials planned, {len(jobs) - len(todo)} already done at today's keys, "
             f"{len(todo)} to run"]
    groups = {}
    for j in todo:
        groups.setdefault(j.cell[:3], []).append(j)
    for (method, task, direction), group in groups.items():
        old = [latest[j.cell] for j in group if j.cell in latest]
        robot = sum(float(r.get("duration_s") or 0.0) for r in old)
        lines.append(f"  {method} {task} {direction}: {len(group)}"
                     + (f" ({len(old)} replace older rows, which simulated {robot / 60:.1f} min)"
                        if old else ""))
    stale = sum(r["key"] not in planned for r in rows)
    if stale:
        lines.append(f"{stale} row(s) of trials.jsonl are at keys this sweep no longer plans "
                     "(today's code asks for another configuration, demonstration or model "
                     "files); the report shows a cell's latest row until its trial runs again")
    return "\n".join(lines)


def _recordings(todo, backend, writer, say):
    """Attach each job's teacher recording; jobs whose recording failed become
    error rows. Returns the jobs left to run."""
    need = sorted({_teacher(j.cell) for j in todo if not cache.is_bundled(*_teacher(j.cell))})
    data, failed = {}, {}
    missing = [ts for ts in need if not cache.cached_path(*ts).is_file()]
    if missing:
        say(f"recording {len(missing)} teacher demonstration(s) that are neither bundled nor "
            f"cached: {', '.join(f'{t} seed {s}' for t, s in missing)}")
        for index, ok, value in backend.map(record_one, missing):
            task, seed = missing[index]
            if ok:
                cache.materialize(task, seed, cache.teacher_version(task), value)
                say(f"  recorded {task} seed {seed} into {cache.cached_path(task, seed)}")
            else:
                failed[(task, seed)] = value
                say(f"  {task} teacher seed {seed}: {value}")
    for ts in need:
        if ts not in failed:
            data[ts] = (cache.teacher_version(ts[0]), cache.cached_path(*ts).read_bytes())
    left = []
    for j in todo:
        ts = _teacher(j.cell)
        if ts in failed:
            writer.append(error_row(j, f"teacher demonstration failed: {failed[ts]}"))
        else:
            left.append(dataclasses.replace(j, recording=data.get(ts)))
    return left


def run(sweep: TrialSweep, out_dir, backend, retry_errors=False):
    """Run what is not yet in out_dir/trials.jsonl (see the module docstring)."""
    try:
        return _run(sweep, out_dir, backend, retry_errors)
    finally:
        backend.close()


def _run(sweep, out_dir, backend, retry_errors):
    from tqdm import tqdm

    path = Path(out_dir) / trial_rows.FILE_NAME
    rows = trial_rows.read_rows(path)
    jobs, todo = plan(sweep, rows, retry_errors)
    total = len(jobs)

    def say(text):
        tqdm.write(text, file=sys.stderr)

    say(f"trials sweep: {total} trials, {total - len(todo)} already in {path}, "
        f"{len(todo)} to run on {backend.describe()}")
    with RowWriter(path) as writer:
        todo = _recordings(todo, backend, writer, say)
        by_key = {r["key"]: r for r in trial_rows.read_rows(path)}
        waiting = {j.key for j in todo}
        successes = sum(bool(by_key[j.key]["success"]) for j in jobs
                        if j.key not in waiting and j.key in by_key)
        bar = tqdm(total=total, initial=total - len(todo), unit="trial", file=sys.stderr,
                   dynamic_ncols=True, smoothing=0.1,
                   # into a log file, a bar line a minute rather than ten a second
                   mininterval=0.1 if sys.stderr.isatty() else 60.0)
        bar.set_postfix_str(f"{successes} succeeded")
        try:
            for index, ok, row in backend.map(run_one, todo):
                row = row if ok else error_row(todo[index], value_reason(row))
                writer.append(row)
                successes += bool(row["success"])
                bar.update(1)
                bar.set_postfix_str(f"{successes} succeeded")
                say(f"  {row['method']} {row['task']} {row['direction']} {row['demonstration']} "
                    f"teacher {row['teacher_seed']} seed {row['seed']}"
                    + (f" [{row['condition']}]" if row.get("condition") else "") + ": "
                    f"{'success' if row['success'] else 'fail'} ({row['reason']})")
        except KeyboardInterrupt:
            bar.close()
            done = len(rows_of(sweep, path))
            print(f"interrupted: {done} of {total} trials are in {path}; run the same command "
                  "again to finish, or `screwlfd evaluate --report-only "
                  f"{Path(out_dir)}` for the tables so far", file=sys.stderr)
            raise
        bar.close()
    errors = sum(is_error(r) for r in rows_of(sweep, path))
    if errors:
        say(f"{errors} trial(s) crashed (reason 'error: ...'); rerun with --retry-errors to "
            "run them again")
    return rows_of(sweep, path)


def value_reason(value):
    return value if isinstance(value, str) else repr(value)


def rows_of(sweep: TrialSweep, path):
    """The latest row of every cell of the sweep that is in trials.jsonl, in cell order."""
    latest = trial_rows.latest_by_cell(trial_rows.read_rows(path))
    return [latest[c] for c in cells(sweep) if c in latest]
