"""The Demonstration type and its file formats (a contract: see docs/design.md).

`.npz` keys, one sample per row (N samples):
  t (N,) s strictly increasing; p_WE (N,3) m; quat_WE (N,4) w,x,y,z unit;
  force_E (N,3) N and torque_E (N,3) Nm, measured on the tool, EE frame;
  optional gripper_closed (N,), boundaries (K,) sample indices where a
  contact segment starts, contact_onset () sample index of first contact.
`.csv`: header `t,px,py,pz,qw,qx,qy,qz,fx,fy,fz,tx,ty,tz[,gripper_closed]`
(the ground-truth keys have no CSV columns and are not kept in a CSV).

Loading validates everything and raises `UserError` naming the key (npz) or
the line (csv) at fault; quaternions are normalized and made sign-continuous.
Saving is atomic: a failed save leaves any existing file untouched.
Editing in time (resample, truncate, stitch regrasps): demonstration_editing.py.
"""

from dataclasses import dataclass
from pathlib import Path
from typing import Optional

import numpy as np

from screwlfd_drake import geometry
from screwlfd_drake.demonstrations.atomic_write import atomic_write
from screwlfd_drake.errors import UserError

CSV_COLUMNS = ["t", "px", "py", "pz", "qw", "qx", "qy", "qz",
               "fx", "fy", "fz", "tx", "ty", "tz"]
CSV_OPTIONAL = "gripper_closed"
REQUIRED_KEYS = {"t": 1, "p_WE": 3, "quat_WE": 4, "force_E": 3, "torque_E": 3}
# One segmentation block at 1 kHz (paper_parameters.yaml: segmentation.block_length_samples).
MIN_SAMPLES = 300
# |norm(q) - 1| above this is an error rather than rounding to be normalized away.
QUAT_NORM_TOL = 1e-2
# |p_WE| above this (m) is refused: beyond any manipulator's workspace even with
# the world frame a few metres away, below the millimetre values of a
# tabletop workspace (hundreds), the usual mistake.
MAX_POSITION_M = 10.0


@dataclass
class Demonstration:
    """One kinesthetic demonstration, sampled (ideally at 1 kHz).

    Arrays as in the module docstring. `quat_WE` is kept unit-norm and
    sign-continuous (q_i . q_{i-1} >= 0) by `load_demonstration` and
    `validate`.
    """

    t: np.ndarray
    p_WE: np.ndarray
    quat_WE: np.ndarray
    force_E: np.ndarray
    torque_E: np.ndarray
    gripper_closed: Optional[np.ndarray] = None
    boundaries: Optional[np.ndarray] = None
    contact_onset: Optional[int] = None

    @property
    def num_samples(self):
        return len(self.t)

    @property
    def duration(self):
        """Seconds from the first to the last sample."""
        return float(self.t[-1] - self.t[0])

    @property
    def sample_rate_hz(self):
        """Mean sample rate (samples - 1) / duration."""
        return (self.num_samples - 1) / self.duration

    def R_WE(self):
        """Rotation matrices (N, 3, 3) of the EE orientations."""
        return geometry.quaternion_to_rotation(self.quat_WE)

    def poses(self):
        """(R (N,3,3), p (N,3)): the EE trajectory as arrays, for batched geometry."""
        return self.R_WE(), np.asarray(self.p_WE, dtype=float)

    def X_WE(self, i):
        """RigidTransform of the EE pose at sample i."""
        return geometry.to_rigid_transform(geometry.quaternion_to_rotation(self.quat_WE[i]),
                                           self.p_WE[i])

    def force_norm(self):
        """|force_E| (N,), newtons."""
        return np.linalg.norm(self.force_E, axis=1)

    def grasp_intervals(self):
        """[(start, end), ...] (end exclusive) where gripper_closed is set.

        Without a gripper_closed array the whole demonstration is one grasp.
        """
        if self.gripper_closed is None:
            return [(0, self.num_samples)]
        g = np.asarray(self.gripper_closed) > 0.5
        edges = np.flatnonzero(np.diff(np.concatenate([[0], g.astype(int), [0]])))
        return [(int(a), int(b)) for a, b in zip(edges[::2], edges[1::2])]


def from_poses(t, R, p, force_E, torque_E, **optional):
    """A validated Demonstration from rotation matrices instead of quaternions."""
    demo = Demonstration(t=np.asarray(t, float), p_WE=np.asarray(p, float),
                         quat_WE=geometry.rotation_to_quaternion(R),
                         force_E=np.asarray(force_E, float),
                         torque_E=np.asarray(torque_E, float), **optional)
    return validate(demo)


