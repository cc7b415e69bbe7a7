"""The novel-object variants (tasks/novel.py): models, success checks on set states."""

import numpy as np
import pytest
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
from pydrake.systems.framework import DiagramBuilder

from screwlfd_drake.station.sim_station import build_sim_station
from screwlfd_drake.tasks import VARIANT_NAMES, make_task
from screwlfd_drake.tasks.battery_fixture import add_battery_fixture
from screwlfd_drake.tasks.novel import GEOMETRY_14500, NovelBatteryTask
from screwlfd_drake.tasks.screw_fixture import add_screw_fixture


def start_context(name, reverse):
    station = build_sim_station(make_task(name), reverse=reverse)
    context = station.diagram.CreateDefaultContext()
    station.set_initial_state(context)
    return station, station.plant_context(context)


@pytest.mark.parametrize("name", VARIANT_NAMES)
def test_start_states_are_not_done_and_reverse_starts_at_the_goal(name):
    station, pc = start_context(name, reverse=False)
    assert not station.task.forward_success(station.plant, pc)
    station, pc = start_context(name, reverse=True)
    assert station.task.forward_success(station.plant, pc)
    assert not station.task.reverse_success(station.plant, pc)


@pytest.mark.parametrize("name", VARIANT_NAMES)
def test_each_variant_stands_elsewhere_than_its_original(name):
    from screwlfd_drake.tasks import demonstrated_task
    new, old = make_task(name).default_object_pose(), make_task(demonstrated_task(name)).default_object_pose()
    assert np.linalg.norm(new.translation()[:2] - old.translation()[:2]) > 0.05


def test_novel_peg_counts_depth_against_its_own_deeper_hole():
    station, pc = start_context("novel_peg", reverse=True)
    task, plant = station.task, station.plant
    assert task.depth(plant, pc) == pytest.approx(0.029, abs=1e-6)
    # The original's success depth (23 mm) is not enough in the 30 mm hole.
    task.depth = lambda *args: 0.027
    assert not task.forward_success(plant, pc)
    task.depth = lambda *args: 0.0285
    assert task.forward_success(plant, pc)


def test_novel_lock_opens_at_its_own_angle_with_the_longer_key():
    station, pc = start_context("novel_lock", reverse=True)
    task, plant = station.task, station.plant
    assert task.angle(plant, pc) == pytest.approx(np.deg2rad(120.0))
    assert task.key_depth(plant, pc) == pytest.approx(0.032, abs=1e-6)
    plant.GetJointByName("lock_plug").set_angle(pc, np.pi / 2)   # the original's open angle
    assert not task.forward_success(plant, pc)


def test_14500_bed_mirrors_its_model_files():
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, 0.001)
    fixture = add_battery_fixture(plant, models=NovelBatteryTask.models, geometry=GEOMETRY_14500)
    plant.Finalize()
    inspector = scene_graph.model_inspector()
    g = GEOMETRY_14500
    spheres = [i for i in plant.GetCollisionGeometriesForBody(fixture.battery)
               if "edge_" in inspector.GetName(i)]
    extent = np.max([np.abs(inspector.GetPoseInFrame(i).translation()) + inspector.GetShape(i).radius()
                     for i in spheres], axis=0)
    np.testing.assert_allclose(2 * extent, g.cell_size, atol=1e-9)
    (core,) = [i for i in plant.GetCollisionGeometriesForBody(fixture.battery)
               if inspector.GetName(i).endswith("core")]
    np.testing.assert_allclose(inspector.GetShape(core).size(), np.asarray(g.cell_size) - 0.0006,
                               atol=1e-9)
    boxes = {inspector.GetName(i).split("::")[-1]: (inspector.GetShape(i).size(), inspector.GetPoseInFrame(i))
             for i in plant.GetCollisionGeometriesForBody(fixture.bed)}
    size, X = boxes["wall_positive"]
    assert X.translation()[0] + size[0] / 2 == pytest.approx(g.positive_wall_x)
    assert size[2] == pytest.approx(g.rim_height)
    size, X = boxes["wall_left"]
    assert X.translation()[1] - size[1] / 2 == pytest.approx(g.cavity_half_width)
    plate = fixture.spring.child_body()

    assert fixture.spring.position_upper_limits()[0] == pytest.approx(g.plate_travel)
    context = plant.CreateDefaultContext()
    X_WP = plant.EvalBodyPoseInWorld(context, plate)
    assert X_WP.translation()[0] == pytest.approx(g.plate_rest_x)
    assert plant.GetBodyByName("battery").default_mass() == pytest.approx(g.cell_mass)


@pytest.mark.parametrize("name,pitch,turns", [("novel_screw", 0.00125, 5.0),
                                              ("novel_screw_pitch", 0.0010, 4.0)])
def test_novel_screws_have_their_pitch_and_length(name, pitch, turns):
    task = make_task(name)
    builder = DiagramBuilder()
    plant, _ = AddMultibodyPlantSceneGraph(builder, 0.001)
    fixture = add_screw_fixture(plant, threads_remaining=2.0, engaged_turns=task.engaged_turns,
                                sdf=task.model_file)
    plant.Finalize()
    assert fixture.pitch == pytest.approx(pitch)
    assert task.engaged_turns == turns
    context = plant.CreateDefaultContext()
    assert fixture.head_height(plant, context) == pytest.approx(2.0 * pitch)
