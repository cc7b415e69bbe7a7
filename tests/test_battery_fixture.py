"""The battery fixture: model numbers, success checks on set states, spring physics."""

import numpy as np
import pytest
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
from pydrake.multibody.tree import ForceElementIndex, PrismaticSpring
from pydrake.systems.framework import DiagramBuilder

from screwlfd_drake.tasks.battery_fixture import GEOMETRY, X_FB_seated, add_battery_fixture
from screwlfd_drake.tasks.stand_scenarios import X_FB_pivot, run_battery_on_stand

X_WF = RigidTransform(RotationMatrix.MakeZRotation(0.3), [0.4, -0.1, 0.05])


@pytest.fixture(scope="module")
def built():
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, 0.001)
    fixture = add_battery_fixture(plant, X_WF)
    plant.Finalize()
    diagram = builder.Build()
    return plant, scene_graph, fixture, diagram


def _box_size(plant, scene_graph, body, name):
    inspector = scene_graph.model_inspector()
    for gid in plant.GetCollisionGeometriesForBody(body):
        if inspector.GetName(gid).endswith(name):
            return np.array(inspector.GetShape(gid).size()), inspector.GetPoseInFrame(gid)
    raise KeyError(name)


def test_geometry_mirrors_the_model_files(built):
    plant, scene_graph, fixture, _ = built
    g = GEOMETRY
    inspector = scene_graph.model_inspector()
    spheres = [gid for gid in plant.GetCollisionGeometriesForBody(fixture.battery)
               if "edge_" in inspector.GetName(gid)]
    extent = np.max([np.abs(inspector.GetPoseInFrame(gid).translation())
                     + inspector.GetShape(gid).radius() for gid in spheres], axis=0)
    np.testing.assert_allclose(2 * extent, g.cell_size)
    # The core box closes the faces 0.3 mm inside them (decisions F4b).
    core, X_BC = _box_size(plant, scene_graph, fixture.battery, "core")
    np.testing.assert_allclose(core, np.asarray(g.cell_size) - 0.0006, atol=1e-9)
    np.testing.assert_allclose(X_BC.translation(), 0.0)
    assert fixture.battery.default_mass() == pytest.approx(g.cell_mass)
    size, X = _box_size(plant, scene_graph, fixture.bed, "wall_positive")
    assert X.translation()[0] + size[0] / 2 == pytest.approx(g.positive_wall_x)
    assert size[2] == pytest.approx(g.rim_height)
    size, X = _box_size(plant, scene_graph, fixture.bed, "wall_left")
    assert X.translation()[1] - size[1] / 2 == pytest.approx(g.cavity_half_width)
    assert size[2] == pytest.approx(g.rim_height)
    X_FP0 = fixture.spring.frame_on_child().body().EvalPoseInWorld(plant.CreateDefaultContext())
    assert (X_WF.inverse() @ X_FP0).translation()[0] == pytest.approx(g.plate_rest_x)
    assert fixture.spring.position_upper_limits()[0] == pytest.approx(g.plate_travel)
    size, X = _box_size(plant, scene_graph, fixture.spring.frame_on_child().body(), "plate")
    assert X.translation()[2] + size[2] / 2 == pytest.approx(g.plate_top)
    assert g.plate_top < g.cell_size[2]   # the top end edge is above the plate
    springs = [plant.get_force_element(ForceElementIndex(i))
               for i in range(plant.num_force_elements())]
    (spring,) = [s for s in springs if isinstance(s, PrismaticSpring)]
    assert spring.stiffness() == pytest.approx(g.spring_stiffness)
    assert spring.nominal_position() == pytest.approx(g.spring_reference)


def _context_with_cell(built, X_FB):
    plant, _, fixture, diagram = built
    context = plant.CreateDefaultContext()
    plant.SetFreeBodyPose(context, fixture.battery, X_WF @ X_FB)
    return plant, fixture, context


def test_seated_cell_is_inserted_not_extracted(built):
    plant, fixture, context = _context_with_cell(built, X_FB_seated())
    # Seated against the wall, 3 mm of the 65 mm cell lie where the plate rests.
    assert fixture.left_surface_inside_fraction(plant, context) == pytest.approx(
        1 - 0.0025 / 0.065, abs=0.02)
    assert fixture.inserted(plant, context)
    assert not fixture.extracted(plant, context)


