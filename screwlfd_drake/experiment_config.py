"""The experiment YAML schema: what one trial is (task, direction, skill source).

Loaded with `load_experiment(path)`, which reports a bad field in one line.
A demonstration is either a file or the simulated teacher (task + seed);
`unfinished` keeps that fraction of the contact phase (1.0 = complete).

Example (experiments/peg_forward.yaml):

    task: peg
    direction: forward
    demonstration: {teacher_seed: 0, unfinished: 0.6}
    randomization_seed: 1
    simulation: {duration_s: 40}
    controller:                    # optional: overrides of ControllerConfig,
      admittance_6d:               # on top of the task's defaults
        B_diag: [80, 80, 80, 3, 3, 3]
"""

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Dict, Optional

from screwlfd_drake.config_io import load_yaml_config
from screwlfd_drake.errors import UserError

TASKS = ("peg", "lock", "battery", "screw")
DIRECTIONS = ("forward", "reverse")
METHODS = ("ours", "dmp", "dmp_admittance", "dmp_twist_admittance")


@dataclass
class DemonstrationSource:
    """Where the one demonstration comes from.

    file: a .npz/.csv demonstration (relative paths are relative to the YAML);
    if empty, the bundled teacher demonstration `teacher_seed` of the task.
    unfinished: fraction of the contact phase kept, in (0, 1]; 1 = complete.
    """

    file: str = ""
    teacher_seed: int = 0
    unfinished: float = 1.0


@dataclass
class SimulationSettings:
    duration_s: float = 60.0
    time_step_s: float = 0.001
    # Sample period of the time-series log kept in the trial result.
    log_period_s: float = 0.01


@dataclass
class Outputs:
    """Optional files written by `screwlfd run` (relative to the YAML's folder)."""

    html: str = ""
    plot: str = ""
    log: str = ""


@dataclass
class Experiment:
    task: str = "peg"
    direction: str = "forward"
    method: str = "ours"
    demonstration: DemonstrationSource = field(default_factory=DemonstrationSource)
    # Seed of the object's pose error (and the screw's threads remaining).
    randomization_seed: int = 0
    simulation: SimulationSettings = field(default_factory=SimulationSettings)
    outputs: Outputs = field(default_factory=Outputs)
    # Overrides of the task's ControllerConfig (controller_config.py), as a
    # mapping of its fields; checked against that schema when loaded.
    controller: Dict[str, Any] = field(default_factory=dict)
    # Overrides of the simulated station's StationConfig (station/config.py).
    station: Dict[str, Any] = field(default_factory=dict)
    # Folder the YAML came from; relative paths resolve against it. Not a YAML field.
    base_dir: Optional[str] = None


def validate(e: Experiment, label="experiment"):
    """Range and choice checks that the type schema cannot express."""
    def bad(field_name, message):
        raise UserError(f"{label}: {field_name}: {message}")

    if e.task not in TASKS:
        bad("task", f"unknown task {e.task!r} (known: {', '.join(TASKS)})")
    if e.direction not in DIRECTIONS:
        bad("direction", f"must be one of {', '.join(DIRECTIONS)}, got {e.direction!r}")
    if e.method not in METHODS:
        bad("method", f"unknown method {e.method!r} (known: {', '.join(METHODS)})")
    if not 0.0 < e.demonstration.unfinished <= 1.0:
        bad("demonstration.unfinished", f"must be in (0, 1], got {e.demonstration.unfinished}")
    if e.demonstration.teacher_seed < 0:
        bad("demonstration.teacher_seed", "must be >= 0")
    if e.simulation.duration_s <= 0:
        bad("simulation.duration_s", "must be positive")
    if not 0 < e.simulation.time_step_s <= 0.01:
        bad("simulation.time_step_s", "must be in (0, 0.01]")
    if e.simulation.log_period_s < e.simulation.time_step_s:
        bad("simulation.log_period_s", "must be at least the time step")
    if e.demonstration.file:
        path = resolve(e, e.demonstration.file)
        if not path.is_file():
            bad("demonstration.file", f"no such file: {path}")
    return e


def resolve(e: Experiment, relative: str) -> Path:
    """A path from the YAML, resolved against the YAML's folder."""
    path = Path(relative)
    if not path.is_absolute() and e.base_dir:
        path = Path(e.base_dir) / path
    return path


# Adjustments of the paper's controller parameters for our SIMULATED station,
# applied before the experiment's own overrides (never on hardware). Why:
# the simulated arm tracks its joint command ~40 ms late (stiff implicit PD
# without velocity feed-forward, station/config.py), where Franka's own
# joint controller lags a few ms. Against that lag the paper's translational
# admittance damping B = 40 Ns/m lets the axial channel bounce at ~10 Hz on a
# stiff contact (a peg on the hole floor reaches the 25 N limit); three times
# the damping restores the margin (measured: screwlfd run on
# experiments/peg_forward.yaml, seed 1: wrench_limit with 40, success with 120).
SIMULATED_STATION_ADJUSTMENTS = {"admittance_6d": {"B_diag": [120.0, 120.0, 120.0, 3.0, 3.0, 3.0]}}


def controller_config(e: Experiment, label="experiment", simulated=True):
    """The task's ControllerConfig, adjusted for the simulated station (if
    `simulated`), with the experiment's `controller` overrides on top."""
    from screwlfd_drake.config_io import overlay
    from screwlfd_drake.controller_config import controller_config_for_task

    config = controller_config_for_task(e.task)
    config.supervisor.timeout_s = e.simulation.duration_s
    for layer in ([SIMULATED_STATION_ADJUSTMENTS] if simulated else []) + [e.controller]:
        if layer:
            config = overlay(config, layer, "controller", label)
    return config


def station_config(e: Experiment, label="experiment"):
    """The simulated station's StationConfig with the experiment's `station` overrides."""
    from screwlfd_drake.config_io import overlay
    from screwlfd_drake.station.config import StationConfig

    return overlay(StationConfig(), e.station, "station", label) if e.station else StationConfig()


def load_experiment(path) -> Experiment:
    """An Experiment from a YAML file, validated; UserError naming the field if bad."""
    e = load_yaml_config(Experiment, path)
    if e.base_dir is not None:
        raise UserError(f"{path}: base_dir: not a YAML field (it is set from the file's folder)")
    e.base_dir = str(Path(path).resolve().parent)
    validate(e, str(path))
    controller_config(e, str(path))  # report a bad override now, not mid-run
    station_config(e, str(path))
    return e
