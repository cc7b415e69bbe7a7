"""Recording a kinesthetic demonstration from the hardware station (`screwlfd record`).

The station is built receive-only (it sends no command: the driver owns
the arm in its guiding mode). Every 1 ms the joint status, the wrench and
the hand state are logged with the streams' message stamps; afterwards each
new PANDA_STATUS message (a stamp greater than the last) is one sample:

    t          its stamp, from the first
    p_WE, quat the forward kinematics of its joints (the station's own)
    force_E, torque_E   wrench_E_measured of the tick its FT_SENSOR message of
                        the same stamp arrived in (else the first after it),
                        tared: minus its mean over the first tare_window_s,
                        while the teacher has not started (skipped, and said
                        so in `note`, if it was not still then)
    gripper_closed      the opening below the middle of grasp and open width

The recording stops after `duration_s`, on `stop()` (Ctrl-C sets it) or on a
watchdog fault; whatever was logged up to then becomes the demonstration.
"""

import math
import signal
import threading
from dataclasses import dataclass

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder, EventStatus
from pydrake.systems.primitives import LogVectorOutput

from screwlfd_drake.demonstrations.demonstration import MIN_SAMPLES, from_poses
from screwlfd_drake.errors import UserError
from screwlfd_drake.station.config import StationConfig
from screwlfd_drake.station.hardware_station import build_hardware_station
from screwlfd_drake.station.loopback_driver import build_loopback_driver, publish_first_messages
from screwlfd_drake.station.make_station import initialize_hardware
from screwlfd_drake.station.panda import FINGER_OPEN, Q_HOME, make_control_plant
from screwlfd_drake.station.watchdog import FaultKind, Stream

_CHUNK_S = 0.1


@dataclass
class Recording:
    demonstration: object     # the Demonstration
    stopped_by: str           # duration | interrupt | fault: <channel ...>
    station_time_s: float
    tare: np.ndarray          # (6,) the wrench removed [tx, ty, tz, fx, fy, fz]
    note: str                 # what the tare did, and any gap, in one line


def record_demonstration(config: StationConfig = None, *, lcm=None, loopback=False,
                         playback=None, switches=(), duration_s=None, realtime_rate=1.0,
                         stop=None, on_start=None) -> Recording:
    """Records until `duration_s` (None: until stopped) of station time.

    lcm: the robot's (default the network LCM; memq:// with `loopback`,
    where the stand-in driver holds the arm at home, or plays `playback`, a
    loopback_driver.Playback; `switches`: its StreamSwitches). stop(): polled every step, True ends it.
    on_start(): called once the streams are up. UserError if fewer than
    MIN_SAMPLES status messages came (nothing is returned to save).
    """
    from pydrake.lcm import DrakeLcm
    from pydrake.systems.lcm import LcmInterfaceSystem
    config = config or StationConfig()
    hw = config.hardware
    loopback = loopback or playback is not None
    if lcm is None:
        lcm = DrakeLcm("memq://") if loopback else DrakeLcm()
    b = DiagramBuilder()
    b.AddSystem(LcmInterfaceSystem(lcm))
    station = b.AddSystem(build_hardware_station(lcm, hw, commands=False))
    if loopback:
        q0 = Q_HOME if playback is None else np.asarray(playback.q[0], float)
        b.AddSystem(build_loopback_driver(lcm, hw, q0, playback=playback, switches=switches))
        publish_first_messages(lcm, hw, q0, None if playback is None else playback.wrench_E[0])
    logged = ("panda.state_estimated", "wrench_E_measured", "hand.state", "stamps")
    loggers = {name: LogVectorOutput(station.GetOutputPort(name), b, publish_period=1e-3)
               for name in logged}
    diagram = b.Build()
    simulator = Simulator(diagram)
    simulator.set_target_realtime_rate(0.0 if loopback else realtime_rate)
    context = simulator.get_mutable_context()
    station_context = station.GetMyContextFromRoot(context)
    fault_port = station.GetOutputPort("fault")
    stop = stop or (lambda: False)

    def monitor(root_context):
        if stop() or fault_port.Eval(station_context)[0] != Stream.NONE:
            return EventStatus.ReachedTermination(diagram, "recording stopped")
        return EventStatus.Succeeded()

    simulator.set_monitor(monitor)
    initialize_hardware(simulator.Initialize, hw.wait_for_first_message_s)
    if on_start is not None:
        on_start()
    t_end = math.inf if duration_s is None else float(duration_s)
    stopped_by = "duration"
    while context.get_time() < t_end:
        status = simulator.AdvanceTo(min(t_end, context.get_time() + _CHUNK_S))
        if status.reason() == status.ReturnReason.kReachedTerminationCondition:
            code = int(fault_port.Eval(station_context)[0])
            if code != Stream.NONE:
                kind = FaultKind(int(station.GetOutputPort("fault_kind").Eval(station_context)[0]))
                stopped_by = f"fault: {Stream(code).name} {kind.name.lower()}"
            else:
                stopped_by = "interrupt"
            break
    logs = {name: logger.FindLog(context).data() for name, logger in loggers.items()}
    demo, tare, note = _demonstration(logs, hw)
    return Recording(demo, stopped_by, context.get_time(), tare, note)


