"""Synthetic kinesthetic demonstrations from known constant-screw sequences.

Used by the tests (known ground truth for segmentation and fitting), by
`scripts/make_synthetic_demo.py` (the bundled demonstration) and by the
learning benchmark. A demonstration is:

  free-space approach (min-jerk, no force)
  -> contact onset (|force| jumps above 2.5 N and stays above it)
  -> a short press, then motions 1..K, each a constant screw in the frame of
     its own start pose, with a human-like speed profile (min-jerk with a
     random monotone time warp), separated by dwells of 0.2 to 1 s
  -> a final dwell, and optionally a release and free-space retreat.

Noise is physiological tremor: band-limited (6-12 Hz) Gaussian noise of the
given RMS on position (0.1 mm) and on orientation (0.1 deg), applied to the
whole trajectory, plus optional white noise.

Ground truth: `boundaries` are the samples where each motion starts (the
first one may lie after the onset by the initial press), `contact_onset` the
first contact sample; `SyntheticTruth.motions` hold the screws and
`SyntheticTruth.X_W_start` the true start pose of each motion.
"""

from dataclasses import dataclass, field

import numpy as np
from scipy.signal import butter, sosfiltfilt

from screwlfd_drake import geometry
from screwlfd_drake.demonstrations.demonstration import Demonstration, validate
from screwlfd_drake.learning.screw_fit import Primitive


@dataclass
class Motion(Primitive):
    """One ground-truth constant-screw motion: a Primitive in the frame of its
    start pose (duration_s excludes the dwells around it)."""

    def body_magnitudes(self):
        """(total rotation in rad, total EE-origin translation in m) of the motion."""
        R, p = self.displacement()
        return float(np.linalg.norm(geometry.log_so3(R))), float(np.linalg.norm(p))


@dataclass
class SyntheticTruth:
    motions: list
    boundaries: np.ndarray          # motion start samples
    motion_ends: np.ndarray         # one past the last moving sample of each motion
    contact_onset: int
    contact_end: int                # one past the last contact sample
    X_W_start: list = field(default_factory=list)  # (R, p) true start pose per motion


def _unit(v):
    return v / np.linalg.norm(v)


def _random_unit(rng):
    return _unit(rng.standard_normal(3))


def random_motion(rng, kind=None):
    """One random motion: pure translation, pure rotation (h = 0) or general screw."""
    if kind is None:
        kind = rng.choice(["translation", "rotation", "screw"], p=[0.3, 0.35, 0.35])
    if kind == "translation":
        d = _random_unit(rng)
        dist = rng.uniform(0.010, 0.040)
        dur = float(np.clip(dist / rng.uniform(0.010, 0.025), 0.8, 3.0))
        return Motion("translation", d, np.zeros(3), float("inf"), dist, dur)
    s = _random_unit(rng)
    r = rng.uniform(0.0, 0.030)
    q = np.cross(s, _random_unit(rng))
    q = r * _unit(q) if np.linalg.norm(q) > 1e-6 else np.zeros(3)
    h = 0.0 if kind == "rotation" else float(rng.choice([-1, 1]) * rng.uniform(0.001, 0.010))
    angle = np.deg2rad(rng.uniform(25.0, 90.0))
    dur = float(np.clip(angle / np.deg2rad(rng.uniform(20.0, 60.0)), 0.8, 3.0))
    return Motion("screw", s, q, h, float(angle), dur)


def _direction_features(m):
    """(rotation axis or 0, translation direction or 0, rotation rad, translation m)."""
    xi = m.twist()
    rot, trans = m.body_magnitudes()
    w = xi[:3]
    v = xi[3:]
    dw = _unit(w) if np.linalg.norm(w) > 0 else np.zeros(3)
    dv = _unit(v) if np.linalg.norm(v) > 1e-12 else np.zeros(3)
    return dw, dv, rot, trans


