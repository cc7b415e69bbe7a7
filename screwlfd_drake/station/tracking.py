"""How closely the station's arm follows its joint position command.

`joint_tracking_lag(config)` drives every joint with a small sinusoid about
the start configuration and returns, per joint, the delay that best aligns
the measured positions with the command, and the amplitude ratio.
"""

import numpy as np
from screwlfd_drake.station.config import StationConfig
from screwlfd_drake.station.sim_station import build_sim_station, make_simulator
from screwlfd_drake.tasks import make_task


def joint_tracking_lag(config=None, frequency_hz=2.0, amplitude_rad=0.01, duration_s=3.0,
                       settle_s=1.0, task_name="peg"):
    """(lag_s, gain): two 7-vectors, the best-fit delay (s) and |q| / |q_cmd|."""
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import Adder, ConstantVectorSource, LogVectorOutput, Sine

    config = config or StationConfig()
    builder = DiagramBuilder()
    station = build_sim_station(make_task(task_name), config=config, builder=builder)
    sine = builder.AddSystem(Sine(np.full(7, amplitude_rad), np.full(7, 2 * np.pi * frequency_hz),
                                  np.zeros(7)))
    q0 = builder.AddSystem(ConstantVectorSource(station.q0))
    command = builder.AddSystem(Adder(2, 7))
    builder.Connect(sine.get_output_port(0), command.get_input_port(0))
    builder.Connect(q0.get_output_port(), command.get_input_port(1))
    builder.Connect(command.get_output_port(), station.diagram.GetInputPort("panda.position"))
    dt = config.time_step
    log_cmd = LogVectorOutput(command.get_output_port(), builder, publish_period=dt)
    log_q = LogVectorOutput(station.diagram.GetOutputPort("panda.state_estimated"), builder,
                            publish_period=dt)
    simulator = make_simulator(builder.Build(), station)
    simulator.AdvanceTo(duration_s)
    context = simulator.get_context()
    q_cmd = log_cmd.FindLog(context).data()[:7].T
    q = log_q.FindLog(context).data()[:7].T
    n = min(len(q_cmd), len(q))
    start = int(settle_s / dt)
    q_cmd, q = q_cmd[start:n] - station.q0, q[start:n] - station.q0
    max_shift = int(0.5 / frequency_hz / dt)   # half a period
    lag, gain = np.empty(7), np.empty(7)
    for j in range(7):
        errors = [np.mean((q_cmd[:len(q_cmd) - k, j] - q[k:, j]) ** 2) for k in range(max_shift)]
        lag[j] = int(np.argmin(errors)) * dt
        gain[j] = np.std(q[:, j]) / np.std(q_cmd[:, j])
    return lag, gain
