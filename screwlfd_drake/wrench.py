"""Wrench helpers shared by the controller systems.

A wrench here is a 6-vector in Drake's SpatialForce order [tx, ty, tz, fx,
fy, fz]: the wrench the environment applies to the tool, expressed in the EE
frame E, about E's origin. The paper writes wrenches as [F, tau]; where its
equations need the opposite order or sign this module says so.

The functions take plain sequences and do scalar arithmetic: they run every
1 ms tick, where numpy's per-call overhead on 3-vectors would dominate.
"""

import math


def _cross(a0, a1, a2, b0, b1, b2):
    return a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0


def axis_decomposition(wrench_E, s_E, q_E):
    """(F_par, tau_par, F_perp, tau_perp) of a wrench about the axis (s_E, q_E).

    F_par = F.s and tau_par = (tau - q x F).s are signed (the paper's axial
    components); F_perp and tau_perp are the norms of what remains of F and
    of the moment about q after removing the components along s.
    """
    tx, ty, tz, fx, fy, fz = wrench_E
    s0, s1, s2 = s_E
    q0, q1, q2 = q_E
    c0, c1, c2 = _cross(q0, q1, q2, fx, fy, fz)
    m0, m1, m2 = tx - c0, ty - c1, tz - c2  # moment about the axis point q
    f_par = fx * s0 + fy * s1 + fz * s2
    t_par = m0 * s0 + m1 * s1 + m2 * s2
    f_perp = math.sqrt(max(fx * fx + fy * fy + fz * fz - f_par * f_par, 0.0))
    t_perp = math.sqrt(max(m0 * m0 + m1 * m1 + m2 * m2 - t_par * t_par, 0.0))
    return f_par, t_par, f_perp, t_perp


def scalar_load(wrench_E, s_E, q_E, weights):
    """The paper's scalar load L, signed so that resistance to motion is positive.

    L = kF_par (-F_par) + kT_par (-tau_par) + kF_perp F_perp + kT_perp tau_perp.
    The paper's wrench is the one the tool exerts on the environment, the
    negative of ours, hence the minus on the signed axial terms: a tool moving
    along +s that is pushed back (F.s < 0) sees L > 0, and the progress
    admittance M v' + B v = -L slows it down. The perpendicular terms are
    norms and always slow progress.
    """
    f_par, t_par, f_perp, t_perp = axis_decomposition(wrench_E, s_E, q_E)
    return (-weights.kF_par * f_par - weights.kT_par * t_par
            + weights.kF_perp * f_perp + weights.kT_perp * t_perp)


def contact_load(wrench_E, s_E, q_E, weights):
    """The unsigned load: every term of `scalar_load` in magnitude.

    kF_par |F_par| + kT_par |tau_par| + kF_perp F_perp + kT_perp tau_perp, so
    no term can cancel another: zero only when the tool is free. The release
    test's load (decisions E18): a spring that drives the motion (the lock's
    plug turning back) gives a negative axial term that cancels the dither's
    positive perpendicular one in L.
    """
    f_par, t_par, f_perp, t_perp = axis_decomposition(wrench_E, s_E, q_E)
    return (weights.kF_par * abs(f_par) + weights.kT_par * abs(t_par)
            + weights.kF_perp * f_perp + weights.kT_perp * t_perp)


def force_norm(wrench_E):
    """|F| of a wrench [tx, ty, tz, fx, fy, fz]."""
    return math.sqrt(wrench_E[3] ** 2 + wrench_E[4] ** 2 + wrench_E[5] ** 2)


def lateral_torque_norm(wrench_E):
    """Norm of the torque perpendicular to the tool z axis, sqrt(tx^2 + ty^2)."""
    return math.sqrt(wrench_E[0] ** 2 + wrench_E[1] ** 2)


def noise_load(sigma, s_E, q_E, weights):
    """The mean of `contact_load` on wrench noise alone: zero-mean Gaussian,
    independent per channel, std `sigma` [tx, ty, tz, fx, fy, fz].

    The axial terms are linear in the wrench, so |.| has mean sd sqrt(2/pi);
    the perpendicular ones are norms in the plane normal to s, taken as
    isotropic there: mean sqrt(pi/4) x their RMS. The release test's noise
    floor (decisions E27); called once per probe, so numpy.
    """
    import numpy as np
    sigma = np.asarray(sigma, float)
    s = np.asarray(s_E, float)
    q = np.asarray(q_E, float)
    cov_F = np.diag(sigma[3:] ** 2)
    Q = np.array([[0.0, -q[2], q[1]], [q[2], 0.0, -q[0]], [-q[1], q[0], 0.0]])
    cov_m = np.diag(sigma[:3] ** 2) + Q @ cov_F @ Q.T   # the moment about q: tau - q x F
    var = [s @ cov_F @ s, s @ cov_m @ s,
           np.trace(cov_F) - s @ cov_F @ s, np.trace(cov_m) - s @ cov_m @ s]
    sd = [math.sqrt(max(float(v), 0.0)) for v in var]
    return (math.sqrt(2.0 / math.pi) * (weights.kF_par * sd[0] + weights.kT_par * sd[1])
            + math.sqrt(math.pi / 4.0) * (weights.kF_perp * sd[2] + weights.kT_perp * sd[3]))
