"""`screwlfd evaluate SWEEP.yaml -o report/`: run a sweep, write tables, CSV and a plot.

The sweep YAML's `kind` picks what is swept; each kind is a dataclass schema
(loaded with `config_io.load_yaml_config`, so a bad field fails with one
line naming it) and a runner, registered in `SWEEP_KINDS`. Kinds:

- `segmentation`: methods x demonstrations (fields methods, tasks, seeds);
  writes report/segmentation.md (the paper-style table), segmentation.csv
  (one row per method x demonstration) and segmentation.png (boxplots of
  boundary F1 at 0.2 s per method per task).

- `trials`: methods x tasks x directions x complete/unfinished x seeds of
  simulated trials (trial_sweep.py); writes report/trials.md (the paper's
  success tables), trials.csv (one row per trial) and trials.png.
Every output file is written only after the whole sweep has run, each one
atomically: a failed or interrupted run leaves an existing report as it was.
"""

import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import List

import yaml

from screwlfd_drake.errors import UserError
from screwlfd_drake.trial_sweep import TrialSweep
from screwlfd_drake.trial_sweep import check as check_trial_sweep


def add_arguments(p):
    p.add_argument("sweep", metavar="SWEEP.yaml", help="the sweep to run (see experiments/)")
    p.add_argument("-o", "--output", required=True, metavar="DIR",
                   help="report directory (created if missing; its parent must exist)")


@dataclass
class SegmentationSweep:
    """Every method segments every demonstration {task}_{seed}."""

    kind: str = "segmentation"
    methods: List[str] = field(default_factory=lambda: ["ours", "hgs", "kts", "awe"])
    tasks: List[str] = field(default_factory=lambda: ["peg", "lock", "battery", "screw"])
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
    from screwlfd_drake import segmentation_eval as ev
    from screwlfd_drake.commands.segment import METHODS

    _check_list(label, "methods", sweep.methods, list(METHODS))
    _check_list(label, "tasks", sweep.tasks, list(ev.TASKS) + [ev.SYNTHETIC])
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
    import io

    from screwlfd_drake import segmentation_eval as ev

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
    """The paper's success tables (trial_sweep.py): trials.md, trials.csv, trials.png."""
    from screwlfd_drake import trial_sweep
    return trial_sweep.report_files(trial_sweep.run(sweep), sweep, command)


SWEEP_KINDS = {
    "segmentation": (SegmentationSweep, check_segmentation_sweep, run_segmentation_sweep),
    "trials": (TrialSweep, check_trial_sweep, run_trial_sweep),
}


def load_sweep(path):
    """(kind, sweep dataclass) of a sweep YAML; UserError with the field on bad input."""
    from screwlfd_drake.config_io import load_yaml_config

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


def _output_dir(path):
    out = Path(path)
    if out.exists() and not out.is_dir():
        raise UserError(f"{out}: exists and is not a directory")
    if not out.exists() and not out.parent.is_dir():
        raise UserError(f"{out}: its parent directory {out.parent} does not exist")
    return out


def run(args):
    from screwlfd_drake.atomic_write import atomic_write

    kind, sweep = load_sweep(args.sweep)
    out = _output_dir(args.output)  # checked before the sweep runs, created after
    command = f"screwlfd evaluate {args.sweep} -o {args.output}"
    files = SWEEP_KINDS[kind][2](sweep, out, command)
    try:
        out.mkdir(exist_ok=True)
    except OSError as e:
        raise UserError(f"cannot create {out}: {e.strerror}") from None
    for name, (data, binary) in files.items():
        atomic_write(out / name, lambda f, d=data: f.write(d), binary=binary)
    print(f"wrote {', '.join(str(out / n) for n in files)}", file=sys.stderr)
    return 0
