"""OnlineScrewAdaptation with fixed inputs: a known screw, driven with and without regrasps."""

import math

import numpy as np
import pytest
from pydrake.math import RigidTransform, RotationMatrix

from screwlfd_drake.controller.config import AdaptationConfig, ControllerConfig
from screwlfd_drake.controller.diagram import build_controller
from screwlfd_drake.learning.screw_fit import Primitive
from screwlfd_drake.systems._pose import axis_angle_matrix
from screwlfd_drake.systems.modes import SkillMode
from screwlfd_drake.systems.online_screw_adaptation import OnlineScrewAdaptation
from tests.systems.helpers import advance_ticks, simulator_for, value

MM_PER_REV = 1e-3 / (2 * math.pi)          # m/rad of 1 mm per revolution
H_TRUE, H_DEMO = 1.0 * MM_PER_REV, 1.25 * MM_PER_REV
RATE = 25.0
SPEED = 0.36                                # rad/s, the screw skill's nominal speed
Q_TRUE = np.array([0.5, 0.1, 0.2])          # a point of the true axis, W
X_WE0 = RigidTransform(RotationMatrix(), Q_TRUE + [0.001, 0.0, 0.0])  # E 1 mm off the axis


def screw_pose(s, q, h, theta, X0=X_WE0):
    """exp(xi theta) X0 in W: turned by theta about the line (s, q), h theta along s."""
    R = axis_angle_matrix(s, theta)
    p0 = X0.translation()
    return RigidTransform(RotationMatrix(R @ X0.rotation().matrix()),
                          R @ (p0 - q) + q + h * theta * s)


def nominal_axis_E(X_WE, s_W, q_W):
    """The generator's axis_E for a world axis (s_W, q_W) at the measured pose."""
    R_EW = X_WE.rotation().matrix().T
    return np.concatenate([R_EW @ s_W, R_EW @ (q_W - X_WE.translation())])


class Drive:
    """Feeds the system a measured screw motion at its own rate, regrasps included."""

    def __init__(self, system, s_true, q_true, h_true, s_nominal, q_nominal, regrasp_rad=None,
                 back_s=2.0):
        self.system = system
        self.sim, self.ctx = simulator_for(system)
        self.truth = (s_true, q_true, h_true)
        self.nominal = (s_nominal, q_nominal)
        self.regrasp, self.back_s = regrasp_rad, back_s
        self.theta = 0.0          # the screw's true rotation
        self.grip = 0.0           # how far the grip was turned back in all
        self.epoch, self.mode = 1, SkillMode.PRIMITIVE
        self.grasp_start, self.time_in_regrasp = 0.0, 0.0
        self.ticks = int(round(1000 / RATE))

    def pose(self):
        s, q, h = self.truth
        X = screw_pose(s, q, h, self.theta)
        # The regrasp turns the tool back about the axis, not the screw.
        Rb = axis_angle_matrix(s, -self.grip)
        p = X.translation()
        return RigidTransform(RotationMatrix(Rb @ X.rotation().matrix()), Rb @ (p - q) + q)

    def fix(self):
        X = self.pose()
        port = self.system.GetInputPort
        port("X_WE_measured").FixValue(self.ctx, X)
        port("mode").FixValue(self.ctx, [float(self.mode)])
        port("primitive_index").FixValue(self.ctx, [0.0])
        port("primitive_epoch").FixValue(self.ctx, [float(self.epoch)])
        port("axis_E").FixValue(self.ctx, nominal_axis_E(X, *self.nominal))

    def run(self, seconds):
        dt = 1.0 / RATE
        for _ in range(int(round(seconds * RATE))):
            self.fix()
            advance_ticks(self.sim, self.ticks)
            if self.mode == SkillMode.PRIMITIVE:
                self.theta += SPEED * dt
                if self.regrasp and self.theta - self.grasp_start >= self.regrasp:
                    self.mode, self.time_in_regrasp = SkillMode.REGRASP_ROTATE, 0.0
            else:
                self.time_in_regrasp += dt
                self.grip += self.regrasp * dt / self.back_s
                if self.time_in_regrasp >= self.back_s - 1e-9:
                    self.mode, self.epoch = SkillMode.PRIMITIVE, self.epoch + 1
                    self.grasp_start = self.theta
        return self

    def out(self, name):
        return value(self.system, self.ctx, name)


Z = np.array([0.0, 0.0, 1.0])


def system(h_nominal=H_DEMO, **overrides):
    primitive = Primitive("screw", Z, np.zeros(3), h_nominal, 4 * math.pi, 35.0)
    return OnlineScrewAdaptation([primitive], AdaptationConfig(enabled=True, rate_hz=RATE,
                                                                **overrides))


def test_wrong_pitch_converges_to_the_true_pitch():
    d = Drive(system(), Z, Q_TRUE, H_TRUE, Z, Q_TRUE).run(12.0)   # 4.3 rad
    assert d.out("confidence") == 1.0
    screw = d.out("screw_W")
    assert screw[7] == 0.0
    assert abs(d.out("estimate_W")[6] - H_TRUE) < 0.02 * H_TRUE
    assert abs(screw[6] - H_TRUE) < 0.02 * H_TRUE
    assert abs(screw[0:3] @ Z - 1.0) < 1e-9


