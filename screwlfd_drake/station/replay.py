"""Meshcat on localhost: quiet unless asked for live, the task framed, HTML replays.

    make_meshcat()                  a localhost server; Drake's "listening at"
                                    line only when `set_live_viewer(True)`
    stage_task(meshcat, plant, X_WO)  a table under the arm, a stand under
                                    the fixture, the camera at a person's
                                    viewpoint 0.5 m from the fixture
    write_html_replay(...)          the recording as one standalone HTML file

The camera is set as Meshcat properties, so the live viewer and every
replay (trial and `demo --html`) open on the same view.
"""

import logging
from pathlib import Path

import numpy as np

from screwlfd_drake.demonstrations.atomic_write import atomic_write

# The person's eye from the fixture frame O's origin, m: in front of the
# robot (+x), a little to its right and above, 0.50 m from O.
EYE_FROM_FIXTURE = np.array([0.40, -0.22, 0.20])
# Aim above the entrance, between the fixture and the approaching hand.
TARGET_FROM_FIXTURE = np.array([0.0, 0.0, 0.05])
# three.js zoom: narrows Meshcat's 75 deg field of view to about 50 deg.
ZOOM = 1.6
STAND_WIDTH_M = 0.07
TABLE_TOP = ((0.35, 0.0), (1.0, 0.9), 0.04)    # centre xy, size xy, thickness, m

_live = [False]


def set_live_viewer(on=True):
    """`--meshcat`: Meshcat servers announce their URL for a live viewer."""
    _live[0] = bool(on)


def live_viewer():
    """Whether a live viewer was asked for (then a Meshcat runs even without --html)."""
    return _live[0]


def make_meshcat():
    """A Meshcat server bound to localhost (never to other interfaces)."""
    from pydrake.geometry import Meshcat, MeshcatParams
    params = MeshcatParams()
    params.host = "localhost"
    if live_viewer():
        return Meshcat(params)
    # Drake announces the URL at INFO; no one connects to a replay's server.
    drake_log = logging.getLogger("drake")
    level = drake_log.level
    drake_log.setLevel(max(level, logging.WARNING))
    try:
        return Meshcat(params)
    finally:
        drake_log.setLevel(level)


def _lowest_z(shape, X_WG):
    """The lowest world z of a Box, Cylinder or Sphere at X_WG (None otherwise)."""
    from pydrake.geometry import Box, Cylinder, Sphere
    R, p = X_WG.rotation().matrix(), X_WG.translation()
    if isinstance(shape, Box):
        half = np.array([shape.width(), shape.depth(), shape.height()]) / 2
        return p[2] - np.abs(R[2]) @ half
    if isinstance(shape, Cylinder):
        # The rim's lowest point: radius across the tilted axis, half length along it.
        axis_z = R[2, 2]
        return p[2] - shape.radius() * np.sqrt(max(0.0, 1 - axis_z ** 2)) \
            - abs(axis_z) * shape.length() / 2
    if isinstance(shape, Sphere):
        return p[2] - shape.radius()
    return None


def fixture_bottom_z(plant, scene_graph):
    """The lowest point of the bodies welded to the world (the fixture), m."""
    context = plant.CreateDefaultContext()
    inspector = scene_graph.model_inspector()
    lows = []
    for body in plant.GetBodiesWeldedTo(plant.world_body()):
        if body.index() == plant.world_body().index():
            continue
        X_WB = plant.EvalBodyPoseInWorld(context, body)
        for g in plant.GetVisualGeometriesForBody(body):
            z = _lowest_z(inspector.GetShape(g), X_WB @ inspector.GetPoseInFrame(g))
            if z is not None:
                lows.append(z)
    return min(lows) if lows else None


def stage_task(meshcat, plant, scene_graph, X_WO):
    """Table, fixture stand and camera; call once the plant is finalized."""
    from pydrake.geometry import Box, Rgba
    from pydrake.math import RigidTransform
    (cx, cy), (sx, sy), thickness = TABLE_TOP
    meshcat.SetObject("/scene/table", Box(sx, sy, thickness), Rgba(0.62, 0.50, 0.38, 1.0))
    meshcat.SetTransform("/scene/table", RigidTransform([cx, cy, -thickness / 2]))
    p_WO = X_WO.translation()
    bottom = fixture_bottom_z(plant, scene_graph)
    if bottom is not None and bottom > 0.002:
        meshcat.SetObject("/scene/stand", Box(STAND_WIDTH_M, STAND_WIDTH_M, bottom),
                          Rgba(0.45, 0.47, 0.50, 1.0))
        meshcat.SetTransform("/scene/stand", RigidTransform([p_WO[0], p_WO[1], bottom / 2]))
    # The grid would z-fight the table top; the world axes cross the table.
    meshcat.SetProperty("/Grid", "visible", False)
    meshcat.SetProperty("/Axes", "visible", False)
    meshcat.SetCameraPose(p_WO + EYE_FROM_FIXTURE, p_WO + TARGET_FROM_FIXTURE)
    meshcat.SetProperty("/Cameras/default/rotated/<object>", "zoom", ZOOM)


def write_html_replay(meshcat, visualizer, path):
    """Publishes the visualizer's recording and writes Meshcat's static HTML, atomically."""
    visualizer.StopRecording()
    visualizer.PublishRecording()
    html = meshcat.StaticHtml()
    atomic_write(Path(path), lambda f: f.write(html))
