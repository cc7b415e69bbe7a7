"""Human-looking motion pieces: uneven bell-shaped moves and hand tremor."""

import numpy as np


def min_jerk(s):
    """Minimum-jerk progress 0 -> 1 over s in [0, 1] (bell-shaped speed)."""
    s = np.clip(s, 0.0, 1.0)
    return s ** 3 * (10 - 15 * s + 6 * s * s)


def skewed_progress(s, skew):
    """Min-jerk on a warped clock, so the speed peak comes early (skew < 1)
    or late (skew > 1), as in a person's reaching movements."""
    return min_jerk(np.clip(s, 0.0, 1.0) ** skew)


class Tremor:
    """Tremor: a few 3-8 Hz sinusoids (the arm's inertia filters the faster part) per axis, seeded.

    `amplitude_m` and `amplitude_rad` are the per-axis RMS of translation and
    rotation (about 0.1 mm and 0.1 deg for a steady hand).
    """

    def __init__(self, rng, amplitude_m=1e-4, amplitude_rad=np.deg2rad(0.1), components=3):
        self._freq = rng.uniform(3.0, 8.0, (6, components)) * 2 * np.pi
        self._phase = rng.uniform(0, 2 * np.pi, (6, components))
        # RMS of a sum of k unit sinusoids is sqrt(k/2).
        scale = np.sqrt(2.0 / components)
        self._amp = scale * np.repeat([amplitude_rad, amplitude_m], 3)[:, None] * np.ones(components)

    def __call__(self, t):
        """[rx, ry, rz, x, y, z] offset at time t."""
        return np.sum(self._amp * np.sin(self._freq * t + self._phase), axis=1)
