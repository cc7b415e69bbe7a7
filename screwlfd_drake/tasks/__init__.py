"""Tasks: fixtures, held object, randomization and success checks (see base.Task).

`make_task(name)` returns a fresh task; new tasks register in TASKS.
"""

from screwlfd_drake.errors import UserError


def _peg():
    from screwlfd_drake.tasks.peg import PegTask
    return PegTask()


def _lock():
    from screwlfd_drake.tasks.lock import LockTask
    return LockTask()


def _battery():
    from screwlfd_drake.tasks.battery import BatteryTask
    return BatteryTask()


def _screw():
    from screwlfd_drake.tasks.screw import ScrewTask
    return ScrewTask()


TASKS = {"peg": _peg, "lock": _lock, "battery": _battery, "screw": _screw}


def make_task(name):
    try:
        return TASKS[name]()
    except KeyError:
        raise UserError(f"unknown task {name!r} (known: {', '.join(sorted(TASKS))})") from None
