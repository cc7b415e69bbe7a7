"""The simulated wrist F/T sensor: weight, sign and frame; a push on the tool."""

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix
from pydrake.multibody.math import SpatialForce
from pydrake.multibody.plant import ExternallyAppliedSpatialForce
from pydrake.multibody.tree import SpatialInertia, UnitInertia
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from screwlfd_drake.station.config import FtSensorConfig, StationConfig
from screwlfd_drake.station.sim_station import build_sim_station, make_simulator
from screwlfd_drake.tasks.base import Task
from screwlfd_drake.tasks.shapes import add_box

MASS = 1.25
X_EH = RigidTransform([0.01, -0.02, 0.05])   # payload's centre of mass, in E
G = 9.81


class PayloadTask(Task):
    """A known mass held in the hand, nothing else."""

    name = "payload"
    wrench_limits = {"payload": {"force_limit_N": 25, "torque_limit_Nm": 2, "tz_limit_Nm": 10}}

    def add_to_plant(self, plant, X_WO, props):
        body = plant.AddRigidBody("payload", plant.AddModelInstance("payload"), SpatialInertia(
            MASS, np.zeros(3), UnitInertia.SolidBox(0.03, 0.03, 0.03)))
        add_box(plant, body, "payload", (0.03, 0.03, 0.03), (0, 0, 0), props,
                np.array([0.2, 0.6, 0.2, 1.0]), collide=False)

    def held_bodies(self, plant):
        return [plant.GetBodyByName("payload")]

    def grasp_poses(self):
        return [X_EH]

    def X_OE_start(self, reverse=False):
        return RigidTransform(RotationMatrix.MakeXRotation(np.pi), [0, 0, 0.2])


ORIENTATIONS = {   # E's orientation in W
    "pointing down": RotationMatrix.MakeXRotation(np.pi),
    "horizontal": RotationMatrix(RollPitchYaw(np.pi / 2, 0, 0)),
    "tilted": RotationMatrix(RollPitchYaw(2.4, 0.5, -0.7)),
}


def settle(R_WE, compensate_payload, push=None, duration=0.4):
    """wrench_E_measured after holding E at R_WE, optionally pushing the payload."""
    config = StationConfig(ft_sensor=FtSensorConfig(compensate_grasped_object=compensate_payload))
    builder = DiagramBuilder()
    X_WE0 = RigidTransform(R_WE, [0.45, 0.05, 0.35])
    station = build_sim_station(PayloadTask(), config=config, builder=builder,
                                disturbance_port=push is not None, X_WE0=X_WE0)
    s = station.diagram
    q = builder.AddSystem(ConstantVectorSource(station.q0))
    builder.Connect(q.get_output_port(), s.GetInputPort("panda.position"))
    if push is not None:
        from pydrake.systems.primitives import ConstantValueSource
        from pydrake.common.value import AbstractValue
        body = station.plant.GetBodyByName("payload")
        f = ExternallyAppliedSpatialForce()
        f.body_index = body.index()
        f.p_BoBq_B = push[0]
        f.F_Bq_W = SpatialForce(np.zeros(3), push[1])
        src = builder.AddSystem(ConstantValueSource(AbstractValue.Make([f])))
        builder.Connect(src.get_output_port(), s.GetInputPort("tool.applied_spatial_force"))
    diagram = builder.Build()
    simulator = make_simulator(diagram, station)
    simulator.AdvanceTo(duration)
    context = simulator.get_context()
    X_WE = s.GetOutputPort("X_WE_measured").Eval(s.GetMyContextFromRoot(context))
    return s.GetOutputPort("wrench_E_measured").Eval(s.GetMyContextFromRoot(context)), X_WE


@pytest.mark.parametrize("name", ORIENTATIONS)
def test_hanging_mass_reads_its_weight_in_E(name):
    w, X_WE = settle(ORIENTATIONS[name], compensate_payload=False)
    R_EW = X_WE.rotation().inverse()
    # The environment (gravity on the uncompensated payload) pulls the tool down.
    f_expected = R_EW @ np.array([0, 0, -MASS * G])
    np.testing.assert_allclose(w[3:], f_expected, atol=0.02 * MASS * G)
    assert np.linalg.norm(w[3:]) == pytest.approx(MASS * G, rel=0.02)
    tau_expected = np.cross(X_EH.translation(), f_expected)
    np.testing.assert_allclose(w[:3], tau_expected, atol=0.02 * MASS * G * 0.055)


def test_compensated_tool_and_payload_read_zero():
    w, _ = settle(ORIENTATIONS["tilted"], compensate_payload=True)
    np.testing.assert_allclose(w, np.zeros(6), atol=0.02)


def test_push_on_the_tool_appears_in_E():
    R_WE = ORIENTATIONS["tilted"]
    p_HQ = np.array([0.0, 0.01, 0.02])      # where the push acts, in the payload frame
    f_W = np.array([3.0, -2.0, 5.0])
    w, X_WE = settle(R_WE, compensate_payload=True, push=(p_HQ, f_W))
    R_EW = X_WE.rotation().inverse()
    f_E = R_EW @ f_W
    np.testing.assert_allclose(w[3:], f_E, atol=0.02 * np.linalg.norm(f_W))
    p_EQ = X_EH.translation() + p_HQ         # payload frame is parallel to E
    np.testing.assert_allclose(w[:3], np.cross(p_EQ, f_E), atol=0.005)


