"""Tasks: success checks on done and not-done states, the lock's latch, randomization."""

import numpy as np
import pytest
from pydrake.math import RigidTransform

from screwlfd_drake.errors import UserError
from screwlfd_drake.station.sim_station import build_sim_station
from screwlfd_drake.tasks import make_task
from screwlfd_drake.tasks.lock import FULL_DEPTH, OPEN_ANGLE, TIP_IN_K
from screwlfd_drake.tasks.lock_latch import LockLatch


def start_context(name, reverse):
    station = build_sim_station(make_task(name), reverse=reverse)
    context = station.diagram.CreateDefaultContext()
    station.set_initial_state(context)
    return station, station.plant_context(context)


@pytest.mark.parametrize("name", ["peg", "lock"])
def test_success_checks_on_start_and_done_states(name):
    station, pc = start_context(name, reverse=False)
    task, plant = station.task, station.plant
    assert not task.forward_success(plant, pc)        # forward start: nothing done yet
    station, pc = start_context(name, reverse=True)
    task, plant = station.task, station.plant
    assert task.forward_success(plant, pc)            # reverse start = forward goal
    assert not task.reverse_success(plant, pc)


def test_peg_depth_and_lock_angle_measures():
    station, pc = start_context("peg", reverse=True)
    assert station.task.depth(station.plant, pc) == pytest.approx(0.024, abs=1e-6)
    station, pc = start_context("lock", reverse=True)
    task, plant = station.task, station.plant
    assert task.angle(plant, pc) == pytest.approx(OPEN_ANGLE)
    assert task.key_depth(plant, pc) == pytest.approx(FULL_DEPTH, abs=1e-6)
    # Turned back but still inserted: not reverse success yet.
    plant.GetJointByName("lock_plug").set_angle(pc, 0.0)
    assert not task.reverse_success(plant, pc)
    assert not task.forward_success(plant, pc)


def _latch_output(depth, angle=0.7, rate=0.3):
    from pydrake.math import RotationMatrix
    from pydrake.multibody.plant import MultibodyPlant
    from pydrake.multibody.tree import SpatialInertia

    housing = RigidTransform([0.5, 0, 0.1])
    # The key's tip `depth` below the entrance, pointing down.
    X_WK = housing @ RigidTransform(RotationMatrix.MakeXRotation(np.pi), [0, 0, TIP_IN_K - depth])
    plant = MultibodyPlant(1e-3)
    inertia = SpatialInertia.SolidCubeWithDensity(1000.0, 0.01)
    housing_body = plant.AddRigidBody("housing", inertia)
    key = plant.AddRigidBody("key", inertia)
    plant.WeldFrames(plant.world_frame(), housing_body.body_frame(), housing)
    plant.Finalize()
    plant_context = plant.CreateDefaultContext()
    plant.SetFreeBodyPose(plant_context, key, X_WK)
    latch = LockLatch(plant, housing_body, key, [0, 0, TIP_IN_K], FULL_DEPTH - 0.001, kp=20.0,
                      spring=0.01)
    context = latch.CreateDefaultContext()
    latch.GetInputPort("plant_state").FixValue(context, plant.GetPositionsAndVelocities(plant_context))
    latch.GetInputPort("plug_state").FixValue(context, [angle, rate])
    return latch.get_output_port().Eval(context)


def test_latch_holds_the_plug_until_the_key_is_fully_in():
    np.testing.assert_allclose(_latch_output(depth=0.010, angle=0.01), [0.0, 0.0])
    np.testing.assert_allclose(_latch_output(depth=FULL_DEPTH - 0.002, angle=-0.02), [0.0, 0.0])
    # A plug left turned is not yanked shut: it springs back freely.
    out = _latch_output(depth=0.010, angle=0.7)
    assert 20.0 * (out[0] - 0.7) == pytest.approx(-0.01 * 0.7)
    # Fully in: the set point trails the plug, leaving only the weak spring.
    out = _latch_output(depth=FULL_DEPTH)
    assert out[1] == pytest.approx(0.3)
    assert 20.0 * (out[0] - 0.7) == pytest.approx(-0.01 * 0.7)


def test_randomize_is_seeded_and_small():
    task = make_task("peg")
    nominal = task.default_object_pose()
    a = task.randomize(np.random.default_rng(5))
    b = task.randomize(np.random.default_rng(5))
    c = task.randomize(np.random.default_rng(6))
    assert a.IsExactlyEqualTo(b) and not a.IsExactlyEqualTo(c)
    offsets = [task.randomize(np.random.default_rng(s)) for s in range(200)]
    d = np.array([np.linalg.norm((X.translation() - nominal.translation())[:2]) for X in offsets])
    angle = np.array([np.degrees(X.rotation().InvertAndCompose(nominal.rotation()).ToAngleAxis().angle())
                      for X in offsets])
    assert 0.001 < np.median(d) < 0.005 and d.max() < 0.015          # a few mm
    assert 0.5 < np.median(angle) < 3.0 and angle.max() < 8.0        # a few degrees
    assert all(X.translation()[2] == nominal.translation()[2] for X in offsets)


