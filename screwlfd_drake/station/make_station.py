"""make_station: the simulated or the real station, behind one port list.

    in  panda.position, hand.command
    out panda.state_estimated, X_WE_measured, wrench_E_measured, hand.state

`make_station(builder, config, hardware=False, ...)` adds the station to
`builder` and returns a `Station`; the caller wires the same ports either
way and never branches: `station.prepare(simulator)` sets the start state
(simulation) or the real-time pacing (hardware), `station.on_step(context)`
runs what must happen every step (the simulated grasp welds). The plant is
there only in simulation (`station.sim`), for the task's success check.
"""

import time
from dataclasses import dataclass, field

import numpy as np

from screwlfd_drake.errors import UserError
from screwlfd_drake.station.config import StationConfig
from screwlfd_drake.station.hardware_station import build_hardware_station
from screwlfd_drake.station.sim_station import build_sim_station
from screwlfd_drake.station.loopback_driver import (build_loopback_driver, publish_first_messages)
from screwlfd_drake.station.watchdog import FaultKind, Stream


@dataclass
class Loopback:
    """`make_station(..., loopback=Loopback(...))`: the stand-in driver with
    StreamSwitches on its streams (`loopback=True` is Loopback())."""

    switches: list = field(default_factory=list)


@dataclass
class StationFault:
    """A hardware station's latched watchdog fault."""

    channel: str          # the LCM channel, e.g. FT_SENSOR
    kind: str             # stale | backwards
    age_s: float          # the stream's age when it was caught
    t: float = float("nan")   # station time of the fault (when known)

    def __str__(self):
        return f"{self.channel} {self.kind} (last new message {self.age_s * 1e3:.1f} ms before)"


@dataclass
class Station:
    diagram: object          # the station subsystem with the port list above
    q0: np.ndarray           # the arm's joint positions at the start
    hardware: bool
    sim: object = None       # sim_station.SimStation (simulation only)
    lcm: object = None       # the LCM the hardware station talks on
    realtime_rate: float = 1.0
    channels: dict = None    # hardware: watchdog.Stream -> its LCM channel name

    @property
    def visualizer(self):
        return self.sim.visualizer if self.sim is not None else None

    def prepare(self, simulator):
        """Before the first step: start state (simulation) or pacing (hardware)."""
        if self.sim is not None:
            self.sim.set_initial_state(simulator.get_mutable_context())
            self.sim.grasp.install(simulator)
        else:
            simulator.set_target_realtime_rate(self.realtime_rate)

    def on_step(self, root_context):
        if self.sim is not None:
            self.sim.grasp.sync(root_context)

    def fault(self, root_context):
        """The watchdog's StationFault, or None (always None in simulation)."""
        if not self.hardware:
            return None
        context = self.diagram.GetMyContextFromRoot(root_context)
        code = int(self.diagram.GetOutputPort("fault").Eval(context)[0])
        if code == Stream.NONE:
            return None
        kind = FaultKind(int(self.diagram.GetOutputPort("fault_kind").Eval(context)[0]))
        age = float(self.diagram.GetOutputPort("fault_age").Eval(context)[0])
        return StationFault(self.channels[Stream(code)], kind.name.lower(), age)


def make_station(builder, config: StationConfig = None, hardware=False, *, task=None, X_WO=None,
                 reverse=False, meshcat=None, lcm=None, q0=None, loopback=False):
    """Adds a station to `builder`.

    Simulation: `task` with its fixture at the true pose `X_WO`, E starting
    at the task's start (`reverse`: at the done state). Hardware: on `lcm`
    (default: the network LCM, or memq:// with `loopback`, where a stand-in
    driver answers from `q0`); `q0` is read from the arm's first status if
    not given. `loopback` may be a Loopback with stream switches.
    """
    config = config or StationConfig()
    if not hardware:
        sim = build_sim_station(task, X_WO, config=config, reverse=reverse, meshcat=meshcat,
                                builder=builder)
        return Station(sim.diagram, sim.q0, False, sim=sim)
    from pydrake.lcm import DrakeLcm
    from pydrake.systems.lcm import LcmInterfaceSystem
    hw = config.hardware
    if lcm is None:
        lcm = DrakeLcm("memq://") if loopback else DrakeLcm()
    if q0 is None:
        if loopback:
            raise UserError("a loopback run needs the joint positions to start at (q0)")
        q0 = wait_for_joint_positions(lcm, hw.panda_status_channel)
    builder.AddSystem(LcmInterfaceSystem(lcm))
    diagram = builder.AddSystem(build_hardware_station(lcm, hw))
    if loopback:
        switches = loopback.switches if isinstance(loopback, Loopback) else ()
        builder.AddSystem(build_loopback_driver(lcm, hw, q0, switches=switches))
        publish_first_messages(lcm, hw, q0)
    channels = {Stream.PANDA_STATUS: hw.panda_status_channel, Stream.FT_SENSOR: hw.ft_channel,
                Stream.HAND_STATUS: hw.hand_status_channel}
    return Station(diagram, np.asarray(q0, float), True, lcm=lcm, channels=channels)


def initialize_hardware(initialize, wait_s):
    """initialize() (a Simulator's Initialize), a subscriber's timed-out
    wait for its first message turned into one line for the user."""
    try:
        initialize()
    except RuntimeError as e:
        if "Timed out" not in str(e):
            raise
        raise UserError(f"no message from the robot within {wait_s:g} s ({e}); are "
                        "drake-franka-driver, the sensor and the hand bridge running?") from None


def wait_for_joint_positions(lcm, channel, timeout_s=5.0):
    """The arm's joint positions from its first status message on `channel`."""
    from drake import lcmt_panda_status
    received = []
    # (pydrake's Subscribe keeps the subscription for the LCM's lifetime; later
    # messages only append to a list nobody reads.)
    lcm.Subscribe(channel, lambda data: received.append(
        np.array(lcmt_panda_status.decode(data).joint_position)))
    deadline = time.monotonic() + timeout_s
    while not received and time.monotonic() < deadline:
        lcm.HandleSubscriptions(50)
    if not received:
        raise UserError(f"no robot status on LCM channel {channel} within {timeout_s:.0f} s "
                        "(is drake-franka-driver running?)")
    return received[0]
