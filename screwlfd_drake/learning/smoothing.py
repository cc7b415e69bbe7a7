"""SE(3) smoothing by filtering incremental twists (the paper, Method B).

The per-step body twists xi_i = log(T_i^-1 T_{i+1}) are low-pass filtered with
a Gaussian kernel (zero phase, so boundaries do not move; no overshoot, so
the smoothed increments of a motion never point backwards, as a Butterworth
filter's ringing would make them do around a stop), and the trajectory is
re-integrated: T'_{i+1} = T'_i exp(xi'_i).
A constant-screw motion stays on its screw (its increments are one twist
times a scalar, and a linear filter keeps that form). The smoothed
trajectory is then anchored where the raw one is on average (T'_i = A C_i
with A the mean of T_i C_i^-1), so the tremor of the very first sample does
not offset all of it. The integration is a
parallel prefix product of 4x4 matrices: log2(N) batched matmuls, no Python
loop over samples.
"""

import numpy as np
from scipy.ndimage import gaussian_filter1d

from screwlfd_drake import geometry
from screwlfd_drake.learning.config import SmoothingConfig


def filter_increments(xi, rate_hz, sigma_s):
    """Gaussian smoothing (sigma in seconds) of a sequence of twists (M, 6) along axis 0."""
    xi = np.asarray(xi, dtype=float)
    sigma = sigma_s * rate_hz
    if sigma <= 0 or len(xi) < 2:
        return xi.copy()
    return gaussian_filter1d(xi, sigma, axis=0, mode="reflect", truncate=4.0)


def cumulative_product(M):
    """Prefix products M_0, M_0 M_1, ..., (N, 4, 4), by a Hillis-Steele scan."""
    C = np.array(M, dtype=float, copy=True)
    d = 1
    n = len(C)
    while d < n:
        C[d:] = C[:-d] @ C[d:]
        d *= 2
    return C


def integrate_twists(R0, p0, xi):
    """Poses (R (M+1,3,3), p (M+1,3)) from a start pose and body increments (M, 6)."""
    dR, dp = geometry.exp_se3_matrix(xi, np.ones(len(xi)))
    M = np.zeros((len(xi) + 1, 4, 4))
    M[:, 3, 3] = 1
    M[0, :3, :3], M[0, :3, 3] = R0, p0
    M[1:, :3, :3], M[1:, :3, 3] = dR, dp
    C = cumulative_product(M)
    return C[:, :3, :3], C[:, :3, 3]


def smooth_se3(R, p, rate_hz, config=None):
    """Smoothed poses (R, p) and their increments xi' (N-1, 6)."""
    config = config or SmoothingConfig()
    xi = geometry.relative_twists(R, p)
    xi_f = filter_increments(xi, rate_hz, config.sigma_s)
    C, c = integrate_twists(np.eye(3), np.zeros(3), xi_f)
    # Anchor: A_i = T_i C_i^-1 would all be equal without noise; use their mean.
    A, a = geometry.compose(R, p, *geometry.inverse(C, c))
    qa = geometry.rotation_to_quaternion(A)
    qa *= np.where(qa @ qa[0] < 0, -1.0, 1.0)[:, None]
    qm = qa.mean(axis=0)
    Am = geometry.quaternion_to_rotation(qm / np.linalg.norm(qm))
    Rs, ps = geometry.compose(Am, a.mean(axis=0), C, c)
    return Rs, ps, xi_f


def smooth_pieces(R, p, rate_hz, cuts, config=None):
    """Smooth each piece between the sample indices `cuts` on its own.

    Used at contact onset and release (and at regrasps): the motion changes
    character there, and smoothing across would smear the approach into the
    first contact segment. Returns smoothed (R, p) of the whole sequence.
    """
    n = len(p)
    edges = sorted({0, n, *[int(c) for c in cuts if 0 < int(c) < n]})
    Rs = np.empty_like(np.asarray(R, dtype=float))
    ps = np.empty_like(np.asarray(p, dtype=float))
    for a, b in zip(edges[:-1], edges[1:]):
        if b - a >= 2:
            Rs[a:b], ps[a:b], _ = smooth_se3(R[a:b], p[a:b], rate_hz, config)
        else:
            Rs[a:b], ps[a:b] = R[a:b], p[a:b]
    return Rs, ps
