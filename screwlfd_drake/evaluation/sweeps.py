"""Sweep files: what `screwlfd evaluate SWEEP.yaml` runs, by the YAML's `kind`.

Each kind is a dataclass schema (loaded with `config_io.load_yaml_config`,
so a bad field fails with one line naming it), a check and a runner,
registered in `SWEEP_KINDS`:

- `segmentation`: methods x demonstrations (fields methods, tasks, seeds);
  files segmentation.md (the paper-style table), segmentation.csv (one row
  per method x demonstration), segmentation.png (boundary F1 at 0.2 s per
  method per task).
- `trials`: methods x tasks x directions x complete/unfinished x seeds of
  simulated trials (evaluation/trials.py); files trials.md (the paper's
  success tables), trials.csv (one row per trial), trials.png.

A runner returns {file name: (content, binary)}; the command writes them.
"""

import io
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import List

import yaml

from screwlfd_drake.baselines.methods import METHODS
from screwlfd_drake.config_io import load_yaml_config
from screwlfd_drake.errors import UserError
from screwlfd_drake.evaluation import segmentation as ev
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
        for task in sweep.tasks:
            if task != ev.SYNTHETIC and not ev.demo_path(task, seed).exists():
                raise UserError(f"{label}: seeds[{i}]: no bundled demonstration "
                                f"{ev.demo_path(task, seed).name}")


def run_segmentation_sweep(sweep, out_dir, command):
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


# kind -> (schema, check(sweep, label), run(sweep, out_dir, command) -> files)
def run_trial_sweep(sweep, out_dir, command):
    """The paper's success tables (evaluation/trials.py): trials.md, trials.csv, trials.png."""
    return trial_sweep.report_files(trial_sweep.run(sweep), sweep, command)


SWEEP_KINDS = {
    "segmentation": (SegmentationSweep, check_segmentation_sweep, run_segmentation_sweep),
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
    schema, check, _ = SWEEP_KINDS[kind]
    sweep = load_yaml_config(schema, path, text=text)
    check(sweep, label)
    return kind, sweep
