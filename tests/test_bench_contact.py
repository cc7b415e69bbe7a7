"""The contact bench's peg variants: the point one is the peg task's own
geometry, the hydroelastic one a compliant peg in a rigid hole."""

import numpy as np
import pytest
from pydrake.geometry import Role

from screwlfd_drake.bench.contact import make_variant
from screwlfd_drake.station.config import StationConfig
from screwlfd_drake.station.sim_station import build_sim_station, make_simulator
from screwlfd_drake.tasks import make_task


def _collision_shapes(station, body_name):
    plant, sg = station.plant, station.scene_graph
    inspector = sg.model_inspector()
    frame = plant.GetBodyFrameIdOrThrow(plant.GetBodyByName(body_name).index())
    return {inspector.GetName(g).split("::")[-1]: inspector.GetShape(g)
            for g in inspector.GetGeometries(frame, Role.kProximity)}


def test_point_variant_at_the_task_clearance_is_the_peg_tasks_geometry():
    ours = build_sim_station(make_variant("point", 0.001))
    task = build_sim_station(make_task("peg"))
    for body in ("peg", "hole"):
        a, b = _collision_shapes(ours, body), _collision_shapes(task, body)
        assert sorted(a) == sorted(b)
        for name in a:
            assert type(a[name]) is type(b[name])
            ia, ib = ours.scene_graph.model_inspector(), task.scene_graph.model_inspector()
            ga = next(g for g in ia.GetGeometries(ours.plant.GetBodyFrameIdOrThrow(
                ours.plant.GetBodyByName(body).index()), Role.kProximity)
                if ia.GetName(g).endswith(name))
            gb = next(g for g in ib.GetGeometries(task.plant.GetBodyFrameIdOrThrow(
                task.plant.GetBodyByName(body).index()), Role.kProximity)
                if ib.GetName(g).endswith(name))
            np.testing.assert_allclose(ia.GetPoseInFrame(ga).GetAsMatrix4(),
                                       ib.GetPoseInFrame(gb).GetAsMatrix4(), atol=1e-15)


def test_hydroelastic_variant_is_one_compliant_peg_in_a_rigid_hole_of_the_clearance():
    config = StationConfig(contact_model="hydroelastic_with_fallback")
    station = build_sim_station(make_variant("hydroelastic", 0.0004), config=config)
    inspector = station.scene_graph.model_inspector()
    peg = _collision_shapes(station, "peg")
    assert list(peg) == ["peg"]
    peg_frame = station.plant.GetBodyFrameIdOrThrow(station.plant.GetBodyByName("peg").index())
    (g_peg,) = inspector.GetGeometries(peg_frame, Role.kProximity)
    assert inspector.GetProximityProperties(g_peg).GetProperty(
        "hydroelastic", "hydroelastic_modulus") > 0
    hole = _collision_shapes(station, "hole")
    # Wall inner faces 0.2 mm from the 20 mm peg's on each side.
    assert hole["wall_x+1"].width() == pytest.approx(0.015)
    frame = station.plant.GetBodyFrameIdOrThrow(station.plant.GetBodyByName("hole").index())
    for g in inspector.GetGeometries(frame, Role.kProximity):
        props = inspector.GetProximityProperties(g)
        assert props.HasProperty("hydroelastic", "compliance_type")
        if inspector.GetName(g).endswith("wall_x+1"):
            x = inspector.GetPoseInFrame(g).translation()[0]
            assert x - 0.0075 == pytest.approx(0.0102)
    # It simulates: a few steps of the held peg in free space, the arm held.
    simulator = make_simulator(station.diagram, station)
    context = simulator.get_mutable_context()
    station.diagram.GetInputPort("panda.position").FixValue(context, station.q0)
    simulator.AdvanceTo(0.01)


def test_an_unknown_contact_model_is_refused():
    with pytest.raises(ValueError, match="point or hydroelastic"):
        make_variant("rigid", 0.001)
