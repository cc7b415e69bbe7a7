"""The battery demonstration: three contact phases, the spring compressed, cell seated."""

import numpy as np

from screwlfd_drake.teacher_battery import demonstrate_battery, spring_compression_during_demo


def test_demonstration_seats_the_cell_with_plausible_forces_and_ground_truth():
    demo, report = demonstrate_battery(seed=0)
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
