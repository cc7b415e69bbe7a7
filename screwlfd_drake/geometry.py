"""SE(3) exponential and logarithm, and twist <-> screw conversion.

Conventions (the paper's, and Drake's SpatialVelocity order):
  * a twist is a 6-vector xi = [w, v]: angular part first, then linear;
  * `exp_se3(xi, theta)` is the displacement exp(xi^ theta); with the twist
    expressed in the frame of a pose X_WA, X_WA @ exp_se3(xi, theta) moves A
    along the screw in A's own coordinates (body twist);
  * a screw is (s, q, h): unit axis s, the point q of the axis nearest the
    origin, and pitch h (metres per radian); v = -s x q + h s per unit
    rotation speed. Pure translation is its own kind: w = 0, v = unit d.

Everything works on plain numpy arrays (batched over a leading axis where it
matters for learning speed) and has `RigidTransform` wrappers. The maps use
series expansions near zero rotation and half-angle forms near pi, so no
vanishing sine is ever divided by.
"""

from dataclasses import dataclass

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix

# Below this rotation angle (rad) the closed forms switch to Taylor series; the
# series used are exact to double precision there.
_SMALL_ANGLE = 1e-4


def hat(w):
    """Skew-symmetric matrix [w]x, batched over leading axes of w (..., 3)."""
    w = np.asarray(w, dtype=float)
    W = np.zeros(w.shape[:-1] + (3, 3))
    W[..., 0, 1], W[..., 0, 2] = -w[..., 2], w[..., 1]
    W[..., 1, 0], W[..., 1, 2] = w[..., 2], -w[..., 0]
    W[..., 2, 0], W[..., 2, 1] = -w[..., 1], w[..., 0]
    return W


def _exp_coeffs(theta):
    """a = sin t / t, b = (1 - cos t) / t^2, c = (t - sin t) / t^3, batched.

    b is evaluated as 2 sin^2(t/2) / t^2: 1 - cos t cancels to a few digits
    just above the series switch (relative error eps / t^2).
    """
    t = np.asarray(theta, dtype=float)
    small = t < _SMALL_ANGLE
    ts = np.where(small, 1.0, t)  # avoids 0/0 in the branch not taken
    t2 = t * t
    a = np.where(small, 1 - t2 / 6 + t2 * t2 / 120, np.sin(ts) / ts)
    b = np.where(small, 0.5 - t2 / 24 + t2 * t2 / 720, 2 * (np.sin(ts / 2) / ts) ** 2)
    c = np.where(small, 1 / 6 - t2 / 120 + t2 * t2 / 5040, (ts - np.sin(ts)) / ts**3)
    return a, b, c


def exp_so3(w):
    """Rotation matrix exp([w]x) for rotation vectors w (..., 3)."""
    w = np.asarray(w, dtype=float)
    t = np.linalg.norm(w, axis=-1)
    a, b, _ = _exp_coeffs(t)
    W = hat(w)
    return np.eye(3) + a[..., None, None] * W + b[..., None, None] * (W @ W)


def log_so3(R):
    """Rotation vector w with exp([w]x) = R, |w| in [0, pi]; R (..., 3, 3).

    Goes through the quaternion (Shepperd's method), whose half-angle form
    2 atan2(|v|, w) is well conditioned at every angle, including pi.
    """
    q = rotation_to_quaternion(R)
    return quaternion_to_rotvec(q)


def rotation_to_quaternion(R):
    """Unit quaternions (w, x, y, z), w >= 0, from rotation matrices (..., 3, 3)."""
    R = np.asarray(R, dtype=float)
    batch = R.shape[:-2]
    R = R.reshape(-1, 3, 3)
    tr = np.trace(R, axis1=1, axis2=2)
    diag = np.stack([R[:, 0, 0], R[:, 1, 1], R[:, 2, 2]], axis=1)
    # Shepperd: pick the largest of 4w^2, 4x^2, 4y^2, 4z^2 to divide by.
    choice = np.argmax(np.concatenate([tr[:, None], diag], axis=1), axis=1)
    q = np.empty((R.shape[0], 4))
    for k in range(4):
        m = choice == k
        if not np.any(m):
            continue
        r = R[m]
        if k == 0:
            s = 2 * np.sqrt(np.maximum(1 + tr[m], 1e-300))
            q[m] = np.stack([s / 4, (r[:, 2, 1] - r[:, 1, 2]) / s,
                             (r[:, 0, 2] - r[:, 2, 0]) / s, (r[:, 1, 0] - r[:, 0, 1]) / s], 1)
        else:
            i = k - 1
            j, l = (i + 1) % 3, (i + 2) % 3
            s = 2 * np.sqrt(np.maximum(1 + r[:, i, i] - r[:, j, j] - r[:, l, l], 1e-300))
            qq = np.empty((r.shape[0], 4))
            qq[:, 0] = (r[:, l, j] - r[:, j, l]) / s
            qq[:, 1 + i] = s / 4
            qq[:, 1 + j] = (r[:, j, i] + r[:, i, j]) / s
            qq[:, 1 + l] = (r[:, l, i] + r[:, i, l]) / s
            q[m] = qq
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    q[q[:, 0] < 0] *= -1
    return q.reshape(batch + (4,))


