import numpy as np

from screwlfd_drake.systems.modes import PoseSource
from screwlfd_drake.systems.pose_selector import PoseSelector
from tests.systems.helpers import advance_ticks, pose, simulator_for

A = pose((0.1, 0.0, 0.0), (1.0, 0.0, 0.0))
B = pose((0.0, 0.2, 0.0), (0.0, 2.0, 0.0))


def test_selects_the_named_input_and_holds_it():
    system = PoseSelector(["a", "b"])
    simulator, context = simulator_for(system)
    system.GetInputPort("X_WE_a").FixValue(context, A)
    system.GetInputPort("X_WE_b").FixValue(context, B)
    out = system.GetOutputPort("X_WE_selected")
    source = system.GetInputPort("source")
    source.FixValue(context, [1])
    assert np.allclose(out.Eval(context).GetAsMatrix4(), B.GetAsMatrix4())
    advance_ticks(simulator, 2)
    source.FixValue(context, [PoseSource.HOLD])
    system.GetInputPort("X_WE_b").FixValue(context, A)  # moving on must not matter
    advance_ticks(simulator, 5)
    assert np.allclose(out.Eval(context).GetAsMatrix4(), B.GetAsMatrix4())
    source.FixValue(context, [0])
    assert np.allclose(out.Eval(context).GetAsMatrix4(), A.GetAsMatrix4())