# ---------------------------------------------------------------- validation


def _fail(source, msg):
    raise UserError(f"{source}: {msg}" if source else msg)


def _first_bad_row(bad):
    return int(np.flatnonzero(bad)[0])


def validate(demo, source="", row_offset=None, min_samples=MIN_SAMPLES):
    """Check every array of `demo`; return a copy with clean quaternions.

    Raises UserError naming the key and row (or, with `row_offset`, the CSV
    line: row i is reported as line i + row_offset).
    """

    def where(key, i):
        if row_offset is not None:
            return f"line {i + row_offset}"
        return f"key '{key}' row {i}"

    arrays = {}
    n = None
    for key, width in REQUIRED_KEYS.items():
        a = getattr(demo, key)
        if a is None:
            _fail(source, f"missing key '{key}'")
        try:
            a = np.asarray(a, dtype=float)
        except (TypeError, ValueError):
            _fail(source, f"key '{key}' is not numeric")
        want = "(N,)" if width == 1 else f"(N, {width})"
        if (width == 1 and a.ndim != 1) or (width > 1 and (a.ndim != 2 or a.shape[1] != width)):
            _fail(source, f"key '{key}' has shape {a.shape}, expected {want}")
        if n is None:
            n = a.shape[0]
        elif a.shape[0] != n:
            _fail(source, f"key '{key}' has {a.shape[0]} rows but 't' has {n}")
        bad = ~np.isfinite(a).reshape(n, -1).all(axis=1)
        if bad.any():
            _fail(source, f"{where(key, _first_bad_row(bad))}: '{key}' is NaN or infinite")
        arrays[key] = a
    if n < min_samples:
        _fail(source, f"only {n} samples; at least {min_samples} (one segmentation block) are needed")
    dt = np.diff(arrays["t"])
    if (dt <= 0).any():
        i = _first_bad_row(dt <= 0) + 1
        _fail(source, f"{where('t', i)}: time is not strictly increasing "
                      f"({float(arrays['t'][i - 1])!r} then {float(arrays['t'][i])!r})")
    qn = np.linalg.norm(arrays["quat_WE"], axis=1)
    bad = np.abs(qn - 1) > QUAT_NORM_TOL
    if bad.any():
        i = _first_bad_row(bad)
        _fail(source, f"{where('quat_WE', i)}: quaternion norm {qn[i]:.4g} is far from 1 "
                      "(expected a unit quaternion w, x, y, z)")
    quat = geometry.quaternion_sign_continuity(arrays["quat_WE"] / qn[:, None])
    reach = np.linalg.norm(arrays["p_WE"], axis=1)
    if reach.max() > MAX_POSITION_M:
        i = int(np.argmax(reach))
        _fail(source, f"{where('p_WE', i)}: positions up to {reach[i]:.3g} m: are p_WE in metres? "
                      f"(refused above {MAX_POSITION_M:g} m; millimetres must be divided by 1000)")

    gripper = None
    if demo.gripper_closed is not None:
        gripper = np.asarray(demo.gripper_closed, dtype=float)
        if gripper.shape != (n,):
            _fail(source, f"key 'gripper_closed' has shape {gripper.shape}, expected ({n},)")
        bad = ~np.isin(gripper, (0.0, 1.0))
        if bad.any():
            _fail(source, f"{where('gripper_closed', _first_bad_row(bad))}: "
                          "'gripper_closed' must be 0 or 1")
    boundaries = None
    if demo.boundaries is not None:
        boundaries = _index_array(demo.boundaries, "boundaries", n, source)
        if (np.diff(boundaries) <= 0).any():
            _fail(source, "key 'boundaries' must be strictly increasing sample indices")
    onset = None
    if demo.contact_onset is not None:
        onset_arr = _index_array(np.reshape(demo.contact_onset, -1), "contact_onset", n, source)
        if onset_arr.size != 1:
            _fail(source, "key 'contact_onset' must be one sample index")
        onset = int(onset_arr[0])
    return Demonstration(t=arrays["t"], p_WE=arrays["p_WE"], quat_WE=quat,
                         force_E=arrays["force_E"], torque_E=arrays["torque_E"],
                         gripper_closed=gripper, boundaries=boundaries, contact_onset=onset)


