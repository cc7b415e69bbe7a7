"""The screw fixture: thread kinematics, stops, friction, success checks."""

import numpy as np
import pytest
from pydrake.math import RigidTransform
from pydrake.multibody.plant import MultibodyPlant

from screwlfd_drake.tasks.screw_fixture import (HOLE_SIDE, PITCH_M, SHANK_RADIUS,
                                           TIGHT_TOLERANCE_RAD, add_screw_fixture)
from screwlfd_drake.tasks.stand_scenarios import run_screw_on_stand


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


def _compliant_on_its_own(threads_remaining, force_W=(0, 0, 0), torque_W=(0, 0, 0)):
    """The compliant fixture alone, a constant wrench on the screw; (plant, fixture, simulator)."""
    from pydrake.common.value import AbstractValue
    from pydrake.multibody.math import SpatialForce
    from pydrake.multibody.plant import (AddMultibodyPlant, ExternallyAppliedSpatialForce,
                                         MultibodyPlantConfig)
    from pydrake.systems.analysis import Simulator
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import ConstantValueSource

    from screwlfd_drake.tasks.screw_fixture import ThreadCompliance
    builder = DiagramBuilder()
    plant, _ = AddMultibodyPlant(MultibodyPlantConfig(time_step=1e-3), builder)
    fixture = add_screw_fixture(plant, threads_remaining=threads_remaining,
                                compliance=ThreadCompliance())
    plant.Finalize()
    fixture.add_engagement(builder, plant)
    push = ExternallyAppliedSpatialForce()
    push.body_index = fixture.screw.index()
    push.F_Bq_W = SpatialForce(np.array(torque_W, float), np.array(force_W, float))
    source = builder.AddSystem(ConstantValueSource(AbstractValue.Make([push])))
    builder.Connect(source.get_output_port(), plant.get_applied_spatial_force_input_port())
    return plant, fixture, Simulator(builder.Build())


def _screw_position(plant, fixture, simulator):
    pc = plant.GetMyContextFromRoot(simulator.get_context())
    return plant.EvalBodyPoseInWorld(pc, fixture.screw).translation()


def test_compliant_thread_gives_a_little_while_engaged():
    plant, fixture, simulator = _compliant_on_its_own(2.0, force_W=(1.0, 0, 0))
    simulator.AdvanceTo(0.2)
    # 1 N against the 3e4 N/m play: about 0.03 mm.
    assert 0.01e-3 < _screw_position(plant, fixture, simulator)[0] < 0.06e-3


def test_past_the_last_thread_the_screw_slides_freely():
    plant, fixture, simulator = _compliant_on_its_own(4.0, force_W=(0.2, 0, 0))
    simulator.AdvanceTo(0.1)
    # 0.2 N on the free screw (0.01 kg, drag 1 Ns/m): millimetres in 0.1 s.
    assert _screw_position(plant, fixture, simulator)[0] > 1e-3
    # Its weight on the crest turns it back into the thread by a hair only.
    assert fixture.engagement(fixture.angle(plant, plant.GetMyContextFromRoot(
        simulator.get_context()))) < 0.01


def test_past_the_last_thread_the_screw_turns_freely_and_rests_on_the_crest():
    # 0.005 N m loosening (about -z): the thread's friction (0.2 N m s) would
    # allow 0.025 rad/s, the free screw's (0.0002) 1000 times that.
    plant, fixture, simulator = _compliant_on_its_own(4.0, torque_W=(0, 0, 0.005))
    start = _screw_position(plant, fixture, simulator)[2]
    simulator.AdvanceTo(0.5)
    pc = plant.GetMyContextFromRoot(simulator.get_context())
    assert fixture.angle(plant, pc) < fixture.loose_angle - 0.3
    # Not fallen into the hole: held by the crest within its drop.
    height = _screw_position(plant, fixture, simulator)[2]
    assert height > start - fixture.compliance.crest_drop_m - 1e-4


def test_thread_engagement_scales_the_play_springs_by_the_desired_state():
    from pydrake.multibody.tree import PdControllerGains

    from screwlfd_drake.tasks.screw_fixture import RELEASE_FADE_RAD
    from screwlfd_drake.tasks.thread_engagement import ThreadEngagement
    plant = MultibodyPlant(0.001)
    fixture = add_screw_fixture(plant, threads_remaining=2.0)
    plant.Finalize()
    start = fixture.thread.position_start()
    system = ThreadEngagement(plant, [fixture.thread], [PdControllerGains(p=0.0, d=0.2)], [True],
                              [0.002], lambda x: fixture.engagement(x[start]))
    assert system.GetOutputPort("actuation").size() == 1
    context = system.CreateDefaultContext()
    context.SetDiscreteState([0.4])        # the last step's speed
    u = 2 * 0.5 - 0.4 - 0.002 / 0.2 * 0.5  # predicted from the last two, less the drag
    for past_the_end, a in [(-RELEASE_FADE_RAD, 1.0), (1.0, 0.0), (-0.5 * RELEASE_FADE_RAD, 0.5)]:
        x = np.zeros(plant.num_multibody_states())
        q = fixture.loose_angle - past_the_end
        x[start], x[plant.num_positions() + fixture.thread.velocity_start()] = q, 0.5
        system.get_input_port().FixValue(context, x)
        np.testing.assert_allclose(system.GetOutputPort("desired_state").Eval(context),
                                   [(1 - a) * (q + 1e-3 * u), (1 - a) * u])


def test_thread_engagement_releases_the_joint_friction_by_actuation():
    from screwlfd_drake.tasks.screw_fixture import RELEASE_FADE_RAD
    from screwlfd_drake.tasks.thread_engagement import ThreadEngagement
    plant = MultibodyPlant(0.001)
    fixture = add_screw_fixture(plant, threads_remaining=2.0)
    plant.Finalize()
    start = fixture.thread.position_start()
    system = ThreadEngagement(plant, [fixture.thread], [None], [False], [0.0],
                              lambda x: fixture.engagement(x[start]), friction=(0, 0.2, 0.0002))
    context = system.CreateDefaultContext()
    for past_the_end, a in [(-RELEASE_FADE_RAD, 1.0), (1.0, 0.0), (-0.5 * RELEASE_FADE_RAD, 0.5)]:
        x = np.zeros(plant.num_multibody_states())
        x[start] = fixture.loose_angle - past_the_end
        x[plant.num_positions() + fixture.thread.velocity_start()] = -0.3
        system.get_input_port().FixValue(context, x)
        np.testing.assert_allclose(system.GetOutputPort("actuation").Eval(context),
                                   [(1 - a) * (0.2 - 0.0002) * -0.3])
        np.testing.assert_array_equal(system.GetOutputPort("desired_state").Eval(context), [0, 0])


def test_rigid_and_compliant_threads_differ_only_past_the_last_thread():
    from screwlfd_drake.tasks.screw_fixture import RELEASE_FADE_RAD, ThreadCompliance
    plant = MultibodyPlant(0.001)
    fixture = add_screw_fixture(plant, threads_remaining=2.0, compliance=ThreadCompliance())
    plant.Finalize()
    assert fixture.thread.position_upper_limits()[0] == 0.0
    assert fixture.thread.position_lower_limits()[0] == -np.inf
    assert fixture.engagement(fixture.loose_angle + RELEASE_FADE_RAD) == 1.0
    assert fixture.engagement(fixture.loose_angle + 0.5 * RELEASE_FADE_RAD) == pytest.approx(0.5)
    assert fixture.engagement(fixture.loose_angle - 1.0) == 0.0