def distinguishable(a, b, min_angle_deg=35.0):
    """Whether consecutive motions a, b differ clearly in twist direction.

    They must differ by at least min_angle_deg in the rotation axis (both
    rotating) or in the translation direction (both translating at least
    5 mm), or one must rotate (>= 20 deg) where the other does not.
    """
    c = np.cos(np.deg2rad(min_angle_deg))
    wa, va, ra, ta = _direction_features(a)
    wb, vb, rb, tb = _direction_features(b)
    rot_a, rot_b = ra > np.deg2rad(1), rb > np.deg2rad(1)
    if rot_a != rot_b:
        return max(ra, rb) >= np.deg2rad(20)
    if rot_a and rot_b and wa @ wb < c:
        return True
    if ta >= 0.005 and tb >= 0.005 and va @ vb < c:
        return True
    return False


def random_motions(rng, n):
    """n random motions, each clearly distinguishable from the one before."""
    motions = [random_motion(rng)]
    while len(motions) < n:
        m = random_motion(rng)
        if distinguishable(motions[-1], m):
            motions.append(m)
    return motions


def _warped_clock(n, rng, warp):
    """Monotone 0..1 over n samples: uniform time under a random sinusoidal warp."""
    u = np.linspace(0.0, 1.0, n)
    if warp > 0:
        k = rng.integers(1, 3)
        a = rng.uniform(-warp, warp)
        ph = rng.uniform(0, 2 * np.pi)
        uw = u + a * (np.sin(2 * np.pi * k * u + ph) - np.sin(ph)) / (2 * np.pi * k)
        uw = (uw - uw[0]) / (uw[-1] - uw[0])
        u = np.maximum.accumulate(uw)
    return u


def speed_profile(n, rng, warp=0.4):
    """Monotone progress 0..1 over n samples: min-jerk under a random time warp."""
    u = _warped_clock(n, rng, warp)
    return 10 * u**3 - 15 * u**4 + 6 * u**5


def onset_profile(n, rng, exponents=(1.5, 3.0), warp=0.3):
    """Monotone progress 0..1 over n samples with a human-like, smooth onset.

    The speed is an asymmetric bell u^a (1 - u)^b (a, b drawn from
    `exponents`; a = b = 2 is min-jerk), so a motion may start slowly and
    end quickly or the reverse; a random time warp adds speed fluctuations.
    """
    from scipy.special import betainc

    a, b = rng.uniform(*exponents, size=2)
    return betainc(a + 1.0, b + 1.0, _warped_clock(n, rng, warp))


def slow_start_profile(n, rate_hz, slow_s, ratio):
    """Progress 0..1 whose first `slow_s` seconds are `ratio` times slower than the rest.

    Speed: a slow plateau (1/ratio of the main bell's peak, smooth ramps)
    fading out after slow_s while a min-jerk bell over the remaining time
    takes over.
    """
    t = np.arange(n) / rate_hz
    T = t[-1]

    def smooth_step(x):
        x = np.clip(x, 0.0, 1.0)
        return x * x * (3 - 2 * x)

    rest = np.clip((t - slow_s) / (T - slow_s), 0.0, 1.0)
    bell = 16 * rest**2 * (1 - rest) ** 2      # min-jerk speed shape, peak 1
    slow = smooth_step(t / 0.25) * (1 - smooth_step((t - slow_s) / 0.3)) / ratio
    v = bell + slow
    prog = np.concatenate([[0.0], np.cumsum(0.5 * (v[1:] + v[:-1]))])
    return prog / prog[-1]


def _tremor(rng, n, rate_hz, rms, band=(6.0, 12.0)):
    """(n, 3) band-limited Gaussian noise with the given RMS per axis."""
    if rms <= 0:
        return np.zeros((n, 3))
    nyq = rate_hz / 2
    hi = min(band[1], 0.9 * nyq)
    lo = min(band[0], 0.5 * hi)
    sos = butter(2, [lo / nyq, hi / nyq], btype="band", output="sos")
    x = sosfiltfilt(sos, rng.standard_normal((n + 2000, 3)), axis=0)[1000:-1000]
    return x * (rms / x.std(axis=0))


