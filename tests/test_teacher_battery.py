"""The battery demonstration: three contact phases, the spring compressed, cell seated."""

import os

import numpy as np
import pytest

from screwlfd_drake.demonstrations.demonstration import load_demonstration
from screwlfd_drake.paths import DATA_DIR
from screwlfd_drake.teacher.battery import demonstrate_battery, spring_compression_during_demo


@pytest.fixture
def meshcat_allowed(monkeypatch):
    """A localhost Meshcat for the replay: under DRAKE_ALLOW_NETWORK=none (CI)
    allow only `meshcat`, so that package downloads stay disabled."""
    if os.environ.get("DRAKE_ALLOW_NETWORK") == "none":
        monkeypatch.setenv("DRAKE_ALLOW_NETWORK", "meshcat")


def test_demonstration_seats_the_cell_with_plausible_forces_and_ground_truth(tmp_path, meshcat_allowed):
    html = tmp_path / "battery.html"
    demo, report = demonstrate_battery(seed=0, html=html)
    assert html.stat().st_size > 10000 and "meshcat" in html.read_text()[:20000].lower()
    assert report.success
    assert report.peak_force_N < 25.0                 # parameters.yaml battery force limit
    assert report.onset_force_N >= 2.5
    # Ground truth: the onset starts the slide, then tilt and seat segments follow.
    assert len(demo.boundaries) == 3 and demo.boundaries[0] == demo.contact_onset
    assert np.all(np.diff(demo.boundaries) > 300)
    assert np.all(demo.force_norm()[:demo.contact_onset - 50] < 2.5)


def test_spring_is_compressed_during_the_demonstration_and_stays_preloaded():
    t, compression = spring_compression_during_demo(seed=0)
    assert compression.max() > 0.005
    assert 0.0015 < compression[-1] < 0.0035       # seated cell against a 3 mm preload


@pytest.mark.parametrize("seed", range(5))
def test_bundled_battery_demonstrations_have_three_segments_and_plausible_forces(seed):
    demo = load_demonstration(DATA_DIR / f"battery_{seed}.npz")
    assert len(demo.boundaries) == 3 and demo.boundaries[0] == demo.contact_onset
    force = demo.force_norm()
    assert force[demo.contact_onset] >= 2.5 and force.max() < 25.0
    assert np.all(force[:demo.contact_onset - 50] < 2.5)
