"""Taring the wrist sensor on the hardware station before a trial.

As users of real F/T sensors do: with the arm held still where the trial
starts (in free space, the hand closed as the skill starts), the station's
wrench_E_measured is averaged over `tare_window_s`; that mean, the sensor's
offset plus whatever the tool-weight model missed (the held object's weight
at this pose, too), is added to `ft_bias`, so the trial reads zero there.
The window's spread says whether the arm and sensor were still.
"""

import dataclasses
from dataclasses import dataclass

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, LogVectorOutput

from screwlfd_drake.errors import UserError
from screwlfd_drake.station.config import StationConfig

# A still tool reads within sensor noise; more spread than this means it moved.
MAX_STILL_FORCE_STD_N = 0.5
MAX_STILL_TORQUE_STD_NM = 0.05


@dataclass
class Tare:
    bias: np.ndarray        # (6,) the mean wrench of the window [tx, ty, tz, fx, fy, fz]
    std: np.ndarray         # (6,) its spread
    window_s: float
    samples: int
    q0: np.ndarray          # (7,) where the arm was held

    def __str__(self):
        f, t = self.bias[3:], self.bias[:3]
        return (f"tared the F/T sensor over {self.window_s * 1e3:.0f} ms ({self.samples} samples): "
                f"force [{', '.join(f'{x:.3f}' for x in f)}] N, "
                f"torque [{', '.join(f'{x:.4f}' for x in t)}] N m removed")


def measure_tare(config: StationConfig, q0=None, *, lcm=None, loopback=False) -> Tare:
    """The wrench the held-still station reads at joints `q0` (None: where the
    driver reports the arm; see the module docstring)."""
    from screwlfd_drake.station.make_station import initialize_hardware, make_station
    hw = config.hardware
    window = hw.tare_window_s
    b = DiagramBuilder()
    station = make_station(b, config, hardware=True, lcm=lcm, q0=q0, loopback=loopback)
    s = station.diagram
    b.Connect(b.AddSystem(ConstantVectorSource(station.q0)).get_output_port(),
              s.GetInputPort("panda.position"))
    b.Connect(b.AddSystem(ConstantVectorSource([1.0])).get_output_port(),
              s.GetInputPort("hand.command"))
    logger = LogVectorOutput(s.GetOutputPort("wrench_E_measured"), b, publish_period=1e-3)
    diagram = b.Build()
    simulator = Simulator(diagram)
    station.prepare(simulator)
    initialize_hardware(simulator.Initialize, hw.wait_for_first_message_s)
    simulator.AdvanceTo(window)
    context = simulator.get_context()
    fault = station.fault(context)
    if fault is not None:
        raise UserError(f"cannot tare the F/T sensor: {fault}; is its driver running, and does "
                        "it stamp each message (utime / timestamp, microseconds)?")
    # The first ticks may still show the subscribers' initial messages.
    w = logger.FindLog(context).data()[:, 2:].T
    if len(w) < 10:
        raise UserError(f"cannot tare the F/T sensor: only {len(w)} readings in "
                        f"{window * 1e3:.0f} ms (hardware.tare_window_s)")
    tare = Tare(w.mean(axis=0), w.std(axis=0), window, len(w), station.q0)
    if tare.std[3:].max() > MAX_STILL_FORCE_STD_N or tare.std[:3].max() > MAX_STILL_TORQUE_STD_NM:
        raise UserError(f"cannot tare the F/T sensor: the reading was not still (spread "
                        f"{tare.std[3:].max():.2f} N, {tare.std[:3].max():.3f} N m over "
                        f"{window * 1e3:.0f} ms); keep the robot and its tool still")
    return tare


def tared(config: StationConfig, tare: Tare) -> StationConfig:
    """A copy of `config` whose hardware.ft_bias also removes `tare`."""
    hw = dataclasses.replace(config.hardware,
                             ft_bias=list(np.asarray(config.hardware.ft_bias) + tare.bias))
    return dataclasses.replace(config, hardware=hw)
