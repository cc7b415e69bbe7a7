"""PegTask's state checks on a bare plant: depth, forward and reverse success, clear of the hole."""

import numpy as np
import pytest
from pydrake.geometry import ProximityProperties
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
from pydrake.systems.framework import DiagramBuilder

from screwlfd_drake.tasks.peg import PEG_SIDE, TIP_IN_P, PegTask

X_WO = RigidTransform(RotationMatrix.MakeZRotation(0.3), [0.5, 0.0, 0.1])


@pytest.fixture(scope="module")
def peg_plant():
    task = PegTask()
    plant, _ = AddMultibodyPlantSceneGraph(DiagramBuilder(), 0.0)
    task.add_to_plant(plant, X_WO, ProximityProperties())
    plant.Finalize()
    return task, plant, plant.CreateDefaultContext()


def place(plant, context, tip_depth, tilt=0.0):
    """The peg pointing into the hole (P's z down), its tip centre `tip_depth` below the entrance."""
    R_OP = RotationMatrix.MakeYRotation(tilt) @ RotationMatrix.MakeXRotation(np.pi)
    p_OP = -R_OP.matrix() @ [0, 0, TIP_IN_P] + [0, 0, -tip_depth]
    plant.SetFreeBodyPose(context, plant.GetBodyByName("peg"), X_WO @ RigidTransform(R_OP, p_OP))


@pytest.mark.parametrize("depth, forward, reverse, clear", [
    (0.024, True, False, False),     # inserted
    (0.005, False, False, False),    # half way out
    (-0.001, False, False, True),    # out of the hole, just above the entrance
    (-0.003, False, True, True),     # extracted with the check's 2 mm margin
])
def test_checks_along_the_extraction(peg_plant, depth, forward, reverse, clear):
    task, plant, context = peg_plant
    place(plant, context, depth)
    assert task.depth(plant, context) == pytest.approx(depth, abs=1e-12)
    assert task.forward_success(plant, context) == forward
    assert task.reverse_success(plant, context) == reverse
    assert task.clear_of_fixture(plant, context) == clear


def test_a_tilted_peg_is_clear_only_when_its_lowest_corner_is_out(peg_plant):
    task, plant, context = peg_plant
    tilt = 0.1  # a tip-face corner hangs PEG_SIDE / 2 sin(tilt) ~ 1 mm below the centre
    place(plant, context, -0.0005, tilt)
    assert task.depth(plant, context) == pytest.approx(-0.0005, abs=1e-12)
    assert not task.clear_of_fixture(plant, context)
    place(plant, context, -(PEG_SIDE / 2 * np.sin(tilt) + 0.0002), tilt)
    assert task.clear_of_fixture(plant, context)
