"""The learned Skill, its YAML file, and `learn(demo) -> Skill` (the whole pipeline).

Pipeline (docs/design.md):

  resample to the control rate (1 kHz) if needed -> contact phase from the
  force (>= 2.5 N) -> smooth in SE(3), each phase (and grasp) on its own
  -> alignment check at onset
  -> forward DMP on start..onset; reverse DMP on the time-reversed onset..start
  -> contact phase: regrasp stitching when gripper_closed has several grasped
     intervals -> twist-direction segmentation -> screw fit per segment.

The YAML is meant to be read by a person: named fields, vectors as short
lists, floats written at repr precision so that load(save(skill)) is exact.
"""

import dataclasses
import time
from dataclasses import dataclass, field
from typing import Optional

import numpy as np
import yaml

from screwlfd_drake import __version__, geometry
from screwlfd_drake.demonstrations.atomic_write import atomic_write
from screwlfd_drake.demonstrations.demonstration import Demonstration
from screwlfd_drake.demonstrations.editing import contact_phase, resample, stitch_regrasps
from screwlfd_drake.errors import UserError
from screwlfd_drake.learning.config import InjectionConfig, LearningConfig
from screwlfd_drake.demonstrations.contact import alignment_check
from screwlfd_drake.learning.dmp import CartesianDmp
from screwlfd_drake.learning.injection import inject
from screwlfd_drake.learning.direction_features import direction_features
from screwlfd_drake.learning.screw_fit import (Primitive, accumulated_rotation, end_speed_duration,
                                              fit_segment)
from screwlfd_drake.learning.segmentation import contact_grasp_intervals, moving_at_end, segment
from screwlfd_drake.learning.smoothing import smooth_pieces

SKILL_FORMAT = "screwlfd-skill"
SKILL_VERSION = 1


