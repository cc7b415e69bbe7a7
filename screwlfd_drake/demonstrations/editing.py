"""A demonstration edited in time: resampled, sliced, cut unfinished, regrasps stitched."""

from dataclasses import dataclass

import numpy as np

from screwlfd_drake import geometry
from screwlfd_drake.demonstrations.demonstration import Demonstration
from screwlfd_drake.errors import UserError
from screwlfd_drake.demonstrations.contact import contact_onset_index, last_contact_index


def _map_indices(idx, t_old, t_new):
    """Sample indices of t_old mapped to the nearest sample of t_new."""
    if idx is None:
        return None
    idx = np.atleast_1d(np.asarray(idx, dtype=int))
    times = t_old[idx]
    j = np.clip(np.searchsorted(t_new, times), 1, len(t_new) - 1)
    nearest = np.where(np.abs(t_new[j - 1] - times) <= np.abs(t_new[j] - times), j - 1, j)
    return nearest


def resample(demo, rate_hz):
    """The demonstration on a uniform time grid at `rate_hz`, from its first sample.

    Positions and wrenches are interpolated linearly, orientations by slerp,
    gripper_closed by the previous sample; ground-truth indices move to the
    nearest new sample.
    """
    if not rate_hz > 0:
        raise UserError(f"resampling rate must be positive, got {rate_hz}")
    t = np.asarray(demo.t, dtype=float)
    n_new = int(np.floor((t[-1] - t[0]) * rate_hz + 1e-9)) + 1
    t_new = t[0] + np.arange(n_new) / rate_hz
    j = np.clip(np.searchsorted(t, t_new, side="right") - 1, 0, len(t) - 2)
    u = np.clip((t_new - t[j]) / (t[j + 1] - t[j]), 0.0, 1.0)

    def lerp(a):
        a = np.asarray(a, dtype=float)
        return a[j] + (a[j + 1] - a[j]) * u[:, None]

    quat = geometry.quaternion_slerp(demo.quat_WE[j], demo.quat_WE[j + 1], u)
    quat = geometry.quaternion_sign_continuity(quat)
    gripper = None
    if demo.gripper_closed is not None:
        gripper = np.asarray(demo.gripper_closed, dtype=float)[np.where(u >= 1.0, j + 1, j)]
    boundaries = _map_indices(demo.boundaries, t, t_new)
    if boundaries is not None:
        boundaries = np.unique(boundaries)
    onset = _map_indices(demo.contact_onset, t, t_new)
    return Demonstration(t=t_new, p_WE=lerp(demo.p_WE), quat_WE=quat,
                         force_E=lerp(demo.force_E), torque_E=lerp(demo.torque_E),
                         gripper_closed=gripper, boundaries=boundaries,
                         contact_onset=None if onset is None else int(onset[0]))


def contact_phase(demo, threshold_n=None):
    """(onset, end) sample indices of the contact phase, end exclusive.

    Onset is the first sample with |force_E| >= threshold (2.5 N by default),
    end one past the last such sample. UserError if there is none.
    """

    onset = contact_onset_index(demo.force_E, threshold_n)
    return onset, last_contact_index(demo.force_E, threshold_n) + 1


def slice_demo(demo, start, end):
    """Samples start..end-1 of a demonstration; ground truth re-indexed and clipped."""
    n = demo.num_samples
    start, end = max(0, int(start)), min(n, int(end))
    b = None
    if demo.boundaries is not None:
        b = np.asarray(demo.boundaries, dtype=int)
        b = b[(b >= start) & (b < end)] - start
    onset = demo.contact_onset
    if onset is not None:
        onset = onset - start if start <= onset < end else None
    g = None if demo.gripper_closed is None else demo.gripper_closed[start:end].copy()
    return Demonstration(t=demo.t[start:end].copy(), p_WE=demo.p_WE[start:end].copy(),
                         quat_WE=demo.quat_WE[start:end].copy(),
                         force_E=demo.force_E[start:end].copy(),
                         torque_E=demo.torque_E[start:end].copy(),
                         gripper_closed=g, boundaries=b, contact_onset=onset)


def truncate(demo, fraction, threshold_n=None):
    """An unfinished demonstration: keep up to onset + fraction of the contact phase.

    The contact phase runs from the first to the last sample whose force is
    above the contact threshold; `fraction` in (0, 1] of its samples are kept
    after the onset, everything later (including any release and retreat) is
    dropped; fraction 1 is the complete demonstration, returned whole.
    Ground-truth boundaries past the cut are dropped.
    """
    fraction = float(fraction)
    if not 0.0 < fraction <= 1.0:
        raise UserError(f"truncation fraction must be in (0, 1], got {fraction}")
    onset, end = contact_phase(demo, threshold_n)
    keep = onset + max(1, int(round(fraction * (end - onset))))
    if fraction == 1.0:
        keep = demo.num_samples
    return slice_demo(demo, 0, keep)


@dataclass
class Stitched:
    """A regrasp-stitched, grasped-only trajectory.

    demo: the stitched samples as a Demonstration (times and wrenches of the
    original samples, poses chained across regrasps); index: for each stitched
    sample the index of the original sample; intervals: the grasp intervals
    (start, end) of the original used.
    """

    demo: Demonstration
    index: np.ndarray
    intervals: list


def stitch_regrasps(demo, intervals=None):
    """Chain the grasped intervals into one continuous trajectory (the paper's eq.).

    For the k-th sample of a grasp interval starting at T_0:
    dT_k = T_0^-1 T_k and T'_k = T'_last dT_k, with T'_last the last stitched
    pose of the previous interval; the first interval is kept as it is.
    `intervals` defaults to the gripper_closed intervals.
    """
    intervals = demo.grasp_intervals() if intervals is None else list(intervals)
    if not intervals:
        raise UserError("the gripper is never closed: nothing to stitch")
    R, p = demo.poses()
    Rs, ps, idx = [], [], []
    R_last, p_last = None, None
    for a, b in intervals:
        Ri, pi = R[a:b], p[a:b]
        if R_last is not None:
            R0i, p0i = geometry.inverse(Ri[0], pi[0])
            dR, dp = geometry.compose(R0i, p0i, Ri, pi)
            Ri, pi = geometry.compose(R_last, p_last, dR, dp)
        Rs.append(Ri)
        ps.append(pi)
        idx.append(np.arange(a, b))
        R_last, p_last = Ri[-1], pi[-1]
    index = np.concatenate(idx)
    Rs, ps = np.concatenate(Rs), np.concatenate(ps)
    onset = None
    if demo.contact_onset is not None and demo.contact_onset in set(index.tolist()):
        onset = int(np.flatnonzero(index == demo.contact_onset)[0])
    b = None
    if demo.boundaries is not None:
        pos = {int(k): i for i, k in enumerate(index)}
        b = np.array(sorted(pos[int(k)] for k in demo.boundaries if int(k) in pos), dtype=int)
    out = Demonstration(t=demo.t[index], p_WE=ps,
                        quat_WE=geometry.quaternion_sign_continuity(
                            geometry.rotation_to_quaternion(Rs)),
                        force_E=demo.force_E[index], torque_E=demo.torque_E[index],
                        gripper_closed=np.ones(len(index)), boundaries=b, contact_onset=onset)
    return Stitched(demo=out, index=index, intervals=intervals)
