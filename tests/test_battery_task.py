"""BatteryTask on the simulated station: builds, starts where it says, success on states."""

import numpy as np
import pytest

from screwlfd_drake.station.sim_station import build_sim_station
from screwlfd_drake.tasks.battery import BatteryTask


@pytest.mark.parametrize("reverse", [False, True])
def test_station_starts_with_the_cell_in_the_hand(reverse):
    task = BatteryTask()
    station = build_sim_station(task, reverse=reverse)
    context = station.diagram.CreateDefaultContext()
    station.set_initial_state(context)
    plant, pc = station.plant, station.plant_context(context)
    X_WB = task.fixture.battery.EvalPoseInWorld(pc)
    X_WB_expected = station.X_WO @ task.X_OB_start(reverse)
    np.testing.assert_allclose(X_WB.GetAsMatrix4(), X_WB_expected.GetAsMatrix4(), atol=1e-9)
    # A reverse run starts seated, plate pushed back; a forward one above the bed.
    assert task.forward_success(plant, pc) == reverse
    assert task.reverse_success(plant, pc) == (not reverse)
    assert task.fixture.spring_compression(plant, pc) == pytest.approx(0.003 if reverse else 0.0)