@dataclass
class Skill:
    """A forward and reverse skill learned from one demonstration.

    forward_dmp: free-space motion start -> contact onset (None if the
    demonstration starts in contact); reverse_dmp: the time-reversed
    free-space motion, contact onset -> start. contact_p / contact_quat:
    X_WE at contact onset (quaternion w, x, y, z). needs_alignment: the
    alignment check found the approach blocked (run the spiral search),
    alignment_cosine its cosine, approach_axis_E the approach direction in
    the EE frame at onset. primitives: the contact phase in order, each in
    its own start frame. provenance: where it came from (demo, samples,
    segments, timings). hand_schedules: the DMP baselines' gripper replay
    per direction ({"forward": [(s, closed), ...], "reverse": ...},
    systems/hand_schedule.py); empty for ours and without a gripper channel.
    """

    forward_dmp: Optional[CartesianDmp]
    reverse_dmp: Optional[CartesianDmp]
    contact_p: np.ndarray
    contact_quat: np.ndarray
    needs_alignment: bool
    alignment_cosine: float
    approach_axis_E: np.ndarray
    primitives: list
    sample_rate_hz: float
    provenance: dict = field(default_factory=dict)
    hand_schedules: dict = field(default_factory=dict)

    def X_WE_contact(self):
        """The contact-onset pose as a RigidTransform."""
        return geometry.to_rigid_transform(geometry.quaternion_to_rotation(self.contact_quat),
                                           self.contact_p)

    def reverse_primitives(self):
        """The reverse contact phase: each twist negated, in reverse order."""
        return [p.reversed() for p in reversed(self.primitives)]

    # ---------------------------------------------------------- io

    def to_dict(self):
        def vec(a):
            return [float(x) for x in np.asarray(a).reshape(-1)]

        return {
            "format": SKILL_FORMAT,
            "version": SKILL_VERSION,
            "sample_rate_hz": float(self.sample_rate_hz),
            "contact": {"p": vec(self.contact_p), "quat_wxyz": vec(self.contact_quat),
                        "needs_alignment": bool(self.needs_alignment),
                        "alignment_cosine": float(self.alignment_cosine),
                        "approach_axis_E": vec(self.approach_axis_E)},
            "primitives": [p.to_dict() for p in self.primitives],
            "forward_dmp": None if self.forward_dmp is None else self.forward_dmp.to_dict(),
            "reverse_dmp": None if self.reverse_dmp is None else self.reverse_dmp.to_dict(),
            "provenance": _plain(self.provenance),
            **({"hand_schedules": {k: [[float(a), float(b)] for a, b in v]
                                   for k, v in self.hand_schedules.items()}}
               if self.hand_schedules else {}),
        }

    @classmethod
    def from_dict(cls, d, source="skill"):
        if not isinstance(d, dict) or d.get("format") != SKILL_FORMAT:
            raise UserError(f"{source}: not a skill file (no 'format: {SKILL_FORMAT}')")
        if d.get("version") != SKILL_VERSION:
            raise UserError(f"{source}: skill version {d.get('version')!r}, "
                            f"this program reads version {SKILL_VERSION}")
        where = "contact"
        try:
            c = d["contact"]
            contact_p = np.array(c["p"], float).reshape(3)
            contact_quat = np.array(c["quat_wxyz"], float).reshape(4)
            axis = np.array(c["approach_axis_E"], float).reshape(3)
            prims = []
            for i, pd in enumerate(d["primitives"]):
                where = f"primitives[{i}]"
                pr = Primitive.from_dict(pd)
                if pr.kind not in ("screw", "translation"):
                    raise ValueError(f"kind must be screw or translation, not {pr.kind!r}")
                if pr.s.shape != (3,) or pr.q.shape != (3,):
                    raise ValueError("s and q must be 3-vectors")
                prims.append(pr)
            where = "forward_dmp"
            fwd = None if d.get("forward_dmp") is None else CartesianDmp.from_dict(d["forward_dmp"])
            where = "reverse_dmp"
            rev = None if d.get("reverse_dmp") is None else CartesianDmp.from_dict(d["reverse_dmp"])
            where = "sample_rate_hz"
            rate = float(d["sample_rate_hz"])
            where = "hand_schedules"
            hands = {k: [(float(a), float(b)) for a, b in v]
                     for k, v in (d.get("hand_schedules") or {}).items()}
            return cls(forward_dmp=fwd, reverse_dmp=rev, contact_p=contact_p,
                       contact_quat=contact_quat, needs_alignment=bool(c["needs_alignment"]),
                       alignment_cosine=float(c["alignment_cosine"]), approach_axis_E=axis,
                       primitives=prims, sample_rate_hz=rate,
                       provenance=d.get("provenance") or {}, hand_schedules=hands)
        except KeyError as e:
            raise UserError(f"{source}: {where}: missing key {e.args[0]!r}") from None
        except (TypeError, ValueError) as e:
            raise UserError(f"{source}: {where}: {e}") from None


def _plain(x):
    """Plain YAML types (lists, floats, ints, str) from numpy-laden structures."""
    if isinstance(x, dict):
        return {str(k): _plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_plain(v) for v in x]
    if isinstance(x, np.ndarray):
        return [_plain(v) for v in x.tolist()]
    if isinstance(x, (bool, np.bool_)):
        return bool(x)
    if isinstance(x, (int, np.integer)):
        return int(x)
    if isinstance(x, (float, np.floating)):
        return float(x)
    return x


class _Dumper(yaml.SafeDumper):
    pass


def _represent_list(dumper, data):
    # Short numeric vectors on one line ([x, y, z]); everything else in block style.
    flow = len(data) <= 8 and all(isinstance(v, (int, float)) and not isinstance(v, bool)
                                  for v in data)
    return dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=flow)


_Dumper.add_representer(list, _represent_list)


def dumps_skill(skill):
    return yaml.dump(skill.to_dict(), Dumper=_Dumper, sort_keys=False, width=100)


def save_skill(skill, path):
    """Write a skill as YAML, atomically."""
    text = dumps_skill(skill)
    atomic_write(path, lambda f: f.write(text))