def make_demonstration(motions, seed=0, rate_hz=1000.0, tremor_m=1e-4, tremor_deg=0.1,
                       white_m=0.0, white_deg=0.0, dwell_s=(0.2, 1.0), approach_s=(1.0, 2.0),
                       press_s=(0.1, 0.4), final_dwell_s=0.4, retreat=False,
                       force_range_n=(4.0, 8.0), gripper=None, X_W_contact=None,
                       profile=None):
    """A Demonstration performing `motions` in contact, and its SyntheticTruth.

    gripper: optional callable(num_samples) -> gripper_closed array.
    profile: optional callable(num_samples, rng) -> progress 0..1 of each
    motion (default: `speed_profile`, min-jerk under a time warp).
    """
    rng = np.random.default_rng(seed)
    dt = 1.0 / rate_hz

    def nsamp(sec):
        return max(2, int(round(sec * rate_hz)))

    if X_W_contact is None:
        R_c = geometry.exp_so3(np.deg2rad(20) * _random_unit(rng)) @ np.diag([1.0, -1.0, -1.0])
        p_c = np.array([0.5, 0.0, 0.2]) + rng.uniform(-0.05, 0.05, 3)
    else:
        R_c, p_c = X_W_contact
    Rs, ps, forces = [], [], []

    # Free-space approach: straight line + slerp from an offset start pose.
    n_app = nsamp(rng.uniform(*approach_s))
    offset = np.array([0.0, 0.0, 1.0]) * rng.uniform(0.08, 0.15) + rng.uniform(-0.03, 0.03, 3)
    R_0 = geometry.exp_so3(np.deg2rad(rng.uniform(5, 20)) * _random_unit(rng)) @ R_c
    p_0 = p_c + offset
    u = speed_profile(n_app + 1, rng)[:-1]  # the contact pose itself is the onset sample
    w_rel = geometry.log_so3(R_0.T @ R_c)
    Rs.append(R_0 @ geometry.exp_so3(u[:, None] * w_rel))
    ps.append(p_0 + u[:, None] * (p_c - p_0))
    forces.append(np.zeros(n_app))
    onset = n_app

    def hold(R, p, n, force):
        Rs.append(np.repeat(R[None], n, axis=0))
        ps.append(np.repeat(p[None], n, axis=0))
        forces.append(np.full(n, force))

    f_level = rng.uniform(*force_range_n)
    R, p = R_c, p_c
    hold(R, p, nsamp(rng.uniform(*press_s)), f_level)
    starts, ends, X_starts = [], [], []
    for k, m in enumerate(motions):
        if k > 0:
            hold(R, p, nsamp(rng.uniform(*dwell_s)), f_level)
        n_m = nsamp(m.duration_s)
        theta = m.theta_end * (profile or speed_profile)(n_m + 1, rng)[1:]
        dR, dp = geometry.exp_se3_matrix(np.broadcast_to(m.twist(), (n_m, 6)), theta)
        starts.append(sum(len(x) for x in ps))
        X_starts.append((R.copy(), p.copy()))
        Rm, pm = geometry.compose(R, p, dR, dp)
        Rs.append(Rm)
        ps.append(pm)
        forces.append(np.full(n_m, f_level))
        ends.append(starts[-1] + n_m)
        R, p = Rm[-1], pm[-1]
    hold(R, p, nsamp(final_dwell_s), f_level)
    contact_end = sum(len(x) for x in ps)
    if retreat:
        n_r = nsamp(rng.uniform(*approach_s))
        u = speed_profile(n_r, rng)
        d = R @ np.array([0.0, 0.0, -1.0]) * rng.uniform(0.05, 0.1)
        Rs.append(np.repeat(R[None], n_r, axis=0))
        ps.append(p + u[:, None] * d)
        forces.append(np.zeros(n_r))

    R = np.concatenate(Rs)
    p = np.concatenate(ps)
    fmag = np.concatenate(forces)
    n = len(p)
    t = np.arange(n) * dt

    # Tremor on the whole trajectory: body-frame rotation noise, world position noise.
    noise_p = _tremor(rng, n, rate_hz, tremor_m) + white_m * rng.standard_normal((n, 3))
    noise_w = (_tremor(rng, n, rate_hz, np.deg2rad(tremor_deg))
               + np.deg2rad(white_deg) * rng.standard_normal((n, 3)))
    R = R @ geometry.exp_so3(noise_w)
    p = p + noise_p

    # Force in the EE frame: pressing along the tool axis, with sensor noise.
    f_dir = np.array([0.0, 0.0, -1.0])
    force = fmag[:, None] * f_dir + 0.15 * rng.standard_normal((n, 3))
    contact = fmag > 0
    force[contact] = np.where(np.linalg.norm(force[contact], axis=1, keepdims=True) < 3.0,
                              3.0 * f_dir, force[contact])
    force[~contact] = np.clip(force[~contact], -0.5, 0.5)
    torque = 0.01 * rng.standard_normal((n, 3))
    torque[contact] += 0.05 * rng.standard_normal(3)

    demo = Demonstration(t=t, p_WE=p, quat_WE=geometry.rotation_to_quaternion(R),
                         force_E=force, torque_E=torque,
                         gripper_closed=None if gripper is None else gripper(n),
                         boundaries=np.array(starts, dtype=int), contact_onset=int(onset))
    demo = validate(demo)
    truth = SyntheticTruth(motions=list(motions), boundaries=np.array(starts, dtype=int),
                           motion_ends=np.array(ends, dtype=int), contact_onset=int(onset),
                           contact_end=int(contact_end), X_W_start=X_starts)
    return demo, truth


