"""The experiment YAML: one typed scenario per trial.

`load_experiment(path)` reads it with `yaml_load_typed` on top of the task's
defaults (the `defaults=` pattern of Drake's hardware_sim): `learning:`,
`controller:` and `station:` are typed sections whose fields override the
task's LearningConfig, ControllerConfig and StationConfig. A bad field is
one line naming the file and the dotted field (config_io).

    task: peg                      # a name of the task registry (tasks/)
    direction: forward             # forward | reverse
    method: ours                   # ours | dmp | dmp_admittance | dmp_twist_admittance
    demonstration: {teacher_seed: 0, unfinished: 0.6}   # or {file: demo.npz}
    randomization_seed: 1          # the fixture's pose error (and the screw's threads)
    fixture_error_scale: 1         # times the task's fixture pose error (std devs)
    simulation: {duration_s: 40}
    controller: {admittance_6d: {B_diag: [80, 80, 80, 3, 3, 3]}}
    station: {ft_sensor: {force_noise_std: 0.1}}

Controller defaults: the paper's parameters with the task's wrench table;
on the simulated station the translational admittance damping is 120 Ns/m
instead of 40 (docs/decisions.md); the supervisor's timeout is the
simulation's duration unless the YAML sets it.
"""

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path
from typing import Optional

import yaml

from screwlfd_drake.config_io import check_tree, load_typed, read_yaml_tree
from screwlfd_drake.controller.config import ControllerConfig, controller_config_for_task
from screwlfd_drake.errors import UserError
from screwlfd_drake.learning.config import LearningConfig
from screwlfd_drake.station.cartesian_stage import DIFF_IK_KINDS
from screwlfd_drake.station.config import StationConfig, check_station_config
from screwlfd_drake.tasks import ALL_TASK_NAMES

DIRECTIONS = ("forward", "reverse")
METHODS = ("ours", "dmp", "dmp_admittance", "dmp_twist_admittance")
# The methods that replay a whole-demonstration DMP (no primitives, no release probing).
DMP_METHODS = ("dmp", "dmp_admittance")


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
    randomization_seed: int = 0
    # Multiplies the standard deviations of the task's fixture pose error
    # (tasks/base.py PoseError) drawn with randomization_seed.
    fixture_error_scale: float = 1.0
    simulation: SimulationSettings = field(default_factory=SimulationSettings)
    outputs: Outputs = field(default_factory=Outputs)
    learning: LearningConfig = field(default_factory=LearningConfig)
    controller: ControllerConfig = field(default_factory=ControllerConfig)
    station: StationConfig = field(default_factory=StationConfig)
    # The folder relative paths resolve against: the YAML's own. Not a YAML field.
    base_dir: Optional[str] = field(default=None, metadata={"yaml": False})


# The simulated arm tracks its joint command ~40 ms late (docs/decisions.md);
# against that lag B = 40 Ns/m lets the axial channel bounce on a stiff contact.
SIMULATED_B_DIAG = [120.0, 120.0, 120.0, 3.0, 3.0, 3.0]


def task_controller_config(task, duration_s, simulated=True) -> ControllerConfig:
    """The controller defaults of `task`: paper values, its wrench table, and
    the simulated station's damping when `simulated`."""
    config = controller_config_for_task(task)
    config.supervisor.timeout_s = duration_s
    if simulated:
        config.admittance_6d.B_diag = list(SIMULATED_B_DIAG)
    return config


def make_experiment(simulated=True, **fields) -> Experiment:
    """An Experiment from keyword fields, the controller defaulted for its task."""
    e = Experiment(**fields)
    if "controller" not in fields:
        e.controller = task_controller_config(e.task, e.simulation.duration_s, simulated)
    return validate(e)


def validate(e: Experiment, label="experiment"):
    """Range and choice checks that the type schema cannot express."""
    def bad(field_name, message):
        raise UserError(f"{label}: {field_name}: {message}")

    if e.task not in ALL_TASK_NAMES:
        bad("task", f"unknown task {e.task!r} (known: {', '.join(ALL_TASK_NAMES)})")
    if e.direction not in DIRECTIONS:
        bad("direction", f"must be one of {', '.join(DIRECTIONS)}, got {e.direction!r}")
    if e.method not in METHODS:
        bad("method", f"unknown method {e.method!r} (known: {', '.join(METHODS)})")
    if not 0.0 < e.demonstration.unfinished <= 1.0:
        bad("demonstration.unfinished", f"must be in (0, 1], got {e.demonstration.unfinished:g}")
    if not 0.0 <= e.fixture_error_scale <= 100.0:
        bad("fixture_error_scale", f"must be in [0, 100], got {e.fixture_error_scale:g}")
    if e.demonstration.teacher_seed < 0:
        bad("demonstration.teacher_seed", "must be >= 0")
    if not e.simulation.duration_s > 0:
        bad("simulation.duration_s", "must be positive")
    if not 0 < e.simulation.time_step_s <= 0.01:
        bad("simulation.time_step_s", "must be in (0, 0.01]")
    if not e.simulation.log_period_s >= e.simulation.time_step_s:
        bad("simulation.log_period_s", "must be at least the time step")
    check_station_config(e.station, label)
    if e.controller.diff_ik not in DIFF_IK_KINDS:
        bad("controller.diff_ik", f"must be one of {', '.join(DIFF_IK_KINDS)}, "
            f"got {e.controller.diff_ik!r}")
    adaptation = e.controller.adaptation
    for name in ("rate_hz", "window_s", "min_rotation_rad", "min_translation_m",
                 "max_rms_rotation_rad", "max_rms_translation_m"):
        if not getattr(adaptation, name) > 0:
            bad(f"controller.adaptation.{name}", "must be positive")
    if not 1 <= adaptation.rate_hz <= 1000:
        bad("controller.adaptation.rate_hz", f"must be in [1, 1000], got {adaptation.rate_hz:g}")
    if adaptation.fit_points < 5:
        bad("controller.adaptation.fit_points", "must be at least 5")
    if not 0.0 <= e.controller.probing.wrench_filter_s <= 1.0:
        bad("controller.probing.wrench_filter_s",
            f"must be in [0, 1] s, got {e.controller.probing.wrench_filter_s:g}")
    if not e.learning.injection.pitch_error_fraction > -1:
        bad("learning.injection.pitch_error_fraction", "must be above -1")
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


def load_experiment(path, simulated=True) -> Experiment:
    """An Experiment from a YAML file on the task's defaults, validated;
    UserError naming the field if bad. `simulated`: the simulated station's
    controller defaults (False: the hardware's, the paper's values)."""
    label = str(path)
    tree = read_yaml_tree(path)
    if not tree:
        raise UserError(f"{label}: empty experiment (at least `task:` is needed)")
    check_tree(tree, Experiment, "", label)
    defaults = Experiment(task=tree.get("task", Experiment.task))
    if defaults.task not in ALL_TASK_NAMES:
        validate(defaults, label)
    duration = tree.get("simulation", {}).get("duration_s", SimulationSettings.duration_s)
    defaults.controller = task_controller_config(defaults.task, duration, simulated)
    e = load_typed(Experiment, tree, defaults, label)
    e.base_dir = str(Path(path).resolve().parent)
    return validate(e, label)


def dump_experiment(e: Experiment) -> str:
    """The experiment as YAML (every field, base_dir left out)."""
    d = dataclasses.asdict(e)
    d.pop("base_dir")
    return yaml.safe_dump(d, sort_keys=False)
