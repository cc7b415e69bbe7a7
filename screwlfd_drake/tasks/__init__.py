"""The task registry: the one place a task name is listed.

Each entry says where the task's class lives (fixtures, randomization,
success checks, wrench table: see base.Task), its label in tables, and the
fraction of the contact phase an unfinished demonstration keeps by default
(each task-critical phase must be partly observed, as the paper asks: the
lock's 60% holds part of the turn, the battery's 80% part of the seat).
Everything else asks here: `TASK_NAMES`, `task_info(name)`, `make_task(name)`,
`bundled_demonstration_path(name, seed)`.

Novel-object variants (tasks/novel.py) are entries too, with `demonstrated_by`
naming the original task: they have no demonstration of their own, their
skill is learned from the original's (its bundled demonstrations are theirs)
and moved onto their fixture's pose (trial/skill_source.py). `TASK_NAMES`
lists the demonstrated tasks, `VARIANT_NAMES` the variants, `ALL_TASK_NAMES`
both (what an experiment's `task:` may name).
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
    # The teacher's entry point, "module:function" under screwlfd_drake.teacher
    # (see teacher/demonstrate.py); "" for a task without a teacher.
    teacher_script: str = ""
    # A novel-object variant: the task whose demonstration its skill is learned from.
    demonstrated_by: str = ""

    def make(self, **kwargs):
        module, cls = self.task_class.split(":")
        return getattr(importlib.import_module(f"screwlfd_drake.tasks.{module}"), cls)(**kwargs)


REGISTRY = {info.name: info for info in (
    TaskInfo("peg", "Peg", "peg insertion", "peg:PegTask", 0.6, "demonstrate:demonstrate_peg"),
    TaskInfo("battery", "Bat", "battery insertion", "battery:BatteryTask", 0.8,
             "battery:demonstrate_battery"),
    TaskInfo("lock", "Lock", "lock opening", "lock:LockTask", 0.6, "demonstrate:demonstrate_lock"),
    TaskInfo("screw", "Scr", "screw driving", "screw:ScrewTask", 0.6, "screw:demonstrate_screw"),
    TaskInfo("novel_peg", "Peg*", "rectangular peg, deeper hole", "novel:NovelPegTask", 0.6,
             demonstrated_by="peg"),
    TaskInfo("novel_battery", "Bat*", "14500 cell insertion", "novel:NovelBatteryTask", 0.8,
             demonstrated_by="battery"),
    TaskInfo("novel_lock", "Lock*", "longer key, 120 deg lock", "novel:NovelLockTask", 0.6,
             demonstrated_by="lock"),
    TaskInfo("novel_screw", "Scr*", "M10 x 1.25 screw driving", "novel:NovelScrewTask", 0.6,
             demonstrated_by="screw"),
    TaskInfo("novel_screw_pitch", "ScrP*", "M6 x 1.0 screw driving (other pitch)",
             "novel:NovelScrewPitchTask", 0.6, demonstrated_by="screw"),
)}
TASK_NAMES = tuple(name for name, info in REGISTRY.items() if not info.demonstrated_by)
VARIANT_NAMES = tuple(name for name, info in REGISTRY.items() if info.demonstrated_by)
ALL_TASK_NAMES = TASK_NAMES + VARIANT_NAMES
BUNDLED_TEACHER_SEEDS = range(5)


def task_info(name) -> TaskInfo:
    try:
        return REGISTRY[name]
    except (KeyError, TypeError):
        raise UserError(f"unknown task {name!r} (known: {', '.join(ALL_TASK_NAMES)})") from None


def demonstrated_task(name) -> str:
    """The task whose demonstrations teach `name`: itself, or a variant's original."""
    return task_info(name).demonstrated_by or name


def make_task(name, **kwargs):
    """A fresh task object (kwargs go to its class, e.g. ScrewTask's threads)."""
    return task_info(name).make(**kwargs)


def bundled_demonstration_path(name, seed):
    """The bundled teacher demonstration `data/NAME_SEED.npz` (a variant's: its
    original task's); UserError if absent."""
    name = demonstrated_task(name)
    path = DATA_DIR / f"{name}_{seed}.npz"
    if not path.is_file():
        known = sorted(p.name for p in DATA_DIR.glob(f"{name}_*.npz"))
        raise UserError(f"no bundled demonstration {path.name} for task {name!r} "
                        f"(bundled: {', '.join(known) or 'none'})")
    return path
