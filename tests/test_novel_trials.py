"""Full novel-object trials on the simulated station (slow): each task's skill
learned from its ORIGINAL task's bundled demonstration (seed 0, complete),
moved onto the novel fixture's nominal pose, run (forward, and the M10
reverse) against the seeded fixture error of randomization seed 1, and the
14500 at seed 5, where it first rests on the rim
(experiments/novel_*.yaml).

Known failures are marked `xfail(strict=True)` with the measured reason.
"""

import pytest

from screwlfd_drake.trial.run import run_trial
from tests.trial_helpers import check, experiment

CASES = [
    ("novel_peg", "forward", None),
    ("novel_battery", "forward", None),
    ("novel_lock", "forward", None),
    # At (0.55, 0.10) the admittance bounces at the stop; the window stall
    # rule ends it (decisions E16): completed in 77.5 s and 78.3 s.
    ("novel_screw", "forward", None),
    ("novel_screw_pitch", "forward", None),
    # The free M10 read the thread's share of its weight, absorbed by a
    # closed-hand tare, as load, and was never released (decisions S7):
    # completed in 189.9 s since.
    ("novel_screw", "reverse", None),
]


@pytest.mark.slow
@pytest.mark.parametrize("task, direction", [
    pytest.param(t, d, id=f"{t}-{d}", marks=[pytest.mark.xfail(strict=True, reason=why)] if why else [])
    for t, d, why in CASES])
def test_novel_object_trial(task, direction):
    check(run_trial(experiment(task, direction)), 1.0)


@pytest.mark.slow
def test_a_cell_set_down_on_the_rim_is_probed_and_found_in_the_cavity():
    # Fixture seed 5: the 14500 first rests on the bed's rim, at the 18650's
    # demonstrated depth; E5 took it for the floor and timed out, the probe
    # refutes it (decisions E24): completed in 27.6 s (36.9 s with the
    # closed-face cell of decisions F4b, in report/novel_objects).
    check(run_trial(experiment("novel_battery", "forward", seed=5)), 1.0)


def _near_the_stop(name, xy):
    """A screw task of `name` at (x, y), started 0.15 turns from its stop."""
    from pydrake.math import RigidTransform

    from screwlfd_drake.tasks import make_task
    from screwlfd_drake.tasks.base import Task

    class NearTheStop(type(make_task(name))):
        def default_object_pose(self):
            return RigidTransform([xy[0], xy[1], 0.1])

        def randomize(self, rng, scale=1.0):
            X_WO = Task.randomize(self, rng, scale)
            self.threads_remaining = 0.15
            return X_WO
    return NearTheStop()


@pytest.mark.slow
@pytest.mark.parametrize("name, xy", [
    ("novel_screw", (0.5, 0.10)), ("novel_screw_pitch", (0.5, 0.10)), ("screw", (0.55, 0.10))])
def test_screw_stalls_at_its_stop_by_the_place_not_the_size(name, xy, monkeypatch):
    """Started 0.15 turns from the stop (as tests/test_trials_screw.py): the
    M10 and M6 stall at (0.5, 0.10) in 4.5 s; at 0.55 m the M8's progress
    bounces at the stop and the window stall rule ends it (4.93 s)."""
    from screwlfd_drake.trial import diagram
    monkeypatch.setattr(diagram, "make_task", lambda _: _near_the_stop(name, xy))
    e = experiment(name, "forward")
    e.simulation.duration_s = e.controller.supervisor.timeout_s = 8.0
    result = run_trial(e)
    assert result.success, f"{result.reason} after {result.duration_s:.2f} s"
