"""The replay's view: a person's viewpoint 0.5 m from the fixture, table and stand drawn."""

import numpy as np
import pytest

from screwlfd_drake.station import replay
from screwlfd_drake.station.sim_station import build_sim_station
from screwlfd_drake.tasks import make_task


def test_the_eye_is_half_a_metre_from_the_fixture_in_front_of_the_robot():
    assert np.linalg.norm(replay.EYE_FROM_FIXTURE) == pytest.approx(0.5, abs=0.01)
    assert replay.EYE_FROM_FIXTURE[0] > 0 and replay.EYE_FROM_FIXTURE[2] > 0


@pytest.mark.usefixtures("meshcat_allowed")
def test_a_station_replay_opens_on_the_task():
    meshcat = replay.make_meshcat()
    station = build_sim_station(make_task("lock"), meshcat=meshcat)
    # The housing's lowest face: the stand reaches up to it.
    bottom = replay.fixture_bottom_z(station.plant, station.scene_graph)
    assert bottom == pytest.approx(0.064, abs=0.002)
    html = meshcat.StaticHtml()
    assert html.count("data:application/octet-binary") > 3
    for path in ("/scene/table", "/scene/stand"):
        assert meshcat.HasPath(path), path
