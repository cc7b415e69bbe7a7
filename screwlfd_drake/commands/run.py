"""`screwlfd run EXPERIMENT.yaml`: simulate one trial, print its result."""

import json
import tempfile
from pathlib import Path

from screwlfd_drake.errors import UserError


def add_arguments(p):
    p.add_argument("experiment", help="experiment YAML (see experiments/)")
    p.add_argument("--html", help="write a Meshcat replay of the trial here")
    p.add_argument("--plot", help="write the trial plot (pose, wrench, progress, phase) here")
    p.add_argument("--log", help="write the time-series log (.npz) here")
    p.add_argument("--skill", help="use this learned skill file instead of learning from "
                                   "the experiment's demonstration")
    p.add_argument("--hardware", action="store_true",
                   help="drive the real robot through the hardware station (LCM)")
    p.add_argument("--json", action="store_true", help="print the result as JSON")


def _output(e, cli_value, yaml_value):
    """An output path: the flag wins, else the YAML's (relative to the YAML)."""
    from screwlfd_drake.experiment_config import resolve
    if cli_value:
        return Path(cli_value)
    return resolve(e, yaml_value) if yaml_value else None


def _check_writable(path):
    if path is not None and not path.parent.exists():
        raise UserError(f"cannot write {path}: folder {path.parent} does not exist")


def run(args):
    from screwlfd_drake.experiment import run_trial
    from screwlfd_drake.experiment_config import load_experiment
    from screwlfd_drake.trial_result import plot_trial

    if args.hardware:
        raise UserError("--hardware: the hardware station exists (station/hardware_station.py) "
                        "but running a trial on it from the command line is not wired yet")
    e = load_experiment(args.experiment)
    html = _output(e, args.html, e.outputs.html)
    plot = _output(e, args.plot, e.outputs.plot)
    log = _output(e, args.log, e.outputs.log)
    for path in (html, plot, log):
        _check_writable(path)
    skill = None
    if args.skill:
        from screwlfd_drake.learning.skill import load_skill
        skill = load_skill(args.skill)
    result = run_trial(e, skill, html=str(html) if html else None, progress=True)
    if plot:
        plot_trial(result, plot, title=f"{e.task} {e.direction}: {result.summary()[:90]}")
    if log:
        # Through a temporary file so a failure never leaves a half-written log.
        with tempfile.NamedTemporaryFile(dir=log.parent, suffix=".npz", delete=False) as f:
            tmp = Path(f.name)
        try:
            result.save_log(tmp)
            tmp.replace(log)
        finally:
            tmp.unlink(missing_ok=True)
    if args.json:
        summary = {k: getattr(result, k) for k in (
            "success", "reason", "duration_s", "peak_force_N", "peak_torque_Nm",
            "theta_reached", "theta_demonstrated", "wall_time_s")}
        print(json.dumps(summary))
    else:
        print(f"{e.task} {e.direction}: {result.summary()}")
        for name, path in (("replay", html), ("plot", plot), ("log", log)):
            if path:
                print(f"  {name}: {path}")
    return 0 if result.success else 1
