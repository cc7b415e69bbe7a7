"""The controller bench's adaptation event row times real fits, not early returns."""

import re

from screwlfd_drake.bench import controller as bench
from screwlfd_drake.systems import online_screw_adaptation as adaptation


def test_the_timed_adaptation_events_each_fit_a_full_window(monkeypatch):
    fits = []
    real = adaptation.fit_window_screw

    def counted(R, p, *args, **kwargs):
        fits.append(len(p))
        return real(R, p, *args, **kwargs)

    monkeypatch.setattr(adaptation, "fit_window_screw", counted)
    [(label, value)] = bench._adaptation_event_rows(quick=True)
    assert "fit event alone (window 500 poses" in label
    median, longest = (int(x) for x in re.match(r"(\d+) / (\d+) us", value).groups())
    assert 0 < median <= longest
    # The quick run times the 25 events after the window is full: each one a fit of 500 poses.
    assert fits[-25:] == [500] * 25
