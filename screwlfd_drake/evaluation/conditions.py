"""A trials sweep's `conditions:`: the same cells under changed circumstances.

    conditions:
      - {name: nominal}
      - name: noisy_ft
        station: {ft_sensor: {force_noise_std: 0.3, bias: [0.05, 0, 0, 1.5, 0, 0]}}
      - {name: fixture_x2, fixture_error_scale: 2}
      - {name: adapt_on, controller: {adaptation: {enabled: true}}}

Each condition lays its `station:`, `controller:` and `learning:` (the
fields of an experiment's sections of those names) over the task
experiment's, multiplies the
experiment's fixture_error_scale by its own, and draws the sensor noise
with the trial's randomization seed (unless it sets ft_sensor.seed). A condition's name is part of
each row (`condition`) and of its resume key; a sweep without conditions
has rows and keys as before conditions existed (`key_dict`).
"""

import copy
import dataclasses
import functools
import math
from dataclasses import dataclass, field

from screwlfd_drake.config_io import check_tree, overlay
from screwlfd_drake.controller.config import (AdaptationConfig, ControllerConfig, EvidenceConfig,
                                              ProgressAdmittanceConfig, SpiralSearchConfig)
from screwlfd_drake.errors import UserError
from screwlfd_drake.learning.config import InjectionConfig, LearningConfig, ScrewFitConfig
from screwlfd_drake.station.config import StationConfig, check_station_config
from screwlfd_drake.tasks import make_task
from screwlfd_drake.teacher.versions import models_changed, models_digest
from screwlfd_drake.trial.scenario import DMP_METHODS

_FIELDS = ("name", "station", "controller", "learning", "fixture_error_scale")
_SECTIONS = {"station": StationConfig, "controller": ControllerConfig, "learning": LearningConfig}


@dataclass
class Condition:
    name: str
    station: dict = field(default_factory=dict)   # a station: section, as parsed
    fixture_error_scale: float = 1.0
    controller: dict = field(default_factory=dict)   # a controller: section, as parsed
    learning: dict = field(default_factory=dict)     # a learning: section, as parsed


def parse_conditions(tree, label):
    """[Condition] of a sweep's parsed `conditions:` list; UserError naming
    `conditions[i].field` on a bad entry."""
    if not isinstance(tree, list) or not tree:
        raise UserError(f"{label}: conditions: expected a non-empty list of "
                        "{name, station, controller, learning, fixture_error_scale}")
    out = []
    for i, item in enumerate(tree):
        where = f"conditions[{i}]"
        if not isinstance(item, dict):
            raise UserError(f"{label}: {where}: expected a mapping with {', '.join(_FIELDS)}")
        for key in item:
            if key not in _FIELDS:
                raise UserError(f"{label}: {where}.{key}: unknown field (known: "
                                f"{', '.join(_FIELDS)})")
        name = item.get("name")
        if not isinstance(name, str) or not name.strip():
            hint = " (YAML reads on/off/yes/no as booleans: quote it)" if isinstance(name, bool) else ""
            raise UserError(f"{label}: {where}.name: a non-empty name is needed, got {name!r}{hint}")
        if name in (c.name for c in out):
            raise UserError(f"{label}: {where}.name: {name!r} is listed twice")
        scale = item.get("fixture_error_scale", 1.0)
        if isinstance(scale, bool) or not isinstance(scale, (int, float)) \
                or not math.isfinite(scale) or not 0.0 <= scale <= 100.0:
            raise UserError(f"{label}: {where}.fixture_error_scale: expected a number in "
                            f"[0, 100], got {scale!r}")
        sections = {}
        for section, schema in _SECTIONS.items():
            tree = item.get(section) or {}
            if not isinstance(tree, dict):
                raise UserError(f"{label}: {where}.{section}: expected a mapping (an "
                                f"experiment's {section}: section)")
            check_tree(tree, schema, f"{where}.{section}", label)
            sections[section] = tree
        check_station_config(overlay(StationConfig(), sections["station"], f"{where}.station", label),
                             f"{label}: {where}")
        out.append(Condition(name, sections["station"], float(scale), sections["controller"],
                             sections["learning"]))
    return out


