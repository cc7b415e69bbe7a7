"""Meshcat on localhost with recording, written out as a standalone HTML replay."""

from pathlib import Path
from screwlfd_drake.demonstrations.atomic_write import atomic_write


def make_meshcat():
    """A Meshcat server bound to localhost (never to other interfaces)."""
    from pydrake.geometry import Meshcat, MeshcatParams
    params = MeshcatParams()
    params.host = "localhost"
    return Meshcat(params)


def write_html_replay(meshcat, visualizer, path):
    """Publishes the visualizer's recording and writes Meshcat's static HTML, atomically."""
    visualizer.StopRecording()
    visualizer.PublishRecording()
    html = meshcat.StaticHtml()
    atomic_write(Path(path), lambda f: f.write(html))
