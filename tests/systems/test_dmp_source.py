import math

import numpy as np
import pytest
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.common.eigen_geometry import Quaternion

from screwlfd_drake.systems.dmp_source import DmpSource
from tests.systems.helpers import advance_ticks, pose, simulator_for, value


class FakeDmp:
    """Test double with the learning.dmp API: moves at 0.1 m/s along x."""

    duration = 0.5

    def initial_state(self, p0, quat0):
        return np.concatenate([p0, quat0])

    def step(self, state, dt, goal_p=None, goal_quat=None, tau=None):
        out = np.array(state)
        out[0] += 0.1 * dt
        return out

    def pose(self, state):
        q = Quaternion(state[3:7] / np.linalg.norm(state[3:7]))
        return RigidTransform(RotationMatrix(q), state[:3])


def make():
    system = DmpSource(FakeDmp())
    simulator, context = simulator_for(system)
    enable = system.GetInputPort("enable")
    enable.FixValue(context, [1])
    start = pose((0.0, 0.3, 0.0), (0.2, 0.1, 0.5))
    system.GetInputPort("X_WE_start").FixValue(context, start)
    return system, simulator, context, enable, start


def desired(system, context):
    return system.GetOutputPort("X_WE_desired").Eval(context)


def test_starts_at_the_start_pose_and_steps_each_tick():
    system, simulator, context, _, start = make()
    advance_ticks(simulator, 1)
    assert np.allclose(desired(system, context).GetAsMatrix4(), start.GetAsMatrix4())
    advance_ticks(simulator, 100)
    assert desired(system, context).translation()[0] == pytest.approx(0.2 + 0.1 * 0.1)
    assert np.allclose(desired(system, context).rotation().matrix(), start.rotation().matrix())


def test_done_after_the_duration():
    system, simulator, context, _, _ = make()
    advance_ticks(simulator, 500)
    assert value(system, context, "done") == 0.0
    advance_ticks(simulator, 1)
    assert value(system, context, "done") == 1.0


def test_disable_holds_and_reenable_restarts_from_the_new_start():
    system, simulator, context, enable, _ = make()
    advance_ticks(simulator, 50)
    held = desired(system, context).translation().copy()
    enable.FixValue(context, [0])
    advance_ticks(simulator, 50)
    assert np.array_equal(desired(system, context).translation(), held)
    new_start = pose(p=(1.0, 1.0, 1.0))
    system.GetInputPort("X_WE_start").FixValue(context, new_start)
    enable.FixValue(context, [1])
    advance_ticks(simulator, 1)
    assert np.allclose(desired(system, context).translation(), [1.0, 1.0, 1.0])
    assert value(system, context, "done") == 0.0


def test_guarded_approach_continues_along_the_axis_after_the_dmp():
    system = DmpSource(FakeDmp(), approach_axis_E=(0, 0, 2.0), approach_speed_m_s=0.01,
                       approach_max_m=0.003)
    simulator, context = simulator_for(system)
    system.GetInputPort("enable").FixValue(context, [1])
    start = pose((0.0, 0.3, 0.0), (0.2, 0.1, 0.5))
    system.GetInputPort("X_WE_start").FixValue(context, start)
    advance_ticks(simulator, 501)  # the DMP's 0.5 s
    end = RigidTransform(desired(system, context))  # a copy: the port's value is reused
    advance_ticks(simulator, 100)  # 1 mm further along E's z
    X = desired(system, context)
    z_E = start.rotation().matrix()[:, 2]
    assert np.allclose(X.translation(), end.translation() + 0.1 * 0.1 * np.array([1, 0, 0]) + 0.001 * z_E)
    assert value(system, context, "done") == 0.0
    advance_ticks(simulator, 300)
    assert value(system, context, "done") == 1.0


def test_with_the_learned_cartesian_dmp():
    from screwlfd_drake.learning.dmp import CartesianDmp
    t = np.linspace(0.0, 1.0, 1001)
    p = np.outer(t, [0.0, 0.0, -0.1]) + [0.3, 0.0, 0.4]
    quat = np.tile([0.0, 1.0, 0.0, 0.0], (len(t), 1))
    dmp = CartesianDmp.learn(t, p, quat)
    system = DmpSource(dmp)
    simulator, context = simulator_for(system)
    system.GetInputPort("enable").FixValue(context, [1])
    start = pose((math.pi, 0.0, 0.0), (0.3, 0.0, 0.4))
    system.GetInputPort("X_WE_start").FixValue(context, start)
    advance_ticks(simulator, 1001)
    assert value(system, context, "done") == 1.0
    assert np.allclose(desired(system, context).translation(), [0.3, 0.0, 0.3], atol=2e-3)
