"""`screwlfd run EXPERIMENT.yaml`: simulate one trial, print its result."""

import json
import os
import tempfile
from pathlib import Path

from screwlfd_drake.errors import UserError
from screwlfd_drake.learning.skill import load_skill
from screwlfd_drake.station.ik import solve_ik
from screwlfd_drake.station.replay import set_live_viewer
from screwlfd_drake.station.panda import Q_HOME, make_control_plant
from screwlfd_drake.trial.plot import plot_trial
from screwlfd_drake.trial.run import run_hardware_trial, run_trial
from screwlfd_drake.trial.scenario import load_experiment, resolve
from screwlfd_drake.trial.skill_source import learn_experiment_skill


def add_arguments(p):
    p.add_argument("experiment", help="experiment YAML (see experiments/)")
    p.add_argument("--html", help="write a Meshcat replay of the trial here")
    p.add_argument("--plot", help="write the trial plot (pose, wrench, progress, phase) here")
    p.add_argument("--log", help="write the time-series log (.npz) here")
    p.add_argument("--skill", help="use this learned skill file instead of learning from "
                                   "the experiment's demonstration")
    p.add_argument("--hardware", action="store_true",
                   help="drive the real robot through the hardware station (LCM: "
                        "drake-franka-driver, wrist sensor, hand bridge) in real time")
    p.add_argument("--loopback", action="store_true",
                   help="with --hardware: a dry run against a stand-in driver on an "
                        "in-process LCM (no robot, no network)")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.add_argument("--meshcat", action="store_true",
                   help="serve a live Meshcat viewer of the simulated trial (prints its URL)")


def _output(e, cli_value, yaml_value):
    """An output path: the flag wins, else the YAML's (relative to the YAML)."""
    if cli_value:
        return Path(cli_value)
    return resolve(e, yaml_value) if yaml_value else None


def _run_on_hardware(e, skill, loopback):
    q0 = None
    if loopback:
        # The stand-in robot starts where the demonstration started.
        skill = skill if skill is not None else learn_experiment_skill(e)
        dmp = skill.forward_dmp if e.direction == "forward" else skill.reverse_dmp
        if dmp is None:
            raise UserError("--loopback needs a skill with a free-space DMP to place the robot")
        plant, frame_E = make_control_plant()
        q0 = solve_ik(plant, frame_E, dmp.pose(dmp.initial_state()), Q_HOME)
    print("on hardware: success below is the controller's verdict; check the task itself",
          flush=True)
    return run_hardware_trial(e, skill, loopback=loopback, q0=q0,
                              realtime_rate=0.0 if loopback else 1.0)


# What each output may be written as (the plot: any format matplotlib writes).
_FORMATS = {"html": (".html",), "log": (".npz",),
            "plot": (".png", ".pdf", ".svg", ".svgz", ".eps", ".ps", ".jpg", ".jpeg", ".tif",
                     ".tiff", ".webp", ".pgf")}


def check_output(path, what):
    """UserError unless `path` can be written as output `what` (before any simulation)."""
    if path is None:
        return
    suffixes = _FORMATS[what]
    if path.suffix.lower() not in suffixes:
        raise UserError(f"--{what} {path}: the {what} is written as "
                        f"{' or '.join(suffixes[:4])}{' ...' if len(suffixes) > 4 else ''}, "
                        f"not {path.suffix or 'a file without a suffix'}")
    if path.is_dir():
        raise UserError(f"--{what} {path}: is a folder")
    if not path.parent.is_dir():
        raise UserError(f"cannot write {path}: folder {path.parent} does not exist")
    if not os.access(path.parent, os.W_OK):
        raise UserError(f"cannot write {path}: folder {path.parent} is not writable")


def run(args):
    if args.loopback and not args.hardware:
        raise UserError("--loopback is a dry run of --hardware; give both")
    e = load_experiment(args.experiment, simulated=not args.hardware)
    if args.hardware and args.html:
        raise UserError("--html: a Meshcat replay needs the simulated plant, not --hardware")
    html = _output(e, args.html, e.outputs.html)
    plot = _output(e, args.plot, e.outputs.plot)
    log = _output(e, args.log, e.outputs.log)
    for what, path in (("html", html), ("plot", plot), ("log", log)):
        check_output(path, what)
    skill = None
    if args.skill:
        skill = load_skill(args.skill)
    if args.hardware:
        result = _run_on_hardware(e, skill, args.loopback)
    else:
        set_live_viewer(args.meshcat)
        result = run_trial(e, skill, html=str(html) if html else None, progress=True)
    if plot:
        plot_trial(result, plot, title=f"{e.task} {e.direction} ({Path(args.experiment).name})")
    if log:
        # Through a temporary file so a failure never leaves a half-written log.
        with tempfile.NamedTemporaryFile(dir=log.parent, suffix=".npz", delete=False) as f:
            tmp = Path(f.name)
        try:
            result.save_log(tmp)
            tmp.chmod(0o644)  # a temporary file is private; the log is not
            tmp.replace(log)
        finally:
            tmp.unlink(missing_ok=True)
    if args.json:
        summary = {k: getattr(result, k) for k in (
            "success", "reason", "duration_s", "peak_force_N", "peak_torque_Nm",
            "theta_reached", "theta_demonstrated", "wall_time_s", "fault", "close_offsets")}
        print(json.dumps(summary))
    else:
        print(f"{e.task} {e.direction}: {result.summary()}")
        if "ft_tare" in result.log:
            f = result.log["ft_tare"][3:]
            print(f"  F/T tared at the start: [{', '.join(f'{x:.3f}' for x in f)}] N removed")
        if result.fault:
            print(f"  station fault: {result.fault}; the arm was held")
        for name, path in (("replay", html), ("plot", plot), ("log", log)):
            if path:
                print(f"  {name}: {path}")
    return 0 if result.success else 1