def quaternion_to_rotation(q):
    """Rotation matrices from quaternions (w, x, y, z) (..., 4); need not be unit."""
    q = np.asarray(q, dtype=float)
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    R = np.empty(q.shape[:-1] + (3, 3))
    R[..., 0, 0] = 1 - 2 * (y * y + z * z)
    R[..., 0, 1] = 2 * (x * y - w * z)
    R[..., 0, 2] = 2 * (x * z + w * y)
    R[..., 1, 0] = 2 * (x * y + w * z)
    R[..., 1, 1] = 1 - 2 * (x * x + z * z)
    R[..., 1, 2] = 2 * (y * z - w * x)
    R[..., 2, 0] = 2 * (x * z - w * y)
    R[..., 2, 1] = 2 * (y * z + w * x)
    R[..., 2, 2] = 1 - 2 * (x * x + y * y)
    return R


def quaternion_to_rotvec(q):
    """Rotation vectors (..., 3) of unit quaternions (w, x, y, z), angle in [0, pi]."""
    q = np.asarray(q, dtype=float)
    q = np.where(q[..., :1] < 0, -q, q)  # shortest rotation
    v = q[..., 1:]
    sv = np.linalg.norm(v, axis=-1)
    angle = 2 * np.arctan2(sv, q[..., 0])
    # angle / sin(angle/2) = angle / |v|; its series near 0 is 2 (1 + angle^2/24).
    small = sv < 1e-8
    scale = np.where(small, 2.0 / np.maximum(q[..., 0], 1e-300) * (1 + sv**2 / 6),
                     angle / np.where(small, 1.0, sv))
    return v * scale[..., None]


def _left_jacobian_inverse_coeff(t):
    """c(t) = (1 - (t/2) cot(t/2)) / t^2, in V^-1 = I - W/2 + c W^2; batched.

    cot(t/2) is finite at t = pi (it is zero there), so no sine vanishes.
    """
    t = np.asarray(t, dtype=float)
    small = t < 1e-3
    ts = np.where(small, 1.0, t)
    t2 = t * t
    series = 1 / 12 + t2 / 720 + t2 * t2 / 30240
    closed = (1 - (ts / 2) / np.tan(ts / 2)) / ts**2
    return np.where(small, series, closed)


def exp_se3_matrix(xi, theta=1.0):
    """(R, p) of exp(xi^ theta) for twists xi (..., 6) and progress theta (...)."""
    xi = np.asarray(xi, dtype=float)
    theta = np.asarray(theta, dtype=float)
    w = xi[..., :3] * theta[..., None]
    v = xi[..., 3:] * theta[..., None]
    t = np.linalg.norm(w, axis=-1)
    a, b, c = _exp_coeffs(t)
    W = hat(w)
    W2 = W @ W
    R = np.eye(3) + a[..., None, None] * W + b[..., None, None] * W2
    V = np.eye(3) + b[..., None, None] * W + c[..., None, None] * W2
    p = (V @ v[..., None])[..., 0]
    return R, p


def log_se3_matrix(R, p):
    """Twist xi (..., 6) with exp(xi^) = (R, p); rotation angle in [0, pi]."""
    w = log_so3(R)
    t = np.linalg.norm(w, axis=-1)
    W = hat(w)
    c = _left_jacobian_inverse_coeff(t)
    Vinv = np.eye(3) - 0.5 * W + c[..., None, None] * (W @ W)
    v = (Vinv @ np.asarray(p, dtype=float)[..., None])[..., 0]
    return np.concatenate([w, v], axis=-1)


def exp_se3(xi, theta=1.0):
    """RigidTransform exp(xi^ theta) of one twist xi = [w, v]."""
    R, p = exp_se3_matrix(np.asarray(xi, dtype=float), float(theta))
    return RigidTransform(RotationMatrix(R), p)


def log_se3(X):
    """Twist xi = [w, v] (6,) with exp(xi^) = X, for a RigidTransform X."""
    return log_se3_matrix(X.rotation().matrix(), X.translation())


def poses_to_arrays(poses):
    """(R (N,3,3), p (N,3)) from a sequence of RigidTransforms."""
    R = np.array([X.rotation().matrix() for X in poses])
    p = np.array([X.translation() for X in poses])
    return R, p


def relative_twists(R, p):
    """Body twists log(T_i^-1 T_{i+1}) (N-1, 6) of a pose sequence (R, p)."""
    Rt = np.swapaxes(R[:-1], -1, -2)
    dR = Rt @ R[1:]
    dp = (Rt @ (p[1:] - p[:-1])[..., None])[..., 0]
    return log_se3_matrix(dR, dp)


# Below this |w| (rad per unit progress) a twist is treated as a pure translation.
PURE_TRANSLATION_TOL = 1e-9


