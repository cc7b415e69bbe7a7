"""Sweep files: what `screwlfd evaluate SWEEP.yaml` runs, by the YAML's `kind`.

Each kind is a dataclass schema (loaded with `config_io.load_yaml_config`,
so a bad field fails with one line naming it), a check and a runner,
registered in `SWEEP_KINDS`:

- `segmentation`: methods x demonstrations (fields methods, tasks, seeds);
  files segmentation.md (the paper-style table), segmentation.csv (one row
  per method x demonstration), segmentation.png (boundary F1 at 0.2 s per
  method per task).
- `segmentation_hyperparameters`: the segmentation baselines' candidate
  values on synthetic demonstrations and the choice (field baselines,
  synthetic_seeds, sensitivity); file hyperparameters.md.
- `trials`: methods x tasks x directions x complete/unfinished x teacher
  seeds x randomization seeds of simulated trials (evaluation/trials.py),
  optionally under `conditions:` (evaluation/conditions.py);
  files trials.jsonl (every finished trial, appended as it finishes: a rerun
  resumes), sweep.yaml (the sweep, for --report-only), trials.md (the
  paper's success tables), trials.csv (one row per trial), trials.png.

A runner `run(sweep, out_dir, command, options)` returns {file name:
(content, binary)}; the command writes them. options: backend (a
backends.py backend), retry_errors.
"""

import dataclasses
import io
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import List

import yaml

from screwlfd_drake.baselines.methods import METHODS
from screwlfd_drake.config_io import load_typed, load_yaml_config
from screwlfd_drake.demonstrations.atomic_write import atomic_write
from screwlfd_drake.errors import UserError
from screwlfd_drake.evaluation import segmentation as ev
from screwlfd_drake.evaluation import trial_report, trial_rows
from screwlfd_drake.evaluation.conditions import parse_conditions
from screwlfd_drake.evaluation import trials as trial_sweep
from screwlfd_drake.evaluation.trials import TrialSweep
from screwlfd_drake.evaluation.trials import check as check_trial_sweep
from screwlfd_drake.tasks import TASK_NAMES


@dataclass
class SegmentationSweep:
    """Every method segments every demonstration {task}_{seed}."""

    kind: str = "segmentation"
    methods: List[str] = field(default_factory=lambda: ["ours", "hgs", "kts", "awe"])
    tasks: List[str] = field(default_factory=lambda: list(TASK_NAMES))
    seeds: List[int] = field(default_factory=lambda: [0, 1, 2, 3, 4])


def _check_list(label, name, values, known=None):
    if not values:
        raise UserError(f"{label}: {name}: must not be empty")
    for i, v in enumerate(values):
        if known is not None and v not in known:
            raise UserError(f"{label}: {name}[{i}]: unknown {name[:-1]} {v!r} "
                            f"(known: {', '.join(known)})")
        if v in values[:i]:
            raise UserError(f"{label}: {name}[{i}]: {v!r} is listed twice")


def check_segmentation_sweep(sweep, label):
    """UserError naming the field if the sweep asks for what does not exist."""

    _check_list(label, "methods", sweep.methods, list(METHODS))
    _check_list(label, "tasks", sweep.tasks, list(TASK_NAMES) + [ev.SYNTHETIC])
    _check_list(label, "seeds", sweep.seeds)
    for i, seed in enumerate(sweep.seeds):
        if seed < 0:
            raise UserError(f"{label}: seeds[{i}]: must be >= 0, got {seed}")


def run_segmentation_sweep(sweep, out_dir, command, options=None):
    """Score every method on every demonstration; returns {file name: (bytes, binary)}."""
    total = len(sweep.methods) * len(sweep.tasks) * len(sweep.seeds)
    n_demos = len(sweep.tasks) * len(sweep.seeds)
    print(f"segmentation sweep: {len(sweep.methods)} method(s) x {n_demos} demonstration(s) "
          f"= {total} segmentations", file=sys.stderr, flush=True)

    def progress(done, n, s):
        print(f"[{done:>{len(str(n))}}/{n}] {s.method:<5} {s.task}_{s.seed:<3} "
              f"segments {s.num_predicted}/{s.num_true}  F1@.2 {s.f1_02:.2f}  "
              f"VI {s.vi:.2f}  {s.seconds:.2f} s", file=sys.stderr, flush=True)

    scores = ev.evaluate(sweep.methods, sweep.tasks, sweep.seeds, progress)
    png = io.BytesIO()
    ev.plot_f1(scores, png)
    report = ev.markdown_report(scores, command)
    print(report)
    return {"segmentation.md": (report, False), "segmentation.csv": (ev.csv_text(scores), False),
            "segmentation.png": (png.getvalue(), True)}


SWEEP_FILE = "sweep.yaml"


def save_trial_sweep(sweep, out_dir, command):
    """out_dir/sweep.yaml: the sweep (loadable as a sweep file), its command on line 1."""
    tree = dataclasses.asdict(sweep)
    if not tree["conditions"]:
        del tree["conditions"]
    text = f"# {command}\n" + yaml.safe_dump(tree, sort_keys=False)
    atomic_write(Path(out_dir) / SWEEP_FILE, lambda f: f.write(text))


