"""The grasp held where the hand closes (decisions S9) against the snap onto a grasp pose."""

import numpy as np
import pytest
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from screwlfd_drake.errors import UserError
from screwlfd_drake.station.config import StationConfig, check_station_config
from screwlfd_drake.station.sim_station import build_sim_station, make_simulator
from screwlfd_drake.tasks.screw import ScrewTask


def _close_off_the_grasp_pose(where_closed):
    """Open the hand on the screw, turn the screw a whole turn in (1.25 mm
    down the axis, the same angle), close: the largest force the wrist reads
    in the next 20 ms, and the pose the screw is held at against where it was."""
    task = ScrewTask(threads_remaining=2.0)
    builder = DiagramBuilder()
    station = build_sim_station(task, builder=builder, config=StationConfig(
        grasp_step_deg=1.0, grasp_where_closed=where_closed))
    s = station.diagram
    q = builder.AddSystem(ConstantVectorSource(station.q0))
    builder.Connect(q.get_output_port(), s.GetInputPort("panda.position"))
    hand = builder.AddSystem(ConstantVectorSource([1.0]))
    builder.Connect(hand.get_output_port(), s.GetInputPort("hand.command"))
    simulator = make_simulator(builder.Build(), station)
    context = simulator.get_mutable_context()
    plant, screw = station.plant, task.fixture.screw
    command = hand.get_mutable_source_value(hand.GetMyMutableContextFromRoot(context))
    simulator.AdvanceTo(0.05)
    command.SetFromVector([0.0])
    simulator.AdvanceTo(0.1)
    pc = station.plant_context(context)
    assert station.grasp.active(pc) == []
    task.fixture.set_threads_remaining(plant, plant.GetMyMutableContextFromRoot(context), 1.0)
    X_ES_open = plant.CalcRelativeTransform(pc, station.panda.frame_E, screw.body_frame())
    command.SetFromVector([1.0])
    peak = 0.0
    for k in range(20):
        simulator.AdvanceTo(0.1 + 0.001 * (k + 1))
        wrench = s.GetOutputPort("wrench_E_measured").Eval(s.GetMyContextFromRoot(context))
        peak = max(peak, float(np.linalg.norm(wrench[3:])))
    (held,) = station.grasp.active(pc)
    X_ES = plant.CalcRelativeTransform(pc, station.panda.frame_E, screw.body_frame())
    return peak, X_ES_open, X_ES, held


def test_a_close_off_the_grasp_pose_holds_the_screw_where_it_is():
    peak, X_open, X_now, held = _close_off_the_grasp_pose(where_closed=True)
    assert peak < 2.0
    np.testing.assert_allclose(held.X_EH.GetAsMatrix4(), X_open.GetAsMatrix4(), atol=1e-6)
    np.testing.assert_allclose(X_now.translation(), X_open.translation(), atol=1e-4)


def test_the_snap_it_replaces():
    peak, X_open, X_now, _ = _close_off_the_grasp_pose(where_closed=False)
    assert peak > 50.0
    assert np.linalg.norm(X_now.translation() - X_open.translation()) > 1e-3


@pytest.mark.parametrize("reach_m, holds", [(0.002, False), (0.003, True)])
def test_a_close_takes_hold_only_within_reach_of_a_grasp_pose(reach_m, holds):
    task = ScrewTask(threads_remaining=2.0)
    station = build_sim_station(task, config=StationConfig(
        grasp_where_closed=True, grasp_reach_m=reach_m))
    context = station.diagram.CreateDefaultContext()
    station.set_initial_state(context)
    plant, pc = station.plant, station.plant.GetMyMutableContextFromRoot(context)
    station.grasp.set_grasp(pc, None)
    task.fixture.set_threads_remaining(plant, pc, 0.0)   # two turns in: 2.5 mm down the axis
    assert (station.grasp.nearest(pc) is not None) == holds


def test_a_bad_reach_is_named():
    with pytest.raises(UserError, match="station.grasp_reach_m: must be in"):
        check_station_config(StationConfig(grasp_reach_m=0.0))