def test_cell_tilted_on_the_spring_is_not_inserted(built):
    plant, fixture, context = _context_with_cell(built, X_FB_pivot(0.029, 0.0, np.deg2rad(20)))
    assert fixture.left_surface_inside_fraction(plant, context) < 0.6
    assert not fixture.inserted(plant, context)
    assert not fixture.extracted(plant, context)


def test_cell_beside_the_bed_is_not_inside(built):
    beside = RigidTransform(X_FB_seated().translation() + [0.0, 0.025, 0.0])
    plant, fixture, context = _context_with_cell(built, beside)
    assert fixture.left_surface_inside_fraction(plant, context) == 0.0
    assert not fixture.inserted(plant, context)


def test_lifted_cell_is_extracted_only_above_the_rim(built):
    seated = X_FB_seated()
    for lift, extracted in [(0.005, False), (0.0115, False), (0.0125, True), (0.05, True)]:
        X = RigidTransform(seated.translation() + [0, 0, lift])
        plant, fixture, context = _context_with_cell(built, X)
        assert fixture.extracted(plant, context) == extracted, lift
        assert not (fixture.inserted(plant, context) and extracted)


def test_scripted_insertion_compresses_the_spring_and_seats_the_cell():
    log = run_battery_on_stand(reverse=False)
    compression = log["compression"]
    assert compression.max() > 0.005          # well past the seated cell's 3 mm
    assert log["spring_force"].max() > 2.5 + GEOMETRY.spring_stiffness * 0.003
    # The plate is still pushed back at the end by the seated cell.
    assert 0.002 < compression[-1] < 0.0035
    assert log["inserted"][-1] and not log["inserted"][0]
    # The phases come in order: the spring is pushed back past the seated
    # cell's 3 mm before the cell is in (it clears the positive-end wall only so).
    first_in = np.flatnonzero(log["inserted"])[0]
    assert compression[:first_in].max() > 0.004


def test_scripted_extraction_pushes_against_the_spring():
    log = run_battery_on_stand(reverse=True)
    assert log["inserted"][0] and not log["extracted"][0]
    seated = log["compression"][0]
    assert log["compression"].max() > seated + 0.002
    assert log["extracted"][-1]
    assert abs(log["compression"][-1]) < 1e-4   # plate back on its rest stop


def _min_distance_to(built, X_FB, plate_q, body):
    """Smallest signed distance between the cell and `body`'s geometries, m."""
    plant, scene_graph, fixture, diagram = built
    context = diagram.CreateDefaultContext()
    plant_context = plant.GetMyMutableContextFromRoot(context)
    plant.SetFreeBodyPose(plant_context, fixture.battery, X_WF @ X_FB)
    fixture.spring.set_translation(plant_context, plate_q)
    query = scene_graph.get_query_output_port().Eval(
        scene_graph.GetMyContextFromRoot(context))
    cell = set(plant.GetCollisionGeometriesForBody(fixture.battery))
    other = set(plant.GetCollisionGeometriesForBody(body))
    return min(p.distance for p in query.ComputeSignedDistancePairwiseClosestPoints(0.05)
               if {p.id_A, p.id_B} & cell and {p.id_A, p.id_B} & other)


@pytest.mark.parametrize("tilt_deg, touches", [(10.0, True), (30.0, True), (65.0, False)])
def test_cell_tilted_up_about_its_top_end_edge_swings_off_the_spring_plate(
        built, tilt_deg, touches):
    # The reverse skill's tilt: the seated cell pushed 4 mm on towards the
    # spring (7 mm past the plate's rest), then turned positive end up about
    # its top end edge. The plate follows the end face to its rest stop; the
    # cell is free of it once no part of the cell is where the plate rests.
    g = GEOMETRY
    flat = RigidTransform(X_FB_seated().translation() + [0.004, 0.0, 0.0])
    edge = flat.translation() + [g.cell_size[0] / 2, 0.0, g.cell_size[2] / 2]
    R = RotationMatrix.MakeYRotation(np.radians(tilt_deg))
    X_FB = RigidTransform(R, edge - R @ edge) @ flat
    plate = built[2].spring.frame_on_child().body()
    distance = _min_distance_to(built, X_FB, 0.0, plate)
    assert (distance < 0.0) == touches, distance
    if not touches:   # nor does it touch the bed: free
        assert _min_distance_to(built, X_FB, 0.0, built[2].bed) > 0.0
