"""What every teacher demonstration is checked for when it is recorded.

A demonstration is human-like and its ground truth is what the segmentation
is scored against, so a recording that breaks a rule is an error
(DemonstrationRejected), never a file:
- the task's forward success check holds at the end;
- the wrench stays within the task's limits (tasks' wrench tables: every
  sample's |F|, bending |t_xy| and |tz|); the message names each limit
  broken with its peak, the peak's time and the limit;
- the touch: the contact onset falls in the hand's contact phase (a guarded
  touch that ran out of travel without feeling the part is no touch), with
  |F| below the threshold before it and at the threshold there;
- the presses: a phase that holds still and presses reaches at least half
  of its force (one that moves while pressing, as the lock's centring,
  only leans: the key drops into the keyway under it);
- the ground truth: boundaries strictly increasing, one per segment phase
  (plus the onset if it starts a segment), the first at the onset if it
  starts one, after it otherwise; samples every 1 ms.
"""

import numpy as np

from screwlfd_drake.errors import UserError

PRESS_REACHED = 0.5         # fraction of a press phase's force it must reach


class DemonstrationRejected(UserError):
    """A teacher's demonstration broke one of the rules of this module."""


def problems(task, recording, success):
    """The rules `recording` (recorder.Recording) breaks, as short sentences."""
    demo, phase, hand = recording.demo, recording.phase, recording.hand
    out = []
    if not success:
        out.append("the task's success check failed at the end")
    wrench = np.hstack([demo.torque_E, demo.force_E])
    if not task.within_wrench_limits(wrench):
        out.append(f"the wrench left the task's limits: {', '.join(_excesses(task, demo))}")
    f = demo.force_norm()
    onset, threshold = demo.contact_onset, hand.contact_threshold_N
    if phase[onset] != hand.contact_phase:
        out.append(f"the contact was first felt in phase "
                   f"{_name(hand, phase[onset])}, not in {_name(hand, hand.contact_phase)}")
    if onset < 1 or f[:onset].max() >= threshold or f[onset] < threshold:
        out.append(f"|F| crosses {threshold} N elsewhere than at the onset (sample {onset})")
    for i, ph in enumerate(hand.phases):
        press = getattr(ph, "press_N", 0.0)     # (the screw's phases have none)
        span = np.flatnonzero(phase == i)
        if press <= 0 or len(span) == 0:
            continue
        pushed = -demo.force_E[span, 2].min()
        if ph.target is None and pushed < PRESS_REACHED * press:
            out.append(f"phase {ph.name} pressed at most {pushed:.1f} N of its {press:.1f} N")
    b = np.asarray(demo.boundaries)
    expected = len(hand.segment_phases) + bool(hand.onset_starts_segment)
    if len(b) != expected or np.any(np.diff(b) <= 0) or b[-1] >= demo.num_samples or \
            (b[0] != onset if hand.onset_starts_segment else b[0] <= onset):
        out.append(f"inconsistent ground truth: boundaries {b.tolist()}, onset {onset}, "
                   f"{expected} segments expected")
    dt = np.diff(demo.t)
    # (A script of time ends between two steps: its last interval is shorter.)
    if not (np.allclose(dt[:-1], 1e-3, atol=1e-6) and 0 < dt[-1] <= 1e-3 + 1e-6):
        out.append("samples are not 1 ms apart")
    return out


def check(task, recording, success, seed):
    """Raises DemonstrationRejected naming every rule the recording breaks."""
    found = problems(task, recording, success)
    if found:
        raise DemonstrationRejected(f"the {task.name} teacher demonstration, seed {seed}, is "
                                    f"rejected: {'; '.join(found)}")


# What the limits bound (wrench_E [tx, ty, tz, fx, fy, fz] -> per-sample
# magnitude), each named and rounded as the message gives it.
_MEASURES = (("force_limit_N", "|F|", "N", 1, lambda w: np.linalg.norm(w[:, 3:], axis=1)),
             ("torque_limit_Nm", "|t_xy|", "N m", 2, lambda w: np.linalg.norm(w[:, :2], axis=1)),
             ("tz_limit_Nm", "|tz|", "N m", 2, lambda w: np.abs(w[:, 2])))


def _excesses(task, demo):
    """One phrase per limit the wrench broke: its peak, when, and the limit
    (the loosest of the task's phases, as Task.within_wrench_limits)."""
    wrench = np.hstack([demo.torque_E, demo.force_E])
    out = []
    for key, name, unit, digits, measure in _MEASURES:
        limit = max(v[key] for v in task.wrench_limits.values())
        value = measure(wrench)
        i = int(np.argmax(value))
        if value[i] > limit:
            out.append(f"peak {name} {value[i]:.{digits}f} {unit} at t {demo.t[i]:.2f} s "
                       f"(limit {limit:g} {unit})")
    return out


def _name(hand, i):
    i = int(i)
    return hand.phases[i].name if i < len(hand.phases) else "(after the script)"
