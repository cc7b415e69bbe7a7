"""Learning speed and the reduced vs full screw fit (the `learning` bench section).

1. `learn()` on a synthetic 30 s, 1 kHz demonstration (about 14 known
   motions): total time and each stage, the median of several runs (goal:
   at most 0.3 s on an idle machine).
2. The paper's reduced-parameter fit (s, q, h, scale) against the full fit
   with one theta per sample, on the same segments: solve time (and ratio)
   and accuracy against the true screws (axis angle, axis line distance,
   pitch), both in the primitive's own frame; the same reduced problem by
   the Drake MathematicalProgram (the reference) beside it.
3. Our Cartesian DMP beside movement_primitives' CartesianDMP (when it is
   installed): the free-space part of the bundled peg demonstration and a
   smooth 5 s synthetic pose trajectory, 30 and 100 bases, the same dt;
   fit time, us per step, position / orientation RMS of the rollout over
   [0, T] and the largest distance from the goal over [T, 3T].
"""

import time

import numpy as np
from screwlfd_drake.learning.skill import learn
from screwlfd_drake.learning.screw_fit_drake import fit_segment_variant
from screwlfd_drake.learning.screw_fit import fit_segment
from screwlfd_drake.learning.config import ScrewFitConfig
from screwlfd_drake.learning.synthetic import long_demonstration
from screwlfd_drake import geometry
from screwlfd_drake.demonstrations.demonstration import load_demonstration
from screwlfd_drake.demonstrations.editing import contact_phase
from screwlfd_drake.paths import DATA_DIR
from screwlfd_drake.learning.config import DmpConfig
from screwlfd_drake.learning.dmp import CartesianDmp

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

    out = {"reduced": [], "reduced_drake": [], "full": []}
    for k, m in enumerate(truth.motions):
        if m.kind != "screw" or len(out["reduced"]) >= max_segments:
            continue
        a, b = int(truth.boundaries[k]), int(truth.motion_ends[k])
        j = int(np.argmax([max(0, min(b, e) - max(a, s)) for s, e in trace.segments]))
        s, e = trace.segments[j]
        e = min(e + 1, len(trace.p))
        for variant in out:
            prim, rep = fit_segment_variant(trace.demo.t[s:e], trace.R[s:e], trace.p[s:e],
                                            variant=variant)
            out[variant].append((rep.seconds, rep.num_variables) + _errors(prim, m))
    return {v: np.array(r) for v, r in out.items()}


def run(quick=False):

    demo, truth = long_demonstration(30.0, seed=0)
    total, stages, skill, trace = learning_times(demo, 1 if quick else 5)
    rows = [("demonstration", f"{demo.duration:.1f} s at {demo.sample_rate_hz:.0f} Hz, "
                              f"{demo.num_samples} samples, {len(truth.motions)} motions"),
            ("learn() total (median)", f"{total:.3f} s (goal <= 0.3 s idle)"),
            ("primitives found", f"{len(skill.primitives)} of {len(truth.motions)}")]
    rows += [(f"  stage: {k}", f"{v * 1e3:.1f} ms") for k, v in stages.items()]
    res = reduced_vs_full(trace, truth, 3 if quick else 8)
    red, full = res["reduced"], res["full"]
    if len(red):
        ref = res["reduced_drake"]
        rows += [
            ("screw fits compared", f"{len(red)} segments, each resampled to "
                                    f"{ScrewFitConfig().resample_points} uniform-progress samples"),
            ("reduced fit (s, q, h, scale), Gauss-Newton",
             f"{np.median(red[:, 0]) * 1e3:.2f} ms median, {int(red[0, 1])} free variables"),
            ("reduced fit, MathematicalProgram (reference)",
             f"{np.median(ref[:, 0]) * 1e3:.1f} ms median, {int(ref[0, 1])} variables"),
            ("full fit (s, q, h, theta_i)",
             f"{np.median(full[:, 0]) * 1e3:.1f} ms median, {int(np.median(full[:, 1]))} variables"),
            ("time ratio full / reduced", f"{np.median(full[:, 0] / red[:, 0]):.1f}x"),
        ]
        for name, r in (("reduced", red), ("reduced (reference)", ref), ("full", full)):
            rows.append((f"{name}: worst axis / line / pitch error",
                         f"{r[:, 2].max():.3f} deg / {r[:, 3].max():.3f} mm / "
                         f"{r[:, 4].max():.3f} mm/rad"))
    rows += dmp_rows(quick)
    return rows


# ------------------------------------------------------------ DMP side by side


def peg_free_space():
    """(t, p, quat) of the bundled peg demonstration before contact."""

    demo = load_demonstration(DATA_DIR / "peg_0.npz")
    onset, _ = contact_phase(demo, 2.5)
    q = geometry.quaternion_sign_continuity(demo.quat_WE[:onset + 1])
    return demo.t[:onset + 1] - demo.t[0], demo.p_WE[:onset + 1], q


