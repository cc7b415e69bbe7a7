"""The task registry: the one place a task name is listed.

Each entry says where the task's class lives (fixtures, randomization,
success checks, wrench table: see base.Task), its label in tables, and the
fraction of the contact phase an unfinished demonstration keeps by default
(each task-critical phase must be partly observed, as the paper asks: the
lock's 60% holds part of the turn, the battery's 80% part of the seat).
Everything else asks here: `TASK_NAMES`, `task_info(name)`, `make_task(name)`,
`bundled_demonstration_path(name, seed)`.
"""

import importlib
from dataclasses import dataclass

from screwlfd_drake.errors import UserError
from screwlfd_drake.paths import DATA_DIR


@dataclass(frozen=True)
class TaskInfo:
    name: str
    label: str               # short column label of the paper's tables
    title: str               # what the task is, in words
    task_class: str          # "module:Class" under screwlfd_drake.tasks
    unfinished_fraction: float
    # The scripted teacher, "function" of screwlfd_drake.teacher.script played
    # by the TeacherHand; "" for a teacher of its own (the screw's regrasps).
    teacher_script: str = ""

    def make(self, **kwargs):
        module, cls = self.task_class.split(":")
        return getattr(importlib.import_module(f"screwlfd_drake.tasks.{module}"), cls)(**kwargs)


REGISTRY = {info.name: info for info in (
    TaskInfo("peg", "Peg", "peg insertion", "peg:PegTask", 0.6, "peg_script"),
    TaskInfo("battery", "Bat", "battery insertion", "battery:BatteryTask", 0.8, "battery_script"),
    TaskInfo("lock", "Lock", "lock opening", "lock:LockTask", 0.6, "lock_script"),
    TaskInfo("screw", "Scr", "screw driving", "screw:ScrewTask", 0.6),
)}
TASK_NAMES = tuple(REGISTRY)
BUNDLED_TEACHER_SEEDS = range(5)


def task_info(name) -> TaskInfo:
    try:
        return REGISTRY[name]
    except (KeyError, TypeError):
        raise UserError(f"unknown task {name!r} (known: {', '.join(TASK_NAMES)})") from None


def make_task(name, **kwargs):
    """A fresh task object (kwargs go to its class, e.g. ScrewTask's threads)."""
    return task_info(name).make(**kwargs)


def bundled_demonstration_path(name, seed):
    """The bundled teacher demonstration `data/NAME_SEED.npz`; UserError if absent."""
    task_info(name)
    path = DATA_DIR / f"{name}_{seed}.npz"
    if not path.is_file():
        known = sorted(p.name for p in DATA_DIR.glob(f"{name}_*.npz"))
        raise UserError(f"no bundled demonstration {path.name} for task {name!r} "
                        f"(bundled: {', '.join(known) or 'none'})")
    return path
