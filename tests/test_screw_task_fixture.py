"""The screw fixture: thread kinematics, stops, friction, success checks."""

import numpy as np
import pytest
from pydrake.math import RigidTransform
from pydrake.multibody.plant import MultibodyPlant

from screwlfd_drake.fixtures.screw import (HOLE_SIDE, PITCH_M, SHANK_RADIUS,
                                           TIGHT_TOLERANCE_RAD, add_screw_fixture)
from screwlfd_drake.fixtures.stand_scenarios import run_screw_on_stand


@pytest.fixture(scope="module")
def built():
    plant = MultibodyPlant(0.001)
    fixture = add_screw_fixture(plant, RigidTransform([0.3, 0.2, 0.1]), threads_remaining=2.0)
    plant.Finalize()
    return plant, fixture


def test_thread_is_an_m8_coarse_screw_joint_with_clearance(built):
    plant, fixture = built
    assert type(fixture.thread).__name__ == "ScrewJoint"
    assert fixture.pitch == pytest.approx(0.00125) == PITCH_M
    assert HOLE_SIDE - 2 * SHANK_RADIUS == pytest.approx(0.001)
    assert fixture.thread.position_upper_limits()[0] == 0.0
    assert fixture.thread.position_lower_limits()[0] == pytest.approx(fixture.loose_angle)


def test_threads_remaining_sets_the_head_height_along_the_helix(built):
    plant, fixture = built
    context = plant.CreateDefaultContext()
    assert fixture.threads_remaining(plant, context) == pytest.approx(2.0)
    for turns in (0.0, 1.0, 1.25, 3.0):
        fixture.set_threads_remaining(plant, context, turns)
        assert fixture.head_height(plant, context) == pytest.approx(turns * fixture.pitch)
    with pytest.raises(ValueError):
        fixture.set_threads_remaining(plant, context, fixture.engaged_turns + 0.5)


def test_success_checks_on_states(built):
    plant, fixture = built
    context = plant.CreateDefaultContext()
    cases = [(0.0, True, False), (0.5 * TIGHT_TOLERANCE_RAD / (2 * np.pi), True, False),
             (0.1, False, False), (2.0, False, False),
             (fixture.engaged_turns - 0.02, False, True), (fixture.engaged_turns, False, True)]
    for turns, tight, loose in cases:
        fixture.set_threads_remaining(plant, context, turns)
        assert fixture.tightened(plant, context) == tight, turns
        assert fixture.backed_out(plant, context) == loose, turns


def test_turning_drives_the_screw_to_its_stop_and_it_holds():
    log = run_screw_on_stand(threads_remaining=2.0)
    remaining = log["threads_remaining"]
    assert remaining[0] < 2.0 and not log["tightened"][0]
    assert log["tightened"][-1]
    # The hand was commanded 10 degrees past the stop: the stop holds.
    assert remaining.min() > -0.002
    # Viscous thread friction while turning: torque = damping * rate (tightening is negative).
    damping = 0.2
    turning = (remaining > 0.2) & (remaining < 1.8)
    torque = np.median(log["torque"][turning])
    assert torque == pytest.approx(-damping * abs(log.values["commanded_rate_rad_s"]), rel=0.15)
    # At the stop the torque the hand applies rises well above running torque.
    assert log["torque"][-1] < 3 * torque


def test_backing_out_reaches_the_final_thread():
    log = run_screw_on_stand(threads_remaining=1.0, turns=-3.1, turn_rate_rev_s=1.0)
    assert not log["backed_out"][0] and log["backed_out"][-1]
    assert log["threads_remaining"][-1] == pytest.approx(4.0, abs=0.01)
