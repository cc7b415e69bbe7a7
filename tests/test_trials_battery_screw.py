"""Battery and screw trials on the simulated station, forward and reverse.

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

from screwlfd_drake.experiment import build_diagram, learn_experiment_skill, run_trial
from screwlfd_drake.experiment_config import load_experiment
from screwlfd_drake.paths import EXPERIMENTS_DIR
from screwlfd_drake.station.sim_station import make_simulator
from screwlfd_drake.systems.modes import SkillMode


def experiment(task, direction, unfinished=1.0, seed=1):
    e = load_experiment(EXPERIMENTS_DIR / f"{task}_{direction}.yaml")
    e.demonstration.unfinished = unfinished
    e.randomization_seed = seed
    return e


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
    simulator = make_simulator(td.diagram, td.station)
    context = simulator.get_mutable_context()
    td.ik.SetPositions(td.ik.GetMyMutableContextFromRoot(context), td.station.q0)
    station, plant = td.station, td.station.plant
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


def check(result, unfinished):
    assert result.success, f"{result.reason} after {result.duration_s:.2f} s"
    if unfinished < 1.0:
        assert result.theta_reached[-1] > result.theta_demonstrated[-1]


_SCREW_LOOP = ("the 6D admittance (paper's M, B, K) against the grasped screw on its rigid "
               "thread oscillates (~80 Hz, growing) from the first tick, even with the "
               "primitive standing still, and trips the wrench limit after ~0.05 s: the "
               "same admittance / lagging joint control loop as peg forward")


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason=_SCREW_LOOP)
@pytest.mark.parametrize("direction", ["forward", "reverse"])
@pytest.mark.parametrize("unfinished", [1.0, 0.6])
def test_screw_trial(direction, unfinished):
    check(run_trial(experiment("screw", direction, unfinished)), unfinished)


def test_regrasp_closes_only_after_the_rewound_hand_settled():
    from tests.systems.test_skill_supervisor import Harness
    from screwlfd_drake.controller_config import RegraspConfig
    rg = RegraspConfig(enabled=True, rotate_speed_rad_s=1.0, open_duration_s=0.1,
                       close_duration_s=0.1, settle_duration_s=0.3)
    h = Harness("forward", n=1, regrasp=rg)
    h.tick(2)
    h.pulse("contact")
    h.tick(2)
    h.set("rotation", np.radians(91.0))
    h.tick()
    h.set("rotation", 0.0)
    ticks = 0
    while h.mode() != SkillMode.REGRASP_ROTATE and ticks < 500:
        h.tick()
        ticks += 1
    ticks = 0
    while h.mode() != SkillMode.REGRASP_CLOSE and ticks < 3000:
        h.tick()
        ticks += 1
        if ticks == 1600:  # rewound (pi / 2 at 1 rad/s), still open
            assert h.out("rewind_angle") == pytest.approx(np.pi / 2)
            assert h.out("hand.command") == 0.0
    assert 1870 <= ticks <= 1873  # pi / 2 s of rewind + 0.3 s settle