def test_bias_noise_and_lowpass():
    from screwlfd_drake.station.ft_sensor import FtSensor
    assert FtSensorConfig().lowpass_cutoff_hz == 0.0
    config = StationConfig(ft_sensor=FtSensorConfig(bias=[0, 0, 0.1, 1.0, 0, 0], force_noise_std=0.3,
                                                    lowpass_cutoff_hz=0.0))
    builder = DiagramBuilder()
    station = build_sim_station(PayloadTask(), config=config, builder=builder)
    from pydrake.systems.primitives import LogVectorOutput
    s = station.diagram
    q = builder.AddSystem(ConstantVectorSource(station.q0))
    builder.Connect(q.get_output_port(), s.GetInputPort("panda.position"))
    log = LogVectorOutput(s.GetOutputPort("wrench_E_measured"), builder, 1e-3)
    diagram = builder.Build()
    simulator = make_simulator(diagram, station)
    simulator.AdvanceTo(0.5)
    w = log.FindLog(simulator.get_context()).data().T[100:]
    assert w[:, 3].mean() == pytest.approx(1.0, abs=0.1)
    assert w[:, 2].mean() == pytest.approx(0.1, abs=0.01)
    assert w[:, 4].std() == pytest.approx(0.3, rel=0.15)
    assert isinstance(station.ft_sensor, FtSensor)


def test_the_tare_parameter_is_subtracted_and_the_tare_finds_the_bias():
    """A configured bias is measured by the simulated tare (within the
    noise's standard error) and, set as the tare, leaves noise about zero;
    an ideal sensor's tare is ~0."""
    from screwlfd_drake.station.tare import measure_simulated_tare
    bias = np.array([0.05, -0.03, 0.0, 1.5, -0.9, 0.2])
    noisy = StationConfig(ft_sensor=FtSensorConfig(bias=list(bias), force_noise_std=0.3,
                                                   torque_noise_std=0.01))
    tare = measure_simulated_tare(PayloadTask(), RigidTransform([0.5, 0, 0.1]), noisy)
    assert tare.samples >= 199   # (a 1 ms log over 0.2 s after a cleared log)
    # 4 standard errors of a 200-sample mean
    np.testing.assert_allclose(tare.bias[3:], bias[3:], atol=4 * 0.3 / np.sqrt(200))
    np.testing.assert_allclose(tare.bias[:3], bias[:3], atol=4 * 0.01 / np.sqrt(200))
    ideal = measure_simulated_tare(PayloadTask(), RigidTransform([0.5, 0, 0.1]), StationConfig())
    # (the 1.25 kg payload still settles after 0.5 s: 2e-5 N measured)
    assert np.abs(ideal.bias).max() < 1e-4

    builder = DiagramBuilder()
    station = build_sim_station(PayloadTask(), config=noisy, builder=builder)
    s = station.diagram
    builder.Connect(builder.AddSystem(ConstantVectorSource(station.q0)).get_output_port(),
                    s.GetInputPort("panda.position"))
    from pydrake.systems.primitives import LogVectorOutput
    log = LogVectorOutput(s.GetOutputPort("wrench_E_measured"), builder, 1e-3)
    diagram = builder.Build()
    from pydrake.systems.analysis import Simulator
    simulator = Simulator(diagram)
    ft = station.ft_sensor
    ft.set_tare(ft.GetMyMutableContextFromRoot(simulator.get_mutable_context()), tare.bias)
    station.set_initial_state(simulator.get_mutable_context())
    station.grasp.install(simulator)
    simulator.Initialize()
    simulator.AdvanceTo(0.8)
    w = log.FindLog(simulator.get_context()).data().T[500:]
    np.testing.assert_allclose(w[:, 3:].mean(axis=0), 0.0, atol=0.1)
    np.testing.assert_allclose(w[:, :3].mean(axis=0), 0.0, atol=0.004)
    np.testing.assert_allclose(ft.tare(ft.GetMyContextFromRoot(simulator.get_context())),
                               tare.bias)


def test_the_tare_window_draws_its_own_noise():
    from screwlfd_drake.station.ft_sensor import FtSensor
    config = StationConfig(ft_sensor=FtSensorConfig(force_noise_std=1.0))
    station = build_sim_station(PayloadTask(), config=config)
    other = build_sim_station(PayloadTask(), config=config, ft_noise_stream=1)
    assert isinstance(other.ft_sensor, FtSensor)
    assert not np.allclose(station.ft_sensor.noise(3), other.ft_sensor.noise(3))


def test_a_task_started_in_contact_tares_with_the_hand_open():
    """decisions S7: the pre-inserted screw rests in its thread, so a tare with
    the hand closed on it absorbs the share of its weight the thread carries
    (read as load once it comes free); with the hand open the ideal sensor's
    tare is ~0."""
    from screwlfd_drake.station.tare import measure_simulated_tare
    from screwlfd_drake.tasks.screw import ScrewTask
    task = ScrewTask()
    X_WO = task.default_object_pose()
    config = StationConfig(ft_sensor=FtSensorConfig(tare_hand_open_in_contact=False))
    closed = measure_simulated_tare(ScrewTask(), X_WO, config)
    assert abs(closed.bias[5]) > 0.02          # N, part of the 7.4 g screw's weight
    opened = measure_simulated_tare(task, X_WO, StationConfig())
    assert np.abs(opened.bias).max() < 1e-3
