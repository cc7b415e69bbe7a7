"""Every task's teacher entry point; the CompliantHand teachers (peg, lock, battery).

    record_demonstration(task_name, seed) -> (Demonstration, DemoReport)

calls the task's teacher, named in the task registry (`teacher_script`,
"module:function" under screwlfd_drake.teacher), as
`entry(seed, html=, config=, validate=) -> (Demonstration, DemoReport)`.
The peg, lock and battery teachers play their phase script (script.py)
through a CompliantHand, the screw's plays its regrasp plan through a
PoseScriptHand (screw.py); both record with recorder.record. The fixture
is at its nominal pose; the seed varies the person. With `validate` (the
default) a recording that breaks a rule of validation.py raises
DemonstrationRejected instead of being returned.
"""

import importlib

import numpy as np

from screwlfd_drake.demonstrations.editing import truncate
from screwlfd_drake.errors import UserError
from screwlfd_drake.tasks import make_task, task_info
from screwlfd_drake.teacher import script as scripts
from screwlfd_drake.teacher.compliant_hand import CompliantHand
from screwlfd_drake.teacher.motion import Tremor
from screwlfd_drake.teacher.recorder import record
from screwlfd_drake.teacher.report import finish


def teacher(task_name):
    """The task's teacher entry point (see the module docstring)."""
    entry = task_info(task_name).teacher_script
    if not entry:
        raise UserError(f"task {task_name!r} has no teacher of its own")
    module, function = entry.split(":")
    return getattr(importlib.import_module(f"screwlfd_drake.teacher.{module}"), function)


def record_demonstration(task_name, seed=0, unfinished=None, html=None, config=None,
                         validate=True):
    """The task's teacher at `seed`: (Demonstration, DemoReport); `unfinished`
    keeps that fraction of the contact phase (the report is the whole run's)."""
    demo, report = teacher(task_name)(seed, html=html, config=config, validate=validate)
    return (truncate(demo, unfinished) if unfinished is not None else demo), report


def compliant_hand(task, script, seed):
    """make_hand(station) for recorder.record: `script(task, rng)`'s phases,
    played from the task's start pose with the seed's tremor."""
    def make(station):
        rng = np.random.default_rng(seed)
        return CompliantHand(script(task, rng), station.X_WO, task.X_OE_start(False), Tremor(rng))
    return make


def demonstrate_with_script(task_name, script, seed=0, html=None, config=None, validate=True):
    """A CompliantHand teacher: the task at its nominal pose, `script`'s phases."""
    task = make_task(task_name)
    recording = record(task, compliant_hand(task, script, seed), X_WO=task.default_object_pose(),
                       config=config, html=html)
    return finish(task, recording, seed, validate)


def demonstrate_peg(seed=0, html=None, config=None, validate=True):
    return demonstrate_with_script("peg", scripts.peg_script, seed, html, config, validate)


def demonstrate_lock(seed=0, html=None, config=None, validate=True):
    return demonstrate_with_script("lock", scripts.lock_script, seed, html, config, validate)
