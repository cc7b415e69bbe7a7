import math

import numpy as np
import pytest
from pydrake.math import RigidTransform, RotationMatrix

from screwlfd_drake.controller.config import CartesianAdmittanceConfig
from screwlfd_drake.systems.cartesian_admittance import CartesianAdmittance
from screwlfd_drake.systems.modes import AdmittanceMode
from tests.systems.helpers import advance_ticks, pose, simulator_for, value, wrench

CONFIG = CartesianAdmittanceConfig()
X_WD = pose((0.1, 0.2, -0.3), (0.4, 0.0, 0.3))


def make(w):
    system = CartesianAdmittance(CONFIG)
    simulator, context = simulator_for(system)
    system.GetInputPort("wrench_E").FixValue(context, w)
    system.GetInputPort("X_WE_desired").FixValue(context, X_WD)
    system.GetInputPort("mode").FixValue(context, [AdmittanceMode.ACTIVE])
    return system, simulator, context


def step_response(M, B, K, F, t):
    """x(t) of M x'' + B x' + K x = F from rest, overdamped (B^2 > 4 M K)."""
    root = math.sqrt(B * B - 4 * M * K)
    r1, r2 = (-B + root) / (2 * M), (-B - root) / (2 * M)
    return F / K * (1 + (r2 * math.exp(r1 * t) - r1 * math.exp(r2 * t)) / (r1 - r2))


@pytest.mark.parametrize("axis, w", [
    (1, wrench(force=(0.0, 2.0, 0.0))),     # y translation, 2 mm steady state
    (5, wrench(torque=(0.0, 0.0, 0.2))),    # z rotation, 0.05 rad steady state
])
def test_step_response_matches_the_analytic_second_order_response(axis, w):
    system, simulator, context = make(w)
    M, B, K = CONFIG.M_diag[axis], CONFIG.B_diag[axis], CONFIG.K_diag[axis]
    F = w[axis + 3] if axis < 3 else w[axis - 3]
    # Semi-implicit Euler at 1 ms lags the continuous response by O(dt):
    # within 2 % of the steady state once the fast root has decayed.
    for t in (0.05, 0.1, 0.3, 1.0, 3.0):
        advance_ticks(simulator, round((t - context.get_time()) * 1000))
        x = value(system, context, "correction")
        assert x[axis] == pytest.approx(step_response(M, B, K, F, t), abs=0.02 * F / K)
        assert np.count_nonzero(x) == 1
    advance_ticks(simulator, 5000)
    # At t = 8 s the slow rotational root (-1.36 /s) leaves 2e-5 of the step.
    assert value(system, context, "correction")[axis] == pytest.approx(F / K, rel=1e-4)


def test_correction_is_clamped_per_axis():
    system, simulator, context = make(wrench((0.0, -5.0, 0.0), (0.0, 0.0, 20.0)))
    advance_ticks(simulator, 3000)
    x = value(system, context, "correction")
    assert x[2] == pytest.approx(0.004)
    assert x[4] == pytest.approx(-0.1)


def test_command_applies_the_correction_in_the_desired_frame():
    system, simulator, context = make(wrench((0.0, 0.0, 0.1), (1.0, 0.0, 0.0)))
    advance_ticks(simulator, 2000)
    x = value(system, context, "correction")
    expected = X_WD @ RigidTransform(RotationMatrix.MakeZRotation(x[5]), x[:3])
    command = system.GetOutputPort("X_WE_command").Eval(context)
    assert np.allclose(command.GetAsMatrix4(), expected.GetAsMatrix4(), atol=1e-12)


def test_frozen_keeps_and_reset_clears_the_correction():
    system, simulator, context = make(wrench(force=(2.0, 0.0, 0.0)))
    advance_ticks(simulator, 200)
    held = value(system, context, "correction")
    system.GetInputPort("mode").FixValue(context, [AdmittanceMode.FROZEN])
    advance_ticks(simulator, 200)
    assert np.array_equal(value(system, context, "correction"), held)
    system.GetInputPort("mode").FixValue(context, [AdmittanceMode.RESET])
    advance_ticks(simulator, 1)
    assert not value(system, context, "correction").any()
