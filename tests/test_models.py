"""The Panda models: offline loading, the DH table, limits and masses."""

import os
import subprocess
import sys

import numpy as np
import pytest
from pydrake.multibody.plant import MultibodyPlant

from screwlfd_drake.paths import MODELS_DIR
from screwlfd_drake.station.panda import X_link8_E, add_panda, make_control_plant, make_parser

DH = [(0.0, 0.333, 0.0), (0.0, 0.0, -np.pi / 2), (0.0, 0.316, np.pi / 2),
      (0.0825, 0.0, np.pi / 2), (-0.0825, 0.384, -np.pi / 2), (0.0, 0.0, np.pi / 2),
      (0.088, 0.0, np.pi / 2)]


def dh_transform(a, d, alpha, theta):
    """Craig's modified DH: RotX(alpha) TransX(a) RotZ(theta) TransZ(d)."""
    ca, sa, ct, st = np.cos(alpha), np.sin(alpha), np.cos(theta), np.sin(theta)
    return np.array([[ct, -st, 0, a],
                     [st * ca, ct * ca, -sa, -d * sa],
                     [st * sa, ct * sa, ca, d * ca],
                     [0, 0, 0, 1]])


def dh_flange(q):
    T = np.eye(4)
    for (a, d, alpha), theta in zip(DH, q):
        T = T @ dh_transform(a, d, alpha, theta)
    return T @ dh_transform(0, 0.107, 0, 0)


def test_models_load_offline():
    code = ("from pydrake.multibody.plant import MultibodyPlant\n"
            "from screwlfd_drake.station.panda import add_panda, make_parser\n"
            "p = MultibodyPlant(0.001); parser = make_parser(p); add_panda(p, parser)\n"
            "p.Finalize()\n"
            "try:\n    parser.package_map().GetPath('drake_models'); print('fetched')\n"
            "except Exception:\n    print('blocked')\n"
            "print(p.num_positions())\n")
    env = dict(os.environ, DRAKE_ALLOW_NETWORK="none")
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0, out.stderr
    # The remote drake_models package stays unreachable: nothing is fetched.
    assert out.stdout.split() == ["blocked", "9"]    # 7 arm joints + 2 fingers


def test_forward_kinematics_matches_dh_table():
    plant, _ = make_control_plant()
    context = plant.CreateDefaultContext()
    rng = np.random.default_rng(3)
    lo, hi = plant.GetPositionLowerLimits(), plant.GetPositionUpperLimits()
    for _ in range(20):
        q = rng.uniform(lo, hi)
        plant.SetPositions(context, q)
        X = plant.CalcRelativeTransform(context, plant.world_frame(),
                                        plant.GetFrameByName("panda_link8"))
        np.testing.assert_allclose(X.GetAsMatrix4(), dh_flange(q), atol=1e-12)


def test_limits_and_masses_are_frankas():
    plant = MultibodyPlant(0.001)
    panda = add_panda(plant, make_parser(plant))
    plant.Finalize()
    arm = [plant.get_joint(i) for i in plant.GetJointIndices(panda.arm) if plant.get_joint(i).num_positions() == 1]
    np.testing.assert_allclose([j.position_lower_limits()[0] for j in arm],
                               [-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973])
    np.testing.assert_allclose([j.position_upper_limits()[0] for j in arm],
                               [2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973])
    np.testing.assert_allclose([j.velocity_upper_limits()[0] for j in arm], [2.175] * 4 + [2.61] * 3)
    efforts = [plant.get_joint_actuator(i).effort_limit() for i in plant.GetJointActuatorIndices(panda.arm)]
    np.testing.assert_allclose(efforts, [87] * 4 + [12] * 3)
    context = plant.CreateDefaultContext()
    masses = [plant.GetBodyByName(f"panda_link{i}").get_mass(context) for i in range(1, 8)]
    np.testing.assert_allclose(masses, [4.97, 0.646, 3.23, 3.59, 1.23, 1.67, 0.735])
    assert plant.GetBodyByName("ft_sensor").get_mass(context) == pytest.approx(0.15)
    assert plant.GetBodyByName("panda_hand").get_mass(context) == pytest.approx(0.73)


def test_E_is_the_fingertip_centre_on_the_flange_axis():
    X = X_link8_E()
    # 30 mm sensor + 103.4 mm to the Franka hand's TCP, z along the flange axis.
    np.testing.assert_allclose(X.translation(), [0, 0, 0.1334], atol=1e-12)
    np.testing.assert_allclose(X.rotation().col(2), [0, 0, 1], atol=1e-12)


def test_committed_urdfs_are_what_the_generator_writes():
    sys.path.insert(0, str(MODELS_DIR))
    try:
        import generate_panda
    finally:
        sys.path.pop(0)
    assert (MODELS_DIR / "panda_arm.urdf").read_text() == generate_panda.arm_urdf()
    assert (MODELS_DIR / "panda_hand.urdf").read_text() == generate_panda.hand_urdf()