def _index_array(a, key, n, source):
    try:
        a = np.asarray(a, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        _fail(source, f"key '{key}' is not numeric")
    if not np.isfinite(a).all() or (a != np.round(a)).any():
        _fail(source, f"key '{key}' must hold integer sample indices")
    if ((a < 0) | (a >= n)).any():
        _fail(source, f"key '{key}' holds an index outside 0..{n - 1}")
    return a.astype(int)


# ---------------------------------------------------------------- load / save


def load_demonstration(path):
    """Read and validate a `.npz` or `.csv` demonstration (UserError on bad input)."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in (".npz", ".csv"):
        raise UserError(f"{path}: not a demonstration file (expected .npz or .csv)")
    if not path.is_file():
        raise UserError(f"{path}: no such file")
    if suffix == ".npz":
        return _load_npz(path)
    return _load_csv(path)


def _load_npz(path):
    try:
        with np.load(path, allow_pickle=False) as z:
            data = {k: z[k] for k in z.files}
    except Exception as e:  # zipfile.BadZipFile, ValueError, OSError, ...
        raise UserError(f"{path}: not a readable .npz file ({type(e).__name__})") from None
    for key in REQUIRED_KEYS:
        if key not in data:
            raise UserError(f"{path}: missing key '{key}'")
    optional = {k: data[k] for k in ("gripper_closed", "boundaries") if k in data}
    if "contact_onset" in data:
        optional["contact_onset"] = data["contact_onset"]
    demo = Demonstration(**{k: data[k] for k in REQUIRED_KEYS}, **optional)
    return validate(demo, source=str(path))


def _load_csv(path):
    try:
        with open(path, newline="") as f:
            lines = f.read().splitlines()
    except (OSError, UnicodeDecodeError) as e:
        raise UserError(f"{path}: cannot read ({getattr(e, 'strerror', None) or type(e).__name__})") from None
    if not lines:
        raise UserError(f"{path}: empty file")
    header = [c.strip() for c in lines[0].split(",")]
    with_gripper = header == CSV_COLUMNS + [CSV_OPTIONAL]
    if header != CSV_COLUMNS and not with_gripper:
        raise UserError(f"{path}: line 1: wrong header '{','.join(header)[:200]}'; expected "
                        f"'{','.join(CSV_COLUMNS)}[,{CSV_OPTIONAL}]'")
    width = len(header)
    rows = []
    for lineno, line in enumerate(lines[1:], start=2):
        if not line.strip():
            continue
        fields = line.split(",")
        if len(fields) != width:
            raise UserError(f"{path}: line {lineno}: {len(fields)} fields, expected {width}")
        try:
            rows.append([float(x) for x in fields])
        except ValueError:
            raise UserError(f"{path}: line {lineno}: a field is not a number") from None
    a = np.array(rows, dtype=float).reshape(-1, width)
    demo = Demonstration(t=a[:, 0], p_WE=a[:, 1:4], quat_WE=a[:, 4:8], force_E=a[:, 8:11],
                         torque_E=a[:, 11:14],
                         gripper_closed=a[:, 14] if with_gripper else None)
    # Data row i sits on line i + 2 (header is line 1) when no blank lines intervene.
    return validate(demo, source=str(path), row_offset=2)


def save_demonstration(demo, path):
    """Write `demo` as `.npz` or `.csv` (by suffix), atomically.

    The ground-truth keys (boundaries, contact_onset) are kept in `.npz` only.
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in (".npz", ".csv"):
        raise UserError(f"{path}: unknown demonstration format (use .npz or .csv)")
    demo = validate(demo, source=str(path))

    def write(f):
        if suffix == ".npz":
            data = {"t": demo.t, "p_WE": demo.p_WE, "quat_WE": demo.quat_WE,
                    "force_E": demo.force_E, "torque_E": demo.torque_E}
            if demo.gripper_closed is not None:
                data["gripper_closed"] = demo.gripper_closed
            if demo.boundaries is not None:
                data["boundaries"] = np.asarray(demo.boundaries, dtype=np.int64)
            if demo.contact_onset is not None:
                data["contact_onset"] = np.int64(demo.contact_onset)
            np.savez_compressed(f, **data)
        else:
            cols = [demo.t[:, None], demo.p_WE, demo.quat_WE, demo.force_E, demo.torque_E]
            header = list(CSV_COLUMNS)
            if demo.gripper_closed is not None:
                cols.append(demo.gripper_closed[:, None])
                header.append(CSV_OPTIONAL)
            # repr precision: the CSV round trip is exact.
            np.savetxt(f, np.hstack(cols), delimiter=",", fmt="%.17g",
                       header=",".join(header), comments="")

    atomic_write(path, write, binary=True)
