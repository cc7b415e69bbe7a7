"""Screw trials on the simulated station, forward and reverse.

Fast: what a screw trial needs before it moves (the skill starts in the
contact phase, the station starts grasping the threaded screw). Slow: the
full trials, from a complete and an unfinished bundled demonstration
(seed 0), against the seeded fixture error of randomization seed 1.

Known failures are marked `xfail(strict=True)` with the measured reason, as
in tests/test_trials.py: they fail the suite once they start passing, so
the mark goes with the fix (issue 5).
"""

import numpy as np
import pytest

from screwlfd_drake.trial.diagram import build_diagram
from screwlfd_drake.trial.skill_source import learn_experiment_skill
from screwlfd_drake.trial.run import run_trial
from pydrake.systems.analysis import Simulator
from screwlfd_drake.systems.modes import SkillMode
from tests import trial_helpers
from tests.trial_helpers import experiment


@pytest.fixture(scope="module")
def screw_skill():
    return learn_experiment_skill(experiment("screw", "forward"))


def test_screw_skill_starts_in_the_contact_phase(screw_skill):
    # The bundled demonstration starts grasped but presses only after ~0.5 s,
    # so learning alone finds a short free-space part and a "blocked" approach.
    assert screw_skill.forward_dmp is None and screw_skill.reverse_dmp is None
    assert not screw_skill.needs_alignment
    assert [p.kind for p in screw_skill.primitives] == ["screw"]


@pytest.mark.parametrize("direction", ["forward", "reverse"])
def test_screw_trial_starts_grasped_and_turns_at_once(screw_skill, direction):
    td = build_diagram(experiment("screw", direction), screw_skill)
    simulator = Simulator(td.diagram)
    td.initialize(simulator)
    context = simulator.get_mutable_context()
    station, plant = td.station.sim, td.station.sim.plant
    pc = station.plant_context(context)
    (grasp,) = station.grasp.active(pc)
    X_EH = plant.CalcRelativeTransform(pc, station.panda.frame_E, grasp.body.body_frame())
    np.testing.assert_allclose((grasp.X_EH.inverse() @ X_EH).GetAsMatrix4(), np.eye(4), atol=1e-4)
    fixture = station.task.fixture
    start = fixture.threads_remaining(plant, pc)
    assert start == pytest.approx(station.task.start_threads(direction == "reverse"))
    if direction == "forward":
        assert 1.0 <= start <= 3.0
    simulator.AdvanceTo(0.005)
    controller_context = td.controller.GetMyContextFromRoot(context)
    assert td.controller.GetOutputPort("mode").Eval(controller_context)[0] == SkillMode.PRIMITIVE


def test_screw_turns_in_its_thread_without_tripping_the_limits(screw_skill):
    # A rigid thread closes the admittance loop over a rigid constraint (it
    # tripped within 0.08 s); the thread's play (ThreadCompliance) is what
    # lets the grasped screw turn.
    td = build_diagram(experiment("screw", "forward"), screw_skill)
    simulator = Simulator(td.diagram)
    td.initialize(simulator)
    context = simulator.get_mutable_context()
    simulator.AdvanceTo(0.3)
    controller_context = td.controller.GetMyContextFromRoot(context)
    assert td.controller.GetOutputPort("mode").Eval(controller_context)[0] == SkillMode.PRIMITIVE
    assert td.controller.GetOutputPort("theta").Eval(controller_context)[0] > 0.05
    wrench = td.loggers["wrench_E"].FindLog(context).data()
    assert np.max(np.linalg.norm(wrench[3:], axis=0)) < 5.0


def test_screw_reverse_releases_once_the_last_thread_lets_go(screw_skill, monkeypatch):
    # Started a few degrees before the loose end (fixtures/screw.py): the
    # thread lets go, the release probe reads the free screw and the
    # reverse skill ends released, backed out.
    from screwlfd_drake.trial import diagram
    from screwlfd_drake.tasks.screw import ENGAGED_TURNS, ScrewTask
    monkeypatch.setattr(diagram, "make_task", lambda name: ScrewTask(
        reverse_threads_remaining=ENGAGED_TURNS - 0.05))
    e = experiment("screw", "reverse")
    e.simulation.duration_s = e.controller.supervisor.timeout_s = 8.0
    result = run_trial(e, screw_skill)
    assert result.success, f"{result.reason} after {result.duration_s:.2f} s"
    assert result.reason == "completed" and result.duration_s < 5.0


def test_screw_forward_stalls_at_the_tightening_stop(screw_skill, monkeypatch):
    # Started 0.15 turns from the stop: the stop must hold the screw firmly
    # enough for progress to stall (a PD damper as thread friction, or a
    # light nut, let it creep through at ~0.03 rad/s and the trial timed out).
    from screwlfd_drake.trial import diagram
    from screwlfd_drake.tasks.base import Task
    from screwlfd_drake.tasks.screw import ScrewTask

    class NearTheStop(ScrewTask):
        def randomize(self, rng, scale=1.0):
            X_WO = Task.randomize(self, rng, scale)
            self.threads_remaining = 0.15
            return X_WO
    monkeypatch.setattr(diagram, "make_task", lambda name: NearTheStop())
    e = experiment("screw", "forward")
    e.simulation.duration_s = e.controller.supervisor.timeout_s = 8.0
    result = run_trial(e, screw_skill)
    assert result.success, f"{result.reason} after {result.duration_s:.2f} s"
    assert result.duration_s < 6.0


def turned(result):
    """The screw's accumulated progress: theta restarts at every regrasp, so
    sum each grasped segment's peak."""
    log = result.log
    grasped = log["mode"] == SkillMode.PRIMITIVE
    starts = np.flatnonzero(grasped & ~np.r_[False, grasped[:-1]])
    ends = np.flatnonzero(grasped & ~np.r_[grasped[1:], False])
    return sum(float(np.max(np.abs(log["theta"][a:b + 1]))) for a, b in zip(starts, ends))


def check_screw(result, unfinished):
    print(f"diff_ik {trial_helpers.DIFF_IK or 'as in the YAML'}: {result.summary()}; "
          f"turned {turned(result):.3f} rad")
    assert result.success, f"{result.reason} after {result.duration_s:.2f} s"
    if unfinished < 1.0:
        assert turned(result) > result.theta_demonstrated[0]


@pytest.mark.slow
@pytest.mark.parametrize("direction", ["forward", "reverse"])
@pytest.mark.parametrize("unfinished", [1.0, 0.6])
def test_screw_trial(direction, unfinished):
    check_screw(run_trial(experiment("screw", direction, unfinished)), unfinished)