def load_skill(path):
    """Read a skill YAML (UserError on a missing or malformed file)."""
    try:
        with open(path) as f:
            d = yaml.safe_load(f)
    except FileNotFoundError:
        raise UserError(f"{path}: no such file") from None
    except OSError as e:
        raise UserError(f"{path}: cannot read ({e.strerror})") from None
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        at = f" at line {mark.line + 1}" if mark is not None else ""
        raise UserError(f"{path}: not valid YAML{at}") from None
    return Skill.from_dict(d, source=str(path))


# ---------------------------------------------------------------- learning


def _uniform_at(demo, rate_hz):
    dt = np.diff(demo.t)
    return abs(demo.sample_rate_hz - rate_hz) < 1e-6 * rate_hz and np.ptp(dt) < 1e-6 / rate_hz


@dataclass
class LearningTrace:
    """Intermediate results of `learn` (for plots, tests and the benchmark)."""

    demo: Demonstration              # the (resampled) demonstration learned from
    R: np.ndarray                    # smoothed poses of the whole demonstration
    p: np.ndarray
    contact: tuple                   # (onset, end) sample indices
    segments: list                   # [(start, end)] contact segments, demo indices
    stitched: object = None          # demonstration_editing.Stitched when regrasps were chained
    timings: dict = field(default_factory=dict)


# The tool's net motion along the approach after the last contact sample
# above which the recording was cut inside the task (decisions L12): the
# direction resolution of a fit; a complete peg or lock demonstration withdraws
# (-1.3 to +0.1 mm), a cut peg slides on (+0.6 to +23 mm).
CONTINUES_AFTER_CONTACT_M = 5e-4
_APPROACH_WINDOW_S = 0.1


def continues_after_contact(p, onset, end, rate_hz):
    """True if, after the contact phase's last forceful sample, the tool goes
    on along its approach to the recording's end: a peg cut while it slides
    down its hole at less than the contact force, not a release."""
    n = len(p)
    if end >= n or onset < 1:
        return False
    approach = p[onset] - p[max(0, onset - int(round(_APPROACH_WINDOW_S * rate_hz)))]
    norm = np.linalg.norm(approach)
    if norm == 0:
        return False
    return float((p[-1] - p[end - 1]) @ approach / norm) >= CONTINUES_AFTER_CONTACT_M


