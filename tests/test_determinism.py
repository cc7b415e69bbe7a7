"""The same experiment and seed give the same TrialResult, noise included
(issue 15: the F/T noise comes from the context, not from a Python RNG held
in the LeafSystem)."""

import json
import subprocess
import sys

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, LogVectorOutput

from screwlfd_drake.paths import REPO_DIR
from screwlfd_drake.station.config import FtSensorConfig, StationConfig
from screwlfd_drake.station.sim_station import build_sim_station
from screwlfd_drake.tasks import make_task
from screwlfd_drake.trial.run import run_trial
from tests.trial_helpers import experiment

NOISE = {"force_noise_std": 0.3, "torque_noise_std": 0.01}
DURATION_S = 3.0


def noisy_peg_forward():
    e = experiment("peg", "forward")
    e.simulation.duration_s = DURATION_S
    e.controller.supervisor.timeout_s = DURATION_S
    for k, v in NOISE.items():
        setattr(e.station.ft_sensor, k, v)
    return e


def digest(result):
    """What must repeat: outcome and every logged sample."""
    return {"success": result.success, "reason": result.reason, "duration_s": result.duration_s,
            "log": {k: np.asarray(v).tolist() for k, v in sorted(result.log.items())}}


def test_two_contexts_of_one_station_read_the_same_noise():
    config = StationConfig(ft_sensor=FtSensorConfig(**NOISE))
    builder = DiagramBuilder()
    station = build_sim_station(make_task("peg"), config=config, builder=builder)
    q = builder.AddSystem(ConstantVectorSource(station.q0))
    builder.Connect(q.get_output_port(), station.diagram.GetInputPort("panda.position"))
    log = LogVectorOutput(station.diagram.GetOutputPort("wrench_E_measured"), builder, 1e-3)
    diagram = builder.Build()
    runs = []
    for _ in range(2):
        simulator = Simulator(diagram)
        station.set_initial_state(simulator.get_mutable_context())
        station.grasp.install(simulator)
        simulator.AdvanceTo(0.1)
        runs.append(log.FindLog(simulator.get_context()).data().copy())
    assert runs[0].shape[1] > 90 and np.std(runs[0][5]) > 0.1
    np.testing.assert_array_equal(runs[0], runs[1])


def test_noisy_trial_repeats_in_one_process_and_across_processes():
    first = digest(run_trial(noisy_peg_forward()))
    again = digest(run_trial(noisy_peg_forward()))
    assert first == again
    assert np.std(np.array(first["log"]["wrench_E"])[:, 5]) > 0.1   # the noise is on
    code = ("import json; from tests.test_determinism import digest, noisy_peg_forward; "
            "from screwlfd_drake.trial.run import run_trial; "
            "print(json.dumps(digest(run_trial(noisy_peg_forward()))))")
    out = subprocess.run([sys.executable, "-c", code], cwd=REPO_DIR, capture_output=True,
                         text=True, check=True).stdout
    other = json.loads(out.strip().splitlines()[-1])
    assert other == json.loads(json.dumps(first))
