"""Learning speed and the reduced vs full screw fit (the `learning` bench section).

1. `learn()` on a synthetic 30 s, 1 kHz demonstration (about 14 known
   motions): total time and each stage, the median of several runs (goal:
   under 1 s on this machine).
2. The paper's reduced-parameter fit (s, q, h, scale) against the full fit
   with one theta per sample, on the same segments: solve time (and ratio)
   and accuracy against the true screws (axis angle, axis line distance,
   pitch), both in the primitive's own frame.
"""

import time

import numpy as np
from screwlfd_drake.learning.skill import learn
from screwlfd_drake.learning.screw_fit import fit_segment
from screwlfd_drake.learning.config import ScrewFitConfig
from screwlfd_drake.learning.synthetic import long_demonstration

TITLE = "Learning (offline, one demonstration)"


def _line_distance(s1, q1, s2, q2):
    return max(np.linalg.norm(np.cross(q2 - q1, s1)), np.linalg.norm(np.cross(q1 - q2, s2)))


def _errors(prim, motion):
    ang = np.degrees(np.arccos(np.clip(prim.s @ motion.s, -1.0, 1.0)))
    return ang, _line_distance(prim.s, prim.q, motion.s, motion.q) * 1e3, abs(prim.h - motion.h) * 1e3


def learning_times(demo, repeats):

    runs, totals = [], []
    skill = trace = None
    for _ in range(repeats):
        t0 = time.perf_counter()
        skill, trace = learn(demo, return_trace=True)
        totals.append(time.perf_counter() - t0)
        runs.append(trace.timings)
    stages = {k: float(np.median([r[k] for r in runs])) for k in runs[0]}
    return float(np.median(totals)), stages, skill, trace


def reduced_vs_full(trace, truth, max_segments):

    out = {"reduced": [], "full": []}
    for k, m in enumerate(truth.motions):
        if m.kind != "screw" or len(out["reduced"]) >= max_segments:
            continue
        a, b = int(truth.boundaries[k]), int(truth.motion_ends[k])
        j = int(np.argmax([max(0, min(b, e) - max(a, s)) for s, e in trace.segments]))
        s, e = trace.segments[j]
        e = min(e + 1, len(trace.p))
        for variant in out:
            prim, rep = fit_segment(trace.demo.t[s:e], trace.R[s:e], trace.p[s:e], variant=variant)
            out[variant].append((rep.seconds, rep.num_variables) + _errors(prim, m))
    return {v: np.array(r) for v, r in out.items()}


def run(quick=False):

    demo, truth = long_demonstration(30.0, seed=0)
    total, stages, skill, trace = learning_times(demo, 1 if quick else 5)
    rows = [("demonstration", f"{demo.duration:.1f} s at {demo.sample_rate_hz:.0f} Hz, "
                              f"{demo.num_samples} samples, {len(truth.motions)} motions"),
            ("learn() total (median)", f"{total:.3f} s (goal < 1 s)"),
            ("primitives found", f"{len(skill.primitives)} of {len(truth.motions)}")]
    rows += [(f"  stage: {k}", f"{v * 1e3:.1f} ms") for k, v in stages.items()]
    res = reduced_vs_full(trace, truth, 3 if quick else 8)
    red, full = res["reduced"], res["full"]
    if len(red):
        rows += [
            ("screw fits compared", f"{len(red)} segments, each resampled to "
                                    f"{ScrewFitConfig().resample_points} uniform-progress samples"),
            ("reduced fit (s, q, h, scale)",
             f"{np.median(red[:, 0]) * 1e3:.1f} ms median, {int(red[0, 1])} variables"),
            ("full fit (s, q, h, theta_i)",
             f"{np.median(full[:, 0]) * 1e3:.1f} ms median, {int(np.median(full[:, 1]))} variables"),
            ("time ratio full / reduced", f"{np.median(full[:, 0] / red[:, 0]):.1f}x"),
            ("reduced: worst axis / line / pitch error",
             f"{red[:, 2].max():.3f} deg / {red[:, 3].max():.3f} mm / {red[:, 4].max():.3f} mm/rad"),
            ("full: worst axis / line / pitch error",
             f"{full[:, 2].max():.3f} deg / {full[:, 3].max():.3f} mm / {full[:, 4].max():.3f} mm/rad"),
        ]
    return rows