def smooth_synthetic(duration=5.0, rate_hz=1000.0):
    """(t, p, quat): a smooth pose trajectory from rest to rest, 8 cm and 50 deg
    with a sideways bow and a wobble of the rotation axis."""

    t = np.linspace(0.0, duration, int(round(duration * rate_hz)) + 1)
    u = t / duration
    s = 10 * u**3 - 15 * u**4 + 6 * u**5
    bow = np.sin(np.pi * s)
    p = (np.array([0.45, -0.05, 0.30]) + s[:, None] * np.array([0.06, 0.04, -0.03])
         + 0.02 * bow[:, None] * np.array([0.0, 0.6, 0.8]))
    rv = (np.deg2rad(50) * s[:, None] * np.array([0.0, 0.0, 1.0])
          + np.deg2rad(10) * np.sin(2 * np.pi * s)[:, None] * np.array([1.0, 0.0, 0.0]))
    q0 = np.array([0.0, 1.0, 0.0, 0.0])
    quat = geometry.quaternion_multiply(geometry.rotvec_to_quaternion(rv), q0)
    return t, p, geometry.quaternion_sign_continuity(quat)


def _rms(P, Q, p, q):

    n = min(len(p), len(P))
    ep = np.sqrt(np.mean(np.sum((P[:n] - p[:n]) ** 2, axis=1)))
    rel = geometry.quaternion_multiply(Q[:n], geometry.quaternion_conjugate(q[:n]))
    eo = np.sqrt(np.mean(np.sum(geometry.quaternion_to_rotvec(rel) ** 2, axis=1)))
    return ep * 1e3, np.degrees(eo)


def _ours(t, p, q, n_basis, repeats):

    fits = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        dmp = CartesianDmp.learn(t, p, q, DmpConfig(n_basis=n_basis))
        fits.append(time.perf_counter() - t0)
    dt = float(t[1] - t[0])
    _, P, Q = dmp.rollout(dt=dt, duration=3 * float(t[-1]))
    s = dmp.initial_state()
    t0 = time.perf_counter()
    for _ in range(2000):
        s = dmp.step(s, dt)
    step_us = (time.perf_counter() - t0) / 2000 * 1e6
    return (np.median(fits), step_us) + _rms(P, Q, p, q) + (
        np.linalg.norm(P[len(p):] - p[-1], axis=1).max() * 1e3,
        float(np.abs(np.hstack([dmp.weights_p, dmp.weights_o])).max()))


def _peer(t, p, q, n_basis, repeats):
    from movement_primitives.dmp import CartesianDMP

    dt, T = float(t[1] - t[0]), float(t[-1])
    fits = []
    for _ in range(repeats):
        m = CartesianDMP(execution_time=T, dt=dt, n_weights_per_dim=n_basis, int_dt=dt)
        t0 = time.perf_counter()
        m.imitate(t, np.hstack([p, q]))
        fits.append(time.perf_counter() - t0)
    _, Y = m.open_loop(run_t=3 * T)
    m.reset()
    y, yd = m.current_y.copy(), m.current_yd.copy()
    t0 = time.perf_counter()
    for _ in range(2000):
        y, yd = m.step(y, yd)
    step_us = (time.perf_counter() - t0) / 2000 * 1e6
    return (np.median(fits), step_us) + _rms(Y[:, :3], Y[:, 3:], p, q) + (
        np.linalg.norm(Y[len(p):, :3] - p[-1], axis=1).max() * 1e3,
        float(np.abs(m.get_weights()).max()))


def dmp_rows(quick=False):
    """Rows of the DMP side by side (ours only when movement_primitives is missing)."""
    try:
        import movement_primitives.dmp  # noqa: F401
        peer = True
    except ImportError:
        peer = False
    rows = [("DMP side by side", "fit ms / us per step / RMS mm, deg over [0, T] / "
                                 "max from goal over [T, 3T] mm / max |w|"
             + ("" if peer else " (movement_primitives not installed: ours only)"))]
    repeats = 1 if quick else 3
    for name, traj in (("peg free space", peg_free_space()), ("synthetic 5 s", smooth_synthetic())):
        for n_basis in (30, 100):
            for who, fn in (("ours", _ours), ("movement_primitives", _peer)):
                if who != "ours" and not peer:
                    continue
                fit, us, ep, eo, drift, wmax = fn(*traj, n_basis, repeats)
                rows.append((f"  {name}, {n_basis} bases, {who}",
                             f"{fit * 1e3:.1f} ms / {us:.1f} us / {ep:.4f} mm, {eo:.4f} deg / "
                             f"{drift:.2f} mm / {wmax:.3g}"))
    return rows
