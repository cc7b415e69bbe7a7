"""The station arm's joint tracking: lag with and without velocity feed-forward."""

import numpy as np

from screwlfd_drake.station.config import StationConfig
from screwlfd_drake.station.tracking import joint_tracking_lag


def test_velocity_feedforward_cuts_the_tracking_lag():
    lag_zero, _ = joint_tracking_lag(StationConfig(), duration_s=2.0)
    lag_ff, gain_ff = joint_tracking_lag(StationConfig(joint_velocity_feedforward=True),
                                         duration_s=2.0)
    # Zero desired velocity: the PD's damping lags the big joints by ~kd / kp.
    assert np.all(lag_zero[:4] > 0.025)
    assert np.all(lag_ff < 0.010)
    assert np.all(np.abs(gain_ff - 1.0) < 0.2)
