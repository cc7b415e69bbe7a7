import math

import numpy as np
import pytest

from screwlfd_drake.controller.config import ReleaseProbingConfig
from screwlfd_drake.systems.release_prober import ReleaseProber, orthonormal_pair
from tests.systems.helpers import advance_ticks, pose, simulator_for, value

CONFIG = ReleaseProbingConfig(period_s=1.0, window_s=0.5, radius_m=0.0005, frequency_hz=4.0,
                              load_threshold=0.5)
S = np.array([0.0, 0.6, 0.8])
NOMINAL = pose((0.2, 0.0, 0.4), (0.3, 0.2, 0.1))


def make(load):
    system = ReleaseProber(CONFIG)
    simulator, context = simulator_for(system)
    fix = {n: system.GetInputPort(n) for n in
           ("load", "axis_E", "X_WE_nominal", "primitive_epoch", "enable")}
    fix["load"].FixValue(context, [load])
    fix["axis_E"].FixValue(context, np.concatenate([S, np.zeros(3)]))
    fix["X_WE_nominal"].FixValue(context, NOMINAL)
    fix["primitive_epoch"].FixValue(context, [1])
    fix["enable"].FixValue(context, [1])
    advance_ticks(simulator, 1)  # starts the schedule
    return system, simulator, context, fix


def test_low_load_is_released_at_the_end_of_the_first_probe():
    system, simulator, context, _ = make(load=-0.2)  # |L| counts
    advance_ticks(simulator, 999)
    assert value(system, context, "released") == 0.0
    assert math.isnan(value(system, context, "median_load"))
    advance_ticks(simulator, 1)
    assert value(system, context, "released") == 1.0
    assert value(system, context, "median_load") == pytest.approx(0.2)


def test_high_load_is_not_released():
    system, simulator, context, _ = make(load=2.0)
    advance_ticks(simulator, 3000)
    assert value(system, context, "released") == 0.0
    assert value(system, context, "median_load") == pytest.approx(2.0)


def test_the_median_ignores_a_short_burst():
    system, simulator, context, fix = make(load=0.1)
    advance_ticks(simulator, 500)
    fix["load"].FixValue(context, [9.0])  # 40 % of the window
    advance_ticks(simulator, 200)
    fix["load"].FixValue(context, [0.1])
    advance_ticks(simulator, 300)
    assert value(system, context, "released") == 1.0


def test_dither_is_a_circle_orthogonal_to_the_axis_only_during_probes():
    system, simulator, context, _ = make(load=2.0)
    advance_ticks(simulator, 400)
    assert not value(system, context, "offset_E").any()
    radii = []
    for _ in range(100):
        advance_ticks(simulator, 3)
        offset = value(system, context, "offset_E")
        assert offset @ S == pytest.approx(0.0, abs=1e-15)
        radii.append(offset)
    offsets = np.array(radii)
    # A circle of radius r through the origin, centred at -r u.
    u, _ = orthonormal_pair(S)
    assert u @ S == pytest.approx(0.0, abs=1e-15)
    centre = -CONFIG.radius_m * u
    assert np.allclose(np.linalg.norm(offsets - centre, axis=1), CONFIG.radius_m, rtol=1e-9)
    assert np.ptp(np.linalg.norm(offsets, axis=1)) > 1.9 * CONFIG.radius_m  # it goes round
    X = system.GetOutputPort("X_WE_desired").Eval(context)
    expected = NOMINAL.translation() + NOMINAL.rotation().matrix() @ offsets[-1]
    assert np.allclose(X.translation(), expected)


def test_new_epoch_clears_released():
    system, simulator, context, fix = make(load=0.0)
    advance_ticks(simulator, 1000)
    assert value(system, context, "released") == 1.0
    fix["primitive_epoch"].FixValue(context, [2])
    fix["load"].FixValue(context, [3.0])
    advance_ticks(simulator, 1500)
    assert value(system, context, "released") == 0.0


def test_the_load_floor_raises_the_threshold_for_the_probe():
    # |L| 0.6 against the 0.5 threshold: held; with a noise floor of 0.2 read
    # at the probe's start (decisions E27), released.
    system, simulator, context, _ = make(load=0.6)
    advance_ticks(simulator, 1000)
    assert value(system, context, "released") == 0.0
    system, simulator, context, _ = make(load=0.6)
    system.GetInputPort("load_floor").FixValue(context, [0.2])
    advance_ticks(simulator, 1000)
    assert value(system, context, "released") == 1.0
    assert value(system, context, "median_load") == pytest.approx(0.6)
