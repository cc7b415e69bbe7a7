"""A trials sweep's `conditions:`: the same cells under changed circumstances.

    conditions:
      - {name: nominal}
      - name: noisy_ft
        station: {ft_sensor: {force_noise_std: 0.3, bias: [0.05, 0, 0, 1.5, 0, 0]}}
      - {name: fixture_x2, fixture_error_scale: 2}

Each condition lays its `station:` (the fields of an experiment's station:
section) over the task experiment's station, multiplies the
experiment's fixture_error_scale by its own, and draws the sensor noise
with the trial's randomization seed (unless it sets ft_sensor.seed). A condition's name is part of
each row (`condition`) and of its resume key; a sweep without conditions
has rows and keys as before conditions existed (`key_dict`).
"""

import copy
import math
from dataclasses import dataclass, field

from screwlfd_drake.config_io import check_tree, overlay
from screwlfd_drake.errors import UserError
from screwlfd_drake.station.config import StationConfig, check_station_config

_FIELDS = ("name", "station", "fixture_error_scale")


@dataclass
class Condition:
    name: str
    station: dict = field(default_factory=dict)   # a station: section, as parsed
    fixture_error_scale: float = 1.0


def parse_conditions(tree, label):
    """[Condition] of a sweep's parsed `conditions:` list; UserError naming
    `conditions[i].field` on a bad entry."""
    if not isinstance(tree, list) or not tree:
        raise UserError(f"{label}: conditions: expected a non-empty list of "
                        "{name, station, fixture_error_scale}")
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
            raise UserError(f"{label}: {where}.name: a non-empty name is needed")
        if name in (c.name for c in out):
            raise UserError(f"{label}: {where}.name: {name!r} is listed twice")
        scale = item.get("fixture_error_scale", 1.0)
        if isinstance(scale, bool) or not isinstance(scale, (int, float)) \
                or not math.isfinite(scale) or not 0.0 <= scale <= 100.0:
            raise UserError(f"{label}: {where}.fixture_error_scale: expected a number in "
                            f"[0, 100], got {scale!r}")
        station = item.get("station") or {}
        if not isinstance(station, dict):
            raise UserError(f"{label}: {where}.station: expected a mapping (an experiment's "
                            "station: section)")
        check_tree(station, StationConfig, f"{where}.station", label)
        check_station_config(overlay(StationConfig(), station, f"{where}.station", label),
                             f"{label}: {where}")
        out.append(Condition(name, station, float(scale)))
    return out


def apply(e, condition, seed):
    """Experiment `e` (changed in place) under `condition`, for randomization
    seed `seed`: the sensor's noise seed is the trial's seed unless the
    condition sets ft_sensor.seed, so each trial of a cell draws its own noise."""
    e.station.ft_sensor.seed = seed
    e.station = overlay(e.station, condition.station, "station", f"condition {condition.name}")
    e.fixture_error_scale *= condition.fixture_error_scale
    return e


# Experiment fields added after trials.jsonl rows were first keyed, with the
# value every older row ran with: left out of the key at that value, so a
# sweep resumes on its old rows.
_ADDED_FIELDS = {("fixture_error_scale",): 1.0,
                 ("station", "ft_sensor", "tare_window_s"): 0.2}


def key_dict(experiment: dict):
    """The experiment dict that goes into a row's key (see _ADDED_FIELDS)."""
    out = copy.deepcopy(experiment)
    for path, value in _ADDED_FIELDS.items():
        parent = out
        for name in path[:-1]:
            parent = parent.get(name, {})
        if parent.get(path[-1], value) == value:
            parent.pop(path[-1], None)
    return out