@pytest.mark.parametrize("tilt_deg", [2.0, 4.0])
def test_a_tilted_axis_converges(tilt_deg):
    tilt = math.radians(tilt_deg)
    s_nominal = np.array([math.sin(tilt), 0.0, math.cos(tilt)])
    d = Drive(system(h_nominal=H_TRUE), Z, Q_TRUE, H_TRUE, s_nominal, Q_TRUE).run(12.0)
    screw = d.out("screw_W")
    error = math.degrees(math.acos(min(1.0, screw[0:3] @ Z)))
    assert error < 0.2
    # The blended axis passes within 0.1 mm of the true one at the tool.
    r = (screw[3:6] - Q_TRUE) - ((screw[3:6] - Q_TRUE) @ Z) * Z
    assert np.linalg.norm(r) < 1e-4


def test_too_little_motion_leaves_the_primitive_unchanged():
    d = Drive(system(), Z, Q_TRUE, H_TRUE, Z, Q_TRUE).run(2.0)    # 0.72 rad < 1.0
    assert d.out("confidence") < 1.0
    assert d.out("screw_W")[7] == -1.0


def test_the_blend_moves_at_most_at_the_rate_bounds():
    rate = 2e-6  # m/rad per s: 0.04 mm/rad of error takes 20 s
    d = Drive(system(pitch_rate_m_per_rad_s=rate), Z, Q_TRUE, H_TRUE, Z, Q_TRUE)
    history = []
    for _ in range(40):
        d.run(0.4)
        history.append(d.out("screw_W")[6] if d.out("screw_W")[7] == 0.0 else H_DEMO)
    steps = np.abs(np.diff(history))
    assert steps.max() <= rate * 0.4 * (1 + 1e-9)
    assert history[-1] < H_DEMO - 0.5 * rate * 0.4  # it did move
    assert history[-1] > H_TRUE


def test_regrasp_intervals_are_ignored():
    # Every 90 deg the grip turns back by 90 deg in 2 s; without the
    # chaining the fit would see the turn back as motion.
    d = Drive(system(), Z, Q_TRUE, H_TRUE, Z, Q_TRUE, regrasp_rad=math.pi / 2).run(30.0)
    assert d.epoch >= 4
    assert d.out("confidence") == 1.0
    assert abs(d.out("estimate_W")[6] - H_TRUE) < 0.02 * H_TRUE
    assert abs(d.out("screw_W")[6] - H_TRUE) < 0.02 * H_TRUE


def test_a_translation_primitive_gets_its_direction():
    tilt = math.radians(3.0)
    primitive = Primitive("translation", np.array([math.sin(tilt), 0.0, math.cos(tilt)]),
                          np.zeros(3), math.inf, 0.02, 3.0)
    sys = OnlineScrewAdaptation([primitive], AdaptationConfig(enabled=True, rate_hz=RATE,
                                                              axis_rate_rad_s=math.radians(5)))
    sim, ctx = simulator_for(sys)
    for k in range(50):  # 2 s at 5 mm/s straight along -z (W)
        X = RigidTransform(X_WE0.translation() - [0.0, 0.0, 0.005 * k / RATE])
        sys.GetInputPort("X_WE_measured").FixValue(ctx, X)
        sys.GetInputPort("mode").FixValue(ctx, [float(SkillMode.PRIMITIVE)])
        sys.GetInputPort("primitive_index").FixValue(ctx, [0.0])
        sys.GetInputPort("primitive_epoch").FixValue(ctx, [1.0])
        sys.GetInputPort("axis_E").FixValue(ctx, np.concatenate([-primitive.s, np.zeros(3)]))
        advance_ticks(sim, 40)
    s = value(sys, ctx, "screw_W")[0:3]
    assert math.degrees(math.acos(min(1.0, -s[2]))) < 0.1


def _systems(diagram):
    return sorted(s.get_name() for s in diagram.GetSystems())


def test_off_builds_the_same_diagram_and_on_adds_one_system():
    primitives = [Primitive("screw", Z, np.zeros(3), H_DEMO, 2 * math.pi, 20.0)]
    off = build_controller("reverse", primitives, None, ControllerConfig())
    on = build_controller("reverse", primitives, None,
                          ControllerConfig(adaptation=AdaptationConfig(enabled=True)))
    # The systems of the base commit (1bd05d9) for a reverse skill without DMP.
    assert _systems(off) == sorted([
        "supervisor", "wrench_safety", "primitive_generator", "progress_admittance",
        "pose_selector", "cartesian_admittance", "release_prober"])
    assert sorted(set(_systems(on)) - set(_systems(off))) == ["screw_adaptation"]
    generator = off.GetSubsystemByName("primitive_generator")
    assert not generator.HasInputPort("screw_W")
    assert off.num_input_ports() == on.num_input_ports()
    assert [off.get_output_port(i).get_name() for i in range(off.num_output_ports())] == \
        [on.get_output_port(i).get_name() for i in range(on.num_output_ports())]


@pytest.mark.parametrize("method, adapted", [("ours", True), ("dmp_twist_admittance", False)])
def test_only_ours_runs_the_adaptation_of_a_task_that_regrasps(method, adapted):
    from screwlfd_drake.learning.skill import Skill
    from screwlfd_drake.trial.diagram import build_method_controller
    from screwlfd_drake.trial.scenario import make_experiment
    primitives = [Primitive("screw", Z, np.zeros(3), H_DEMO, 2 * math.pi, 20.0)]
    skill = Skill(None, None, np.zeros(3), np.array([1.0, 0, 0, 0]), False, 1.0, Z, primitives,
                  1000.0, {"method": method})
    e = make_experiment(task="screw", direction="reverse", method=method)
    assert e.controller.adaptation.enabled   # the screw's default (decisions E23)
    assert ("screw_adaptation" in _systems(build_method_controller(skill, e))) == adapted
