"""`screwlfd record OUT.npz --hardware [--loopback] [--duration S]`: teach on the robot.

Records a kinesthetic demonstration from the hardware station at 1 kHz
(station/recording.py) while the robot is in its guiding mode, which its
driver owns; nothing is commanded. Stops on Ctrl-C, after --duration or if
a stream goes stale, and writes what was recorded (atomically).
"""

import math
from pathlib import Path

from screwlfd_drake.errors import UserError


def add_arguments(p):
    p.add_argument("output", help="the demonstration file to write (.npz or .csv)")
    p.add_argument("--hardware", action="store_true",
                   help="record from the hardware station over LCM (required: a simulated "
                        "demonstration is `screwlfd demo`)")
    p.add_argument("--loopback", action="store_true",
                   help="with --hardware: a dry run against a stand-in driver on an "
                        "in-process LCM (the arm stands still at home)")
    p.add_argument("--duration", type=float, metavar="S",
                   help="stop after S seconds (default: at Ctrl-C)")
    p.add_argument("--station", metavar="YAML",
                   help="StationConfig YAML (its hardware: section: channels, watchdog ages)")


def check_output(path):
    """UserError unless `path` is a demonstration file that can be written."""
    path = Path(path)
    if path.suffix.lower() not in (".npz", ".csv"):
        raise UserError(f"{path}: a demonstration is written as .npz or .csv")
    if not path.parent.is_dir():
        raise UserError(f"cannot write {path}: folder {path.parent} does not exist")
    if path.is_dir():
        raise UserError(f"cannot write {path}: it is a folder")
    return path


def run(args):
    if not args.hardware:
        raise UserError("record needs --hardware (a simulated demonstration is `screwlfd demo`)")
    out = check_output(args.output)
    if args.duration is not None and not (math.isfinite(args.duration) and args.duration > 0):
        raise UserError(f"--duration: must be a positive number of seconds, got {args.duration:g}")
    if args.loopback and args.duration is None:
        raise UserError("--loopback records a still arm: give --duration")
    from screwlfd_drake.config_io import load_yaml_config
    from screwlfd_drake.demonstrations.demonstration import save_demonstration
    from screwlfd_drake.station.config import StationConfig, check_station_config
    from screwlfd_drake.station.recording import StopOnInterrupt, record_demonstration
    config = StationConfig()
    if args.station:
        config = check_station_config(load_yaml_config(StationConfig, args.station), args.station)

    def started():
        until = f"for {args.duration:g} s" if args.duration else "until Ctrl-C"
        print(f"recording {until}: guide the robot", flush=True)

    with StopOnInterrupt() as stop:
        recording = record_demonstration(config, loopback=args.loopback,
                                         duration_s=args.duration, stop=stop, on_start=started)
    demo = recording.demonstration
    save_demonstration(demo, out)
    print(f"wrote {out}: {demo.num_samples} samples, {demo.duration:.3f} s "
          f"(stopped by {recording.stopped_by}); {recording.note}")
    return 0 if not recording.stopped_by.startswith("fault") else 1