def apply(e, condition, seed):
    """Experiment `e` (changed in place) under `condition`, for randomization
    seed `seed`: the sensor's noise seed is the trial's seed unless the
    condition sets ft_sensor.seed, so each trial of a cell draws its own noise."""
    e.station.ft_sensor.seed = seed
    label = f"condition {condition.name}"
    e.station = overlay(e.station, condition.station, "station", label)
    e.controller = overlay(e.controller, condition.controller, "controller", label)
    e.learning = overlay(e.learning, condition.learning, "learning", label)
    e.fixture_error_scale *= condition.fixture_error_scale
    return e


# Experiment fields added after trials.jsonl rows were first keyed, with the
# value every older row ran with: left out of the key at that value, so a
# sweep resumes on its old rows.
_ADDED_FIELDS = {("fixture_error_scale",): 1.0,
                 ("controller", "diff_ik"): "drake",
                 ("station", "ft_sensor", "tare_window_s"): 0.2,
                 ("controller", "adaptation"): dataclasses.asdict(AdaptationConfig()),
                 ("learning", "injection"): dataclasses.asdict(InjectionConfig()),
                 # The evidence rules leave every bundled (teacher seed 0) trial
                 # bit-identical (docs/decisions.md E13).
                 ("controller", "evidence"): dataclasses.asdict(EvidenceConfig()),
                 ("learning", "screw_fit", "direction_resolution_m"):
                     ScrewFitConfig().direction_resolution_m,
                 ("learning", "screw_fit", "direction_resolution_rad"):
                     ScrewFitConfig().direction_resolution_rad,
                 # Rows before it read the raw load (0); today's default differs,
                 # so those rows run again (docs/decisions.md E14).
                 ("controller", "probing", "wrench_filter_s"): 0.0,
                 # Rows before it read the tremor's direction as the motion's (L10).
                 ("learning", "alignment_min_motion_after_m"): 0.0,
                 # Rows before it went on after a stall at once (E17); a forward
                 # skill never unloads, so its key never holds these.
                 ("controller", "supervisor", "unload_after_stall"): False,
                 ("controller", "supervisor", "unload_timeout_s"): 2.0,
                 # Rows before it had no window stall rule (0 s: off); today's
                 # default 1 s keys them again (docs/decisions.md E16).
                 ("controller", "progress", "window_stall_s"): 0.0,
                 ("controller", "progress", "window_stall_speed_fraction"):
                     ProgressAdmittanceConfig().window_stall_speed_fraction,
                 ("controller", "progress", "measured_window_stall"): False,
                 # Rows before them merged a cut's begun motion into the one
                 # before it and fitted a small rotation in place as a
                 # translation (docs/decisions.md L11).
                 ("learning", "segmentation", "keep_begun_end"): False,
                 ("learning", "screw_fit", "translation_by_resolution"): False,
                 ("learning", "begun_end_speed"): False,
                 ("learning", "cut_in_free_slide"): False,
                 # Rows before it read the signed load in the release test (E18).
                 ("controller", "probing", "unsigned_load"): False,
                 # Rows before it probed from the primitive's start (E20).
                 ("controller", "supervisor", "probe_after_demonstrated_length"): False,
                 ("controller", "supervisor", "intermediate_bound_factor"): 0.0,
                 # Rows before it took a set-down at the demonstrated depth
                 # without a probe (E24).
                 ("controller", "spiral", "set_down_probe_radius_m"): 0.0,
                 # Rows before it grasped the screw on the task's 15 deg ring
                 # of welds (decisions S8).
                 ("station", "grasp_step_deg"): 0.0,
                 # Rows before it snapped the hand onto a grasp pose (S9).
                 ("station", "grasp_where_closed"): False,
                 ("station", "grasp_reach_m"): 0.01,
                 ("controller", "spiral", "set_down_probe_duration_s"):
                     SpiralSearchConfig().set_down_probe_duration_s,
                 ("controller", "spiral", "set_down_confined_fraction"):
                     SpiralSearchConfig().set_down_confined_fraction,
                 # Rows before it tared with the hand closed (S7).
                 ("station", "ft_sensor", "tare_hand_open_in_contact"): False,
                 # Rows before it started each grasp interval at the last
                 # one's desired pose (E25).
                 ("controller", "regrasp", "reanchor_along_axis"): False,
                 # Rows before it kept the DMP baselines' hand closed (D5).
                 ("controller", "supervisor", "dmp_replay_gripper"): False,
                 # Off by default; rows before it had no such limit (E28).
                 ("controller", "progress", "past_end_speed_m_s"): 0.0,
                 # Rows before it read the release threshold alone (E27).
                 ("controller", "probing", "noise_floor"): False}
