#!/usr/bin/env python
"""The release test's load on sensor noise alone: the median of
`wrench.contact_load` (E18's unsigned load) over Gaussian wrench noise,
filtered as ProgressAdmittance filters the probe's wrench.

    python scripts/release_noise_floor.py [--task battery] [--force-std 0.3]
        [--torque-std 0.01] [--filter-s 0.05] [--samples 20000]

Noise white at 1 kHz per channel, through y += a (x - y), a = dt / (tau + dt),
the probe's first-order filter; two axes: through E along z (a translation)
and along y 5 cm off E (a turn). Decisions E27 quotes its output.
"""

import argparse

import numpy as np

from screwlfd_drake.controller.config import controller_config_for_task
from screwlfd_drake.wrench import contact_load


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--task", default="battery")
    ap.add_argument("--force-std", type=float, default=0.3)
    ap.add_argument("--torque-std", type=float, default=0.01)
    ap.add_argument("--filter-s", type=float, default=0.05)
    ap.add_argument("--samples", type=int, default=20000)
    args = ap.parse_args()
    weights = controller_config_for_task(args.task).load_translation
    dt = 1e-3
    a = dt / (args.filter_s + dt)
    rng = np.random.default_rng(0)
    sigma = np.array([args.torque_std] * 3 + [args.force_std] * 3)
    x = rng.standard_normal((args.samples, 6)) * sigma
    y, filtered = np.zeros(6), []
    for row in x:
        y = y + a * (row - y)
        filtered.append(y.copy())
    filtered = np.array(filtered[2000:])   # past the filter's start
    print(f"{args.task} weights {weights}; filtered noise std: force "
          f"{filtered[:, 3:].std():.4f} N, torque {filtered[:, :3].std():.5f} N m")
    for s_E, q_E, name in (([0, 0, 1.0], [0, 0, 0.0], "translation along z through E"),
                           ([0, 1.0, 0], [0, 0, 0.05], "turn about y, 5 cm off E")):
        L = [contact_load(w.tolist(), s_E, q_E, weights) for w in filtered[::10]]
        print(f"  {name}: median load {np.median(L):.4f} (threshold 0.1)")


if __name__ == "__main__":
    main()
