"""Taring the wrist sensor before a trial, on the hardware station and in simulation.

As users of real F/T sensors do: with the arm held still where the trial
starts (in free space, the hand closed as the skill starts; a task that
starts in contact, the pre-inserted screw, with the hand open around the
object, decisions S7), the station's
wrench_E_measured is averaged over `tare_window_s`; that mean, the sensor's
offset plus whatever the tool-weight model missed (the held object's weight
at this pose, too), is added to `ft_bias`, so the trial reads zero there.
The window's spread says whether the arm and sensor were still. In
simulation (`measure_simulated_tare`) the same window is simulated on a
copy of the trial's station, and the mean goes into the trial's FtSensor
as its tare parameter.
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
# How long the simulated arm is held before the window starts.
SIMULATED_SETTLE_S = 0.5


@dataclass
class Tare:
    bias: np.ndarray        # (6,) the mean wrench of the window [tx, ty, tz, fx, fy, fz]
    std: np.ndarray         # (6,) its spread
    window_s: float
    samples: int
    q0: np.ndarray          # (7,) where the arm was held
    # (6,) each channel's lag-1 autocorrelation over the window: about 0
    # for white noise; how much a low-pass correlates it.
    lag1: np.ndarray = None

    def __str__(self):
        f, t = self.bias[3:], self.bias[:3]
        return (f"tared the F/T sensor over {self.window_s * 1e3:.0f} ms ({self.samples} samples): "
                f"force [{', '.join(f'{x:.3f}' for x in f)}] N, "
                f"torque [{', '.join(f'{x:.4f}' for x in t)}] N m removed")


def measure_tare(config: StationConfig, q0=None, *, lcm=None, loopback=False,
                 hand_open=False) -> Tare:
    """The wrench the held-still station reads at joints `q0` (None: where the
    driver reports the arm; see the module docstring), with the hand closed,
    or open if `hand_open` (a task that starts in contact, decisions S7)."""
    from screwlfd_drake.station.make_station import initialize_hardware, make_station
    hw = config.hardware
    window = hw.tare_window_s
    b = DiagramBuilder()
    station = make_station(b, config, hardware=True, lcm=lcm, q0=q0, loopback=loopback)
    s = station.diagram
    b.Connect(b.AddSystem(ConstantVectorSource(station.q0)).get_output_port(),
              s.GetInputPort("panda.position"))
    b.Connect(b.AddSystem(ConstantVectorSource([0.0 if hand_open else 1.0])).get_output_port(),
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
    return _still_mean(logger.FindLog(context).data()[:, 2:].T, window, station.q0,
                       "hardware.tare_window_s")


def tare_with_hand_open(task, config: StationConfig) -> bool:
    """Whether the trial of `task` tares with the hand open (decisions S7)."""
    return bool(task.starts_in_contact and config.ft_sensor.tare_hand_open_in_contact)


def measure_simulated_tare(task, X_WO, config: StationConfig) -> Tare:
    """The tare of a simulated trial: `task`'s station (a fresh task object,
    randomized as the trial's, fixture at X_WO) held still at the forward
    start, in free space with the object in the hand, for SIMULATED_SETTLE_S
    and then over config.ft_sensor.tare_window_s; a task that starts in
    contact (the screw, in its thread) with the hand open instead, if
    config.ft_sensor.tare_hand_open_in_contact (decisions S7). Its noise is
    drawn from its own stream, as a real tare's samples are not the trial's."""
    from screwlfd_drake.station.sim_station import build_sim_station, make_simulator
    window = config.ft_sensor.tare_window_s
    b = DiagramBuilder()
    station = build_sim_station(task, X_WO, config=config, builder=b, ft_noise_stream=1)
    s = station.diagram
    b.Connect(b.AddSystem(ConstantVectorSource(station.q0)).get_output_port(),
              s.GetInputPort("panda.position"))
    hand_open = tare_with_hand_open(task, config)
    b.Connect(b.AddSystem(ConstantVectorSource([0.0 if hand_open else 1.0])).get_output_port(),
              s.GetInputPort("hand.command"))
    period = config.time_step
    logger = LogVectorOutput(s.GetOutputPort("wrench_E_measured"), b, publish_period=period)
    simulator = make_simulator(b.Build(), station)
    if hand_open:   # the object stays in the fixture; the sensor compensates the tool alone
        root = simulator.get_mutable_context()
        station.grasp.set_grasp(station.plant_context(root), None, root)
    # As a user waits for the arm to come to rest: the start state is not at
    # rest (the joint servo sags under the held load over ~0.2 s).
    simulator.AdvanceTo(SIMULATED_SETTLE_S)
    log = logger.FindLog(simulator.get_mutable_context())
    log.Clear()
    simulator.AdvanceTo(SIMULATED_SETTLE_S + window)
    return _still_mean(log.data().T, window, station.q0, "ft_sensor.tare_window_s")


def _still_mean(w, window, q0, field_name):
    """The Tare of the readings `w` (n x 6); UserError if too few or not still."""
    if len(w) < 10:
        raise UserError(f"cannot tare the F/T sensor: only {len(w)} readings in "
                        f"{window * 1e3:.0f} ms ({field_name})")
    tare = Tare(w.mean(axis=0), w.std(axis=0), window, len(w), q0, _lag1(w))
    if tare.std[3:].max() > MAX_STILL_FORCE_STD_N or tare.std[:3].max() > MAX_STILL_TORQUE_STD_NM:
        raise UserError(f"cannot tare the F/T sensor: the reading was not still (spread "
                        f"{tare.std[3:].max():.2f} N, {tare.std[:3].max():.3f} N m over "
                        f"{window * 1e3:.0f} ms); keep the robot and its tool still")
    return tare


def _lag1(w):
    """Each column's lag-1 autocorrelation (0 where constant)."""
    d = w - w.mean(axis=0)
    var = (d * d).sum(axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(var > 0, (d[1:] * d[:-1]).sum(axis=0) / var, 0.0)


def tared(config: StationConfig, tare: Tare) -> StationConfig:
    """A copy of `config` whose hardware.ft_bias also removes `tare`."""
    hw = dataclasses.replace(config.hardware,
                             ft_bias=list(np.asarray(config.hardware.ft_bias) + tare.bias))
    return dataclasses.replace(config, hardware=hw)