def random_demonstration(seed, n_motions=None, **kwargs):
    """A random sequence of 1..4 motions (or n_motions) and its demonstration."""
    rng = np.random.default_rng([seed, 7])
    n = int(rng.integers(1, 5)) if n_motions is None else int(n_motions)
    return make_demonstration(random_motions(rng, n), seed=seed, **kwargs)


def long_demonstration(duration_s=30.0, seed=0, rate_hz=1000.0, **kwargs):
    """About `duration_s` seconds of demonstration (for the learning benchmark)."""
    rng = np.random.default_rng([seed, 11])
    motions = []
    total = 4.0  # approach, press, final dwell
    while total < duration_s:
        m = random_motion(rng) if not motions else None
        while m is None:
            c = random_motion(rng)
            m = c if distinguishable(motions[-1], c) else None
        motions.append(m)
        total += m.duration_s + 0.6
    return make_demonstration(motions, seed=seed, rate_hz=rate_hz, **kwargs)


def human_like_demonstration(seed, n_motions=None, **kwargs):
    """1..4 motions with smooth, variable-speed onsets after 0.1-0.4 s dwells.

    As a person demonstrates: each motion starts smoothly from rest with an
    asymmetric speed profile (`onset_profile`), the dwells between motions
    are short, and besides the tremor the sensor adds white noise (0.02 mm,
    0.02 deg per sample).
    """
    rng = np.random.default_rng([seed, 13])
    n = int(rng.integers(1, 5)) if n_motions is None else int(n_motions)
    opts = dict(dwell_s=(0.1, 0.4), white_m=2e-5, white_deg=0.02, profile=onset_profile)
    opts.update(kwargs)
    return make_demonstration(random_motions(rng, n), seed=seed, **opts)


def slow_start_insertion(seed, rate_hz=1000.0, **kwargs):
    """One insertion (a translation along the tool axis) whose first second is
    5-10x slower than the rest: one motion, one segment (issue 10)."""
    rng = np.random.default_rng([seed, 17])
    dist = rng.uniform(0.015, 0.040)
    dur = 1.0 + rng.uniform(1.0, 2.0)
    ratio = rng.uniform(5.0, 10.0)
    d = _unit(np.array([0.0, 0.0, 1.0]) + 0.1 * rng.standard_normal(3))
    motion = Motion("translation", d, np.zeros(3), float("inf"), dist, dur)
    opts = dict(white_m=2e-5, white_deg=0.02,
                profile=lambda n, _rng: slow_start_profile(n, rate_hz, 1.0, ratio))
    opts.update(kwargs)
    return make_demonstration([motion], seed=seed, rate_hz=rate_hz, **opts)