def learn(demo, config=None, return_trace=False, source=None):
    """Learn a Skill from one Demonstration (the pipeline in the module docstring)."""
    cfg = config or LearningConfig()
    timings = {}
    t0 = time.perf_counter()

    def lap(name):
        nonlocal t0
        t1 = time.perf_counter()
        timings[name] = t1 - t0
        t0 = t1

    if not _uniform_at(demo, cfg.sample_rate_hz):
        demo = resample(demo, cfg.sample_rate_hz)
    lap("resample")
    rate = cfg.sample_rate_hz
    R, p = demo.poses()
    onset, end = contact_phase(demo, cfg.contact_force_threshold_n)
    if cfg.cut_in_free_slide and continues_after_contact(p, onset, end, rate):
        end = demo.num_samples
    intervals = contact_grasp_intervals(demo, onset, end)
    cuts = [onset, end] + [c for iv in intervals for c in iv]
    Rs, ps = smooth_pieces(R, p, rate, cuts, cfg.smoothing)
    lap("smoothing")
    align = alignment_check(demo.t, ps, Rs, demo.force_E, onset, cfg.alignment_window_s,
                            cfg.alignment_cos_threshold, threshold_n=cfg.contact_force_threshold_n,
                            min_motion_after_m=cfg.alignment_min_motion_after_m)
    lap("contact")
    quat_s = geometry.quaternion_sign_continuity(geometry.rotation_to_quaternion(Rs))
    fwd = rev = None
    if onset >= 2:
        t_free = demo.t[:onset + 1]
        fwd = CartesianDmp.learn(t_free, ps[:onset + 1], quat_s[:onset + 1], cfg.dmp)
        rev = CartesianDmp.learn(t_free, ps[onset::-1], quat_s[onset::-1], cfg.dmp)
    lap("dmp")

    stitched = None
    if len(intervals) > 1:
        smooth_demo = Demonstration(t=demo.t, p_WE=ps, quat_WE=quat_s, force_E=demo.force_E,
                                    torque_E=demo.torque_E, gripper_closed=demo.gripper_closed)
        stitched = stitch_regrasps(smooth_demo, intervals)
        t_c = stitched.demo.t
        R_c, p_c = stitched.demo.poses()
        index = stitched.index
    else:
        t_c, R_c, p_c = demo.t[onset:end], Rs[onset:end], ps[onset:end]
        index = np.arange(onset, end)
    cut_end = end >= demo.num_samples   # the recording ends in contact: cut short
    local = segment(R_c, p_c, cfg, rate_hz=rate, smoothed=True, cut_end=cut_end)
    lap("segmentation")
    prims, seg_info, skipped = [], [], []
    min_rot = 2 * np.deg2rad(cfg.segmentation.small_motion_rotation_deg)
    min_trans = 2 * cfg.segmentation.small_motion_translation_m
    for a, b in local:
        hi = min(b + 1, len(p_c))  # the first pose of the next segment closes this one
        if (np.linalg.norm(p_c[hi - 1] - p_c[a]) < min_trans
                and accumulated_rotation(R_c[a:hi], p_c[a:hi]) < min_rot):
            # No motion to speak of (a contact phase that only presses): no primitive.
            skipped.append([int(index[a]), int(index[b - 1]) + 1])
            continue
        prim, report = fit_segment(t_c[a:hi], R_c[a:hi], p_c[a:hi], cfg.screw_fit)
        prims.append(prim)
        start_W = {"p": p_c[a], "quat_wxyz": geometry.rotation_to_quaternion(R_c[a])}
        seg_info.append({"samples": [int(index[a]), int(index[b - 1]) + 1],
                         "start_pose_W": start_W,
                         "fit": None if report is None else {
                             "solver": report.solver, "success": report.success,
                             "rms_rotation_rad": report.rms_rotation,
                             "rms_translation_m": report.rms_translation}})
    # A stitched motion's time includes the regrasps: its mean speed is the
    # one the controller's regrasping pace was set with (not changed here).
    if cfg.begun_end_speed and cut_end and stitched is None and prims and local[-1][1] == len(p_c):
        a = local[-1][0]
        if moving_at_end(direction_features(geometry.relative_twists(R_c[a:], p_c[a:]),
                                            cfg.segmentation, rate), (0, len(p_c) - 1 - a)):
            last = prims[-1]
            prims[-1] = dataclasses.replace(
                last, duration_s=end_speed_duration(last, t_c[a:], R_c[a:], p_c[a:]))
    lap("screw_fit")
    prims = inject(prims, cfg.injection)  # experiments only: nothing at the defaults
    segments = [tuple(s["samples"]) for s in seg_info]
    provenance = {
        "demonstration": source if source is not None else "",
        "num_samples": int(demo.num_samples),
        "contact_samples": [int(onset), int(end)],
        "regrasp_intervals": [list(iv) for iv in intervals] if len(intervals) > 1 else [],
        "segments": seg_info,
        "segments_without_motion": skipped,
        "screwlfd_version": __version__,
        "learning_time_s": {k: round(v, 6) for k, v in timings.items()},
    }
    if cfg.injection != InjectionConfig():
        provenance["injected"] = dataclasses.asdict(cfg.injection)
    skill = Skill(forward_dmp=fwd, reverse_dmp=rev, contact_p=ps[onset].copy(),
                  contact_quat=quat_s[onset].copy(), needs_alignment=align.needs_alignment,
                  alignment_cosine=align.cosine, approach_axis_E=align.approach_axis_E,
                  primitives=prims, sample_rate_hz=rate, provenance=provenance)
    if return_trace:
        trace = LearningTrace(demo=demo, R=Rs, p=ps, contact=(onset, end), segments=segments,
                              stitched=stitched, timings=timings)
        return skill, trace
    return skill
