"""Adds our Panda (arm, F/T sensor, hand) to a plant; the arm-only control plant.

E, the end-effector frame every port refers to, is the Franka hand's TCP:
the centre between the fingertips, 0.1034 m beyond the hand's base, z along
the approach direction, y along the finger motion. X_WE_measured and
wrench_E_measured both refer to it.
"""

import os
from dataclasses import dataclass

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant

from screwlfd_drake.paths import MODELS_DIR

ARM_URL = "package://screwlfd_models/panda_arm.urdf"
HAND_URL = "package://screwlfd_models/panda_hand.urdf"
# Elbow-up configuration with the hand pointing down, as Franka ships it.
Q_HOME = np.array([0.0, -np.pi / 4, 0.0, -3 * np.pi / 4, 0.0, np.pi / 2, np.pi / 4])
# The hand sits on the flange turned by -45 deg about the flange axis.
X_FLANGE_SENSOR = RigidTransform(RotationMatrix.MakeZRotation(-np.pi / 4))
FINGER_OPEN = 0.04


@dataclass
class PandaHandles:
    arm: object          # ModelInstanceIndex of the 7 arm joints
    hand: object         # ModelInstanceIndex of sensor, hand and fingers
    ft_weld: object      # the WeldJoint flange -> sensor whose reaction is the F/T reading
    frame_E: object


def make_parser(plant, scene_graph=None) -> Parser:
    """A Parser that knows `package://screwlfd_models` and works offline.

    Drake 1.51's Parser constructor declares the remote `drake_models`
    package and throws under DRAKE_ALLOW_NETWORK=none when that package is
    not in the download cache, although declaring it fetches nothing. The
    policy is lifted for the constructor only; resolving any drake_models
    URL later still obeys it (and fails offline), so nothing is fetched.
    """
    saved = os.environ.pop("DRAKE_ALLOW_NETWORK", None)
    try:
        parser = Parser(plant, scene_graph) if scene_graph is not None else Parser(plant)
    finally:
        if saved is not None:
            os.environ["DRAKE_ALLOW_NETWORK"] = saved
    parser.package_map().AddPackageXml(str(MODELS_DIR / "package.xml"))
    return parser


def add_panda(plant, parser, X_WBase=RigidTransform()) -> PandaHandles:
    arm, = parser.AddModels(url=ARM_URL)
    hand, = parser.AddModels(url=HAND_URL)
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName("panda_link0", arm), X_WBase)
    weld = plant.WeldFrames(plant.GetFrameByName("panda_link8", arm),
                            plant.GetFrameByName("ft_sensor", hand), X_FLANGE_SENSOR)
    return PandaHandles(arm, hand, weld, plant.GetFrameByName("panda_hand_tcp", hand))


def X_link8_E() -> RigidTransform:
    """Pose of E on the flange, read off the hand model itself."""
    plant = MultibodyPlant(0.0)
    parser = make_parser(plant)
    hand, = parser.AddModels(url=HAND_URL)
    plant.Finalize()
    context = plant.CreateDefaultContext()
    X_SE = plant.CalcRelativeTransform(context, plant.GetFrameByName("ft_sensor"),
                                       plant.GetFrameByName("panda_hand_tcp"))
    return X_FLANGE_SENSOR @ X_SE


def make_control_plant(X_WBase=RigidTransform()):
    """The arm alone with E fixed on its flange: what DiffIK and IK need."""
    from pydrake.multibody.tree import FixedOffsetFrame
    plant = MultibodyPlant(0.0)
    arm, = make_parser(plant).AddModels(url=ARM_URL)
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName("panda_link0"), X_WBase)
    frame_E = plant.AddFrame(FixedOffsetFrame("E", plant.GetFrameByName("panda_link8"), X_link8_E()))
    plant.Finalize()
    return plant, frame_E