@dataclass(frozen=True)
class Screw:
    """A screw axis with pitch, or a pure translation (kind 'translation').

    For kind 'screw': s is the unit axis, q the point of the axis nearest the
    origin, h the pitch in m/rad; progress theta is rotation in radians. For
    kind 'translation': s is the unit direction, q = 0, h = inf; progress is
    distance in metres.
    """

    kind: str
    s: np.ndarray
    q: np.ndarray
    h: float

    def twist(self):
        """The unit twist: |w| = 1 (screw) or |v| = 1 (translation)."""
        s = np.asarray(self.s, dtype=float)
        if self.kind == "translation":
            return np.concatenate([np.zeros(3), s])
        return np.concatenate([s, -np.cross(s, self.q) + self.h * s])


def twist_to_screw(xi):
    """(Screw, magnitude) of a twist: magnitude |w|, or |v| for a translation."""
    xi = np.asarray(xi, dtype=float)
    w, v = xi[:3], xi[3:]
    nw = np.linalg.norm(w)
    if nw <= PURE_TRANSLATION_TOL * max(1.0, np.linalg.norm(v)):
        nv = np.linalg.norm(v)
        if nv == 0:
            raise ValueError("the zero twist has no screw")
        return Screw("translation", v / nv, np.zeros(3), float("inf")), float(nv)
    s = w / nw
    q = np.cross(w, v) / nw**2
    h = float(w @ v) / nw**2
    return Screw("screw", s, q, h), float(nw)


def screw_to_twist(screw, magnitude=1.0):
    """Twist of a Screw scaled by magnitude (rotation speed or translation speed)."""
    return screw.twist() * magnitude


def transform_screw(X_AB, screw):
    """The same screw expressed in frame A, given it in frame B."""
    R = X_AB.rotation().matrix()
    p = X_AB.translation()
    s = R @ screw.s
    if screw.kind == "translation":
        return Screw("translation", s, np.zeros(3), float("inf"))
    q = R @ screw.q + p
    q = q - (q @ s) * s  # back to the point nearest A's origin
    return Screw("screw", s, q, screw.h)


# --- Batched quaternion helpers (w, x, y, z), used by demonstrations and DMPs ---


def quaternion_multiply(a, b):
    """Hamilton product a * b of quaternions (..., 4), batched with broadcasting."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    aw, ax, ay, az = a[..., 0], a[..., 1], a[..., 2], a[..., 3]
    bw, bx, by, bz = b[..., 0], b[..., 1], b[..., 2], b[..., 3]
    return np.stack([
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    ], axis=-1)


def quaternion_conjugate(q):
    """Conjugate (inverse, for unit quaternions) of quaternions (..., 4)."""
    q = np.array(q, dtype=float, copy=True)
    q[..., 1:] *= -1
    return q


def rotvec_to_quaternion(w):
    """Unit quaternions (..., 4), w >= 0, of rotation vectors (..., 3) (Exp map)."""
    w = np.asarray(w, dtype=float)
    t = np.linalg.norm(w, axis=-1)
    small = t < _SMALL_ANGLE
    ts = np.where(small, 1.0, t)
    # sin(t/2)/t, with its series near 0.
    k = np.where(small, 0.5 - t * t / 48, np.sin(ts / 2) / ts)
    return np.concatenate([np.cos(t / 2)[..., None], w * k[..., None]], axis=-1)


def quaternion_sign_continuity(q):
    """Flip signs along a sequence (N, 4) so consecutive quaternions have q_i.q_{i-1} >= 0."""
    q = np.array(q, dtype=float, copy=True)
    if len(q) < 2:
        return q
    dots = np.einsum("ij,ij->i", q[1:], q[:-1])
    flips = np.concatenate([[1.0], np.cumprod(np.where(dots < 0, -1.0, 1.0))])
    return q * flips[:, None]


def quaternion_slerp(q0, q1, u):
    """Spherical interpolation between unit quaternions q0, q1 (..., 4) at u in [0, 1] (...).

    Takes the shorter arc. Near-equal quaternions fall back to normalized lerp.
    """
    q0 = np.asarray(q0, dtype=float)
    q1 = np.asarray(q1, dtype=float)
    u = np.asarray(u, dtype=float)[..., None]
    d = np.sum(q0 * q1, axis=-1, keepdims=True)
    q1 = np.where(d < 0, -q1, q1)
    d = np.abs(d)
    omega = np.arccos(np.clip(d, -1.0, 1.0))
    so = np.sin(omega)
    near = so < 1e-9
    sos = np.where(near, 1.0, so)
    a = np.where(near, 1 - u, np.sin((1 - u) * omega) / sos)
    b = np.where(near, u, np.sin(u * omega) / sos)
    q = a * q0 + b * q1
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def compose(R1, p1, R2, p2):
    """(R, p) of the product (R1, p1) (R2, p2), batched."""
    return R1 @ R2, (R1 @ np.asarray(p2, dtype=float)[..., None])[..., 0] + p1


def inverse(R, p):
    """(R^T, -R^T p) of poses (R, p), batched."""
    Rt = np.swapaxes(R, -1, -2)
    return Rt, -(Rt @ np.asarray(p, dtype=float)[..., None])[..., 0]


def to_rigid_transform(R, p):
    """RigidTransform of one (R, p) pair; R must already be a rotation matrix."""
    return RigidTransform(RotationMatrix(np.asarray(R, dtype=float)), np.asarray(p, dtype=float))