def _demonstration(logs, hw):
    """The Demonstration of the logged ticks: one sample per new status message."""
    n = min(a.shape[1] for a in logs.values())
    stamps = logs["stamps"][0, :n]
    new = np.isfinite(stamps) & (stamps > np.maximum.accumulate(
        np.concatenate([[-np.inf], stamps[:-1]])))
    k = np.flatnonzero(new)
    if len(k) < MIN_SAMPLES:
        raise UserError(f"recorded only {len(k)} arm status messages, a demonstration needs "
                        f"{MIN_SAMPLES} (0.3 s at 1 kHz); nothing written")
    q = logs["panda.state_estimated"][:7, k].T
    plant, frame_E = make_control_plant()
    plant_context = plant.CreateDefaultContext()
    R, p = np.empty((len(k), 3, 3)), np.empty((len(k), 3))
    for i, qi in enumerate(q):
        plant.SetPositions(plant_context, qi)
        X = plant.CalcRelativeTransform(plant_context, plant.world_frame(), frame_E)
        R[i], p[i] = X.rotation().matrix(), X.translation()
    # Each sample's wrench from the tick its own sensor message (same stamp) was in.
    ft_stamps = np.maximum.accumulate(np.nan_to_num(logs["stamps"][1, :n], neginf=-1.0))
    j = np.minimum(np.searchsorted(ft_stamps, stamps[k] - 1e-7), n - 1)
    wrench = logs["wrench_E_measured"][:, j].T
    t = stamps[k] - stamps[k[0]]
    tare, note = _tare(wrench[t < hw.tare_window_s], hw.tare_window_s)
    # A station that fell behind real time sees only the latest of several messages.
    missed = int(np.sum(np.maximum(np.round(np.diff(t) / hw.publish_period) - 1, 0)))
    if missed:
        note += (f"; {missed} arm status messages were missed (the station fell behind "
                 f"real time): the demonstration has gaps")
    wrench = wrench - tare
    middle = 0.5 * (hw.grasp_width + 2 * FINGER_OPEN)
    closed = (logs["hand.state"][0, k] < middle).astype(float)
    return from_poses(t, R, p, wrench[:, 3:], wrench[:, :3], gripper_closed=closed), tare, note


def _tare(window, window_s):
    """(bias, note): the mean of a still window's wrench; zero if none or not still."""
    from screwlfd_drake.station.tare import MAX_STILL_FORCE_STD_N, MAX_STILL_TORQUE_STD_NM
    if window_s <= 0 or len(window) < 10:
        return np.zeros(6), "not tared (hardware.tare_window_s is 0)"
    std = window.std(axis=0)
    if std[3:].max() > MAX_STILL_FORCE_STD_N or std[:3].max() > MAX_STILL_TORQUE_STD_NM:
        return np.zeros(6), (f"not tared: the first {window_s * 1e3:.0f} ms were not still "
                             f"(spread {std[3:].max():.2f} N); the wrench is as the sensor read it")
    bias = window.mean(axis=0)
    return bias, (f"tared over the first {window_s * 1e3:.0f} ms: force "
                  f"[{', '.join(f'{x:.3f}' for x in bias[3:])}] N removed")


class StopOnInterrupt:
    """Ctrl-C sets a flag the recording polls, instead of raising mid-step
    (so the samples logged so far are kept). Use as a context manager."""

    def __init__(self):
        self.requested = False
        self._previous = None

    def __call__(self):
        return self.requested

    def __enter__(self):
        if threading.current_thread() is threading.main_thread():
            self._previous = signal.signal(signal.SIGINT, self._handle)
        return self

    def _handle(self, signum, frame):
        self.requested = True

    def __exit__(self, *exc):
        if self._previous is not None:
            signal.signal(signal.SIGINT, self._previous)
        return False