def test_wrench_limits_from_parameters():
    peg, lock = make_task("peg"), make_task("lock")
    ok = np.array([[0.1, 0.1, 0.2, 3.0, 1.0, -10.0]])
    assert peg.within_wrench_limits(ok) and lock.within_wrench_limits(ok)
    twist = np.array([[0.0, 0.0, 0.8, 0.0, 0.0, -5.0]])
    assert peg.within_wrench_limits(twist) and not lock.within_wrench_limits(twist, "lock_rotation")
    push = np.array([[0.0, 0.0, 0.0, 20.0, 0.0, -20.0]])
    assert not peg.within_wrench_limits(push)


def test_unknown_task_is_a_user_error():
    with pytest.raises(UserError, match="unknown task"):
        make_task("dishwasher")


def _pull_key(turn_back, pull):
    """Reverse start (plug open, key in); optionally turn back, then pull `pull` m up."""
    from pydrake.common.value import AbstractValue
    from pydrake.math import RotationMatrix
    from pydrake.systems.framework import DiagramBuilder, LeafSystem
    from pydrake.systems.primitives import LogVectorOutput
    from pydrake.trajectories import PiecewisePose
    from screwlfd_drake.station.cartesian_stage import make_pose_to_joint_stage
    from screwlfd_drake.station.sim_station import make_simulator

    task = make_task("lock")
    builder = DiagramBuilder()
    station = build_sim_station(task, reverse=True, builder=builder)
    stage, ik = make_pose_to_joint_stage(station.q0)
    builder.AddSystem(stage)
    X0 = station.X_WE0
    R = RotationMatrix.MakeZRotation(-OPEN_ANGLE) @ X0.rotation() if turn_back else X0.rotation()
    up = X0.translation() + [0, 0, pull]
    times = [0.0, 1.0, 1.3, 2.3] if turn_back else [0.0, 0.01, 0.3, 1.3]
    traj = PiecewisePose.MakeLinear(times, [X0, RigidTransform(R, X0.translation()),
                                            RigidTransform(R, X0.translation()), RigidTransform(R, up)])

    class Command(LeafSystem):
        def __init__(self):
            super().__init__()
            self.DeclareAbstractOutputPort("X", lambda: AbstractValue.Make(RigidTransform()),
                                           lambda c, o: o.set_value(traj.GetPose(c.get_time())))
    command = builder.AddSystem(Command())
    builder.Connect(command.get_output_port(), stage.GetInputPort("X_WE_command"))
    builder.Connect(stage.GetOutputPort("panda.position"), station.diagram.GetInputPort("panda.position"))
    log = LogVectorOutput(station.diagram.GetOutputPort("wrench_E_measured"), builder, 1e-3)
    simulator = make_simulator(builder.Build(), station)
    ik.SetPositions(ik.GetMyMutableContextFromRoot(simulator.get_mutable_context()), station.q0)
    simulator.AdvanceTo(times[-1])
    pc = station.plant_context(simulator.get_context())
    force = np.linalg.norm(log.FindLog(simulator.get_context()).data()[3:], axis=0)
    return task, station.plant, pc, force


def test_turned_key_is_held_by_the_ward():
    task, plant, pc, force = _pull_key(turn_back=False, pull=0.004)
    # Commanded 4 mm out, the turned key hooks under the ward within about
    # a millimetre and the arm's pull shows as a large reading.
    assert task.key_depth(plant, pc) > FULL_DEPTH - 0.002
    assert force.max() > 15.0


@pytest.mark.slow
def test_key_turned_back_comes_out():
    task, plant, pc, force = _pull_key(turn_back=True, pull=0.04)
    assert task.reverse_success(plant, pc)
    assert force.max() < 10.0


def test_peg_pulled_straight_out_is_reverse_success():
    from pydrake.common.value import AbstractValue
    from pydrake.systems.framework import DiagramBuilder, LeafSystem
    from pydrake.systems.primitives import LogVectorOutput
    from pydrake.trajectories import PiecewisePose
    from screwlfd_drake.station.cartesian_stage import make_pose_to_joint_stage
    from screwlfd_drake.station.sim_station import make_simulator

    task = make_task("peg")
    builder = DiagramBuilder()
    station = build_sim_station(task, reverse=True, builder=builder)
    stage, ik = make_pose_to_joint_stage(station.q0)
    builder.AddSystem(stage)
    X0 = station.X_WE0
    traj = PiecewisePose.MakeLinear([0.0, 1.5], [X0, RigidTransform(X0.rotation(),
                                                                    X0.translation() + [0, 0, 0.04])])

    class Command(LeafSystem):
        def __init__(self):
            super().__init__()
            self.DeclareAbstractOutputPort("X", lambda: AbstractValue.Make(RigidTransform()),
                                           lambda c, o: o.set_value(traj.GetPose(c.get_time())))
    command = builder.AddSystem(Command())
    builder.Connect(command.get_output_port(), stage.GetInputPort("X_WE_command"))
    builder.Connect(stage.GetOutputPort("panda.position"), station.diagram.GetInputPort("panda.position"))
    log = LogVectorOutput(station.diagram.GetOutputPort("wrench_E_measured"), builder, 1e-3)
    simulator = make_simulator(builder.Build(), station)
    ik.SetPositions(ik.GetMyMutableContextFromRoot(simulator.get_mutable_context()), station.q0)
    pc = station.plant_context(simulator.get_context())
    assert not task.reverse_success(station.plant, pc)
    simulator.AdvanceTo(1.6)
    assert task.reverse_success(station.plant, pc)
    assert task.within_wrench_limits(log.FindLog(simulator.get_context()).data().T)