_REVERSE_ONLY = (("controller", "supervisor", "unload_after_stall"),
                 ("controller", "supervisor", "unload_timeout_s"),
                 ("controller", "probing", "unsigned_load"),
                 ("controller", "supervisor", "probe_after_demonstrated_length"),
                 ("controller", "supervisor", "intermediate_bound_factor"),
                 ("controller", "progress", "measured_window_stall"),
                 ("controller", "probing", "noise_floor"))
# Read only by the primitives' controller: the DMP baselines' keys never hold them.
_PRIMITIVES_ONLY = (("controller", "supervisor", "probe_after_demonstrated_length"),
                    ("controller", "supervisor", "intermediate_bound_factor"),
                    ("controller", "progress", "measured_window_stall"),
                    ("controller", "probing", "noise_floor"),
                    ("controller", "progress", "past_end_speed_m_s"))


# Ours alone: a baseline's controller never runs them (trial/diagram.py).
_OURS_ONLY = (("controller", "adaptation"),)

# Read only where the task starts in contact (the screws).
_CONTACT_START_ONLY = (("station", "ft_sensor", "tare_hand_open_in_contact"),)

# Read only by the primitives of a task that regrasps.
_REGRASP_ONLY = (("controller", "regrasp", "reanchor_along_axis"),)

# Read only by the DMP baselines of a task that regrasps (the only
# demonstrations whose gripper opens).
_DMP_REGRASP_ONLY = (("controller", "supervisor", "dmp_replay_gripper"),)

# Read only by the forward controller's primitives (E28).
_FORWARD_ONLY = (("controller", "progress", "past_end_speed_m_s"),)

# Read only where the simulated sensor has noise: without it the tare's
# spread is a still arm's (below 1e-6 N) and the floor it gives below 1e-5
# of a load (tests/test_tare.py), so those rows run as before (E27).
_NOISY_SENSOR_ONLY = (("controller", "probing", "noise_floor"),)

# Read only by the forward spiral search of a task that starts in free space.
_SEARCH_ONLY = (("controller", "spiral", "set_down_probe_radius_m"),
                ("controller", "spiral", "set_down_probe_duration_s"),
                ("controller", "spiral", "set_down_confined_fraction"))


@functools.lru_cache(maxsize=None)
def _starts_in_contact(task):
    try:
        return bool(make_task(task).starts_in_contact)
    except UserError:
        return False


def key_dict(experiment: dict):
    """The experiment dict that goes into a row's key (see _ADDED_FIELDS),
    with the digest of the task's models where they changed since the rows
    without one (teacher/versions.py)."""
    out = copy.deepcopy(experiment)
    forward = out.get("direction") == "forward"
    dmp = out.get("method") in DMP_METHODS
    baseline = out.get("method", "ours") != "ours"
    free_start = not _starts_in_contact(out.get("task"))
    regrasps = bool(out.get("controller", {}).get("regrasp", {}).get("enabled", False))
    ft = out.get("station", {}).get("ft_sensor", {})
    noiseless = not (ft.get("force_noise_std", 0.0) or ft.get("torque_noise_std", 0.0))
    for path, value in _ADDED_FIELDS.items():
        parent = out
        for name in path[:-1]:
            parent = parent.get(name, {})
        if (parent.get(path[-1], value) == value or forward and path in _REVERSE_ONLY
                or dmp and path in _PRIMITIVES_ONLY or free_start and path in _CONTACT_START_ONLY
                or baseline and path in _OURS_ONLY
                or (dmp or not regrasps) and path in _REGRASP_ONLY
                or not (dmp and regrasps) and path in _DMP_REGRASP_ONLY
                or (not forward or dmp or not free_start) and path in _SEARCH_ONLY
                or noiseless and path in _NOISY_SENSOR_ONLY
                or not forward and path in _FORWARD_ONLY):
            parent.pop(path[-1], None)
    # The world's models, where they are not the ones every row before had.
    task = out.get("task")
    if task and models_changed(task):
        out["models"] = models_digest(task)
    return out