def run_trial_sweep(sweep, out_dir, command, options):
    """The paper's success tables (evaluation/trials.py): trials.md, trials.csv, trials.png."""
    try:
        Path(out_dir).mkdir(exist_ok=True)
    except OSError as e:
        raise UserError(f"cannot create {out_dir}: {e.strerror}") from None
    save_trial_sweep(sweep, out_dir, command)
    rows = trial_sweep.run(sweep, out_dir, options["backend"], options.get("retry_errors", False))
    return trial_report.report_files(rows, sweep, command, len(trial_sweep.cells(sweep)))


def trial_report_only(out_dir):
    """The report files rebuilt from out_dir's trials.jsonl and sweep.yaml."""
    out = Path(out_dir)
    sweep_file = out / SWEEP_FILE
    if not (out / trial_rows.FILE_NAME).is_file() or not sweep_file.is_file():
        raise UserError(f"{out}: no {trial_rows.FILE_NAME} and {SWEEP_FILE} of a trial sweep here")
    kind, sweep = load_sweep(sweep_file)
    if kind != "trials":
        raise UserError(f"{sweep_file}: kind: only a trials sweep keeps rows to report from")
    first = sweep_file.read_text().splitlines()[0]
    command = first[2:] if first.startswith("# screwlfd ") else f"screwlfd evaluate {sweep_file} -o {out}"
    rows = trial_sweep.rows_of(sweep, out / trial_rows.FILE_NAME)
    planned = {j.key for j in trial_sweep.plan(sweep, [])[0]}
    stale = sum(r["key"] not in planned for r in rows)
    return trial_report.report_files(rows, sweep, command, len(trial_sweep.cells(sweep)), stale)


# kind -> (schema, check(sweep, label), run(sweep, out_dir, command, options) -> files)


@dataclass
class HyperparameterSweep:
    """The baselines' hyperparameter choice on synthetic demonstrations 0..synthetic_seeds-1,
    and, with `sensitivity`, every candidate value scored on the bundled ones."""

    kind: str = "segmentation_hyperparameters"
    baselines: List[str] = field(default_factory=lambda: sorted(ev.CANDIDATES))
    synthetic_seeds: int = 30
    sensitivity: bool = False


def check_hyperparameter_sweep(sweep, label):
    _check_list(label, "baselines", sweep.baselines, sorted(ev.CANDIDATES))
    if sweep.synthetic_seeds < 1:
        raise UserError(f"{label}: synthetic_seeds: must be at least 1")


def run_hyperparameter_sweep(sweep, out_dir, command, options=None):
    """hyperparameters.md: per baseline the candidates' mean F1@0.5 and VI, and the choice."""
    lines = ["# Segmentation baselines: hyperparameters", "",
             f"Produced by `{command}`: each candidate on synthetic demonstrations "
             f"0..{sweep.synthetic_seeds - 1}; chosen: the highest mean F1@0.5 s, ties (within "
             "0.01) broken by the lower mean VI.", ""]
    chosen = ev.choose_hyperparameters(range(sweep.synthetic_seeds), tuple(sweep.baselines))
    for name, (param, rows, value) in chosen.items():
        lines += [f"## {name}: {param} {value:g}", "", f"| {param} | mean F1@0.5 | mean VI |",
                  "|---|---|---|"]
        lines += [f"| {v:g} | {f1:.3f} | {vi:.3f} |" for v, f1, vi in rows]
        lines.append("")
        if sweep.sensitivity:
            lines += [f"Every {param} of {name} on the bundled demonstrations:", "",
                      *ev.sensitivity(name), ""]
    report = "\n".join(lines)
    print(report)
    return {"hyperparameters.md": (report, False)}


SWEEP_KINDS = {
    "segmentation": (SegmentationSweep, check_segmentation_sweep, run_segmentation_sweep),
    "segmentation_hyperparameters": (HyperparameterSweep, check_hyperparameter_sweep,
                                     run_hyperparameter_sweep),
    "trials": (TrialSweep, check_trial_sweep, run_trial_sweep),
}


def load_sweep(path):
    """(kind, sweep dataclass) of a sweep YAML; UserError with the field on bad input."""
    label = str(path)
    try:
        text = Path(path).read_text()
        tree = yaml.safe_load(text)
    except (OSError, yaml.YAMLError):
        load_yaml_config(SegmentationSweep, path)  # says what is wrong with the file, in one line
        raise
    known = ", ".join(SWEEP_KINDS)
    if not isinstance(tree, dict) or "kind" not in tree:
        raise UserError(f"{label}: kind: missing (one of: {known})")
    kind = tree["kind"]
    if not isinstance(kind, str) or kind not in SWEEP_KINDS:
        raise UserError(f"{label}: kind: unknown sweep kind {kind!r} (known: {known})")
    if kind == "trials" and "teacher_seed" in tree:
        raise UserError(f"{label}: teacher_seed: now a list, teacher_seeds: "
                        f"[{tree['teacher_seed']}]")
    schema, check, _ = SWEEP_KINDS[kind]
    if kind == "trials" and "conditions" in tree:
        conditions = parse_conditions(tree.pop("conditions"), label)
        sweep = load_typed(schema, tree, schema(), label)
        sweep.conditions = conditions
    else:
        sweep = load_yaml_config(schema, path, text=text)
    check(sweep, label)
    return kind, sweep
