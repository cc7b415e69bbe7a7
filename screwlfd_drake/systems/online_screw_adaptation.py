"""OnlineScrewAdaptation: the running primitive's screw re-fitted to its measured motion."""

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem

from screwlfd_drake.controller.config import AdaptationConfig
from screwlfd_drake.learning.config import ScrewFitConfig
from screwlfd_drake.learning.screw_refit import (
    blend_step, fit_window_screw, fit_window_translation, window_rotation)
from screwlfd_drake.systems._pose import pose_to_vector, vector_to_matrices
from screwlfd_drake.systems.modes import SkillMode

_PRIMITIVE = float(SkillMode.PRIMITIVE)

# The bookkeeping vector: these fields, then the anchor pose A and the
# interval's start pose S (12 floats each).
_INDEX, _EPOCH, _COUNT, _HEAD, _ACTIVE, _HAS_FIT = range(6)
_A, _S = 6, 18
_BOOK = 30


def _compose(R1, p1, R2, p2):
    return R1 @ R2, R1 @ p2 + p1


class OnlineScrewAdaptation(LeafSystem):
    """Re-estimates the running primitive's screw and blends it in, at a low rate.

    @system
    name: OnlineScrewAdaptation
    input_ports:
    - X_WE_measured
    - mode
    - primitive_index
    - primitive_epoch
    - axis_E
    output_ports:
    - screw_W
    - confidence
    - estimate_W
    @endsystem

    - X_WE_measured: RigidTransform, the measured EE pose.
    - mode, primitive_index, primitive_epoch: the SkillSupervisor's.
    - axis_E: the generator's axis [s_E, q_E] in the measured EE frame: the
      screw the blend starts from when it first becomes confident.
    - screw_W: 8-vector [s_W, q_W, h, index]: the blended axis, a point on it
      near the tool and the pitch (m/rad; 0 for a translation) in W, for the
      primitive `index`; index -1 until the estimate was first confident
      (ScrewPrimitiveGenerator's `screw_W` then keeps its own primitive).
    - confidence: min(1, motion / min_motion) x min(1, max_rms / rms) over
      the residuals; the blend moves only at 1.
    - estimate_W: 7-vector [s_W, q_W, h], the last fit (NaN before one).

    Rule, in a periodic discrete update at config.rate_hz (the only work it
    does): a sample is taken while mode is PRIMITIVE (the primitive
    advances; regrasp intervals are skipped). The grasps of one primitive
    are chained as offline (demonstrations.editing.stitch_regrasps): each
    interval's poses T are mapped to A S^-1 T, S the interval's first pose
    and A the last chained pose before it, into one frame C. The last
    window_s x rate_hz chained poses are fitted (learning.screw_refit: the
    offline pseudo-Huber Gauss-Newton screw fit, warm-started from the last
    estimate; a translation by PCA), and the fit is taken back to W by the
    current interval's S A^-1. Once confidence is 1, screw_W starts at the
    generator's axis (axis_E) and nominal pitch and moves toward the
    estimate by at most axis_rate_rad_s, point_rate_m_s and
    pitch_rate_m_per_rad_s per second; with confidence below 1 it holds. A
    new primitive index starts over.
    """

    def __init__(self, primitives, config=AdaptationConfig(), fit_config=None):
        super().__init__()
        if config.rate_hz <= 0 or config.window_s <= 0:
            raise ValueError("adaptation rate_hz and window_s must be positive")
        self._config = config
        self._fit_config = fit_config or ScrewFitConfig()
        self._screw = [p.kind == "screw" for p in primitives]
        self._h = [float(p.h) if p.kind == "screw" else 0.0 for p in primitives]
        self._dt = 1.0 / config.rate_hz
        self._n = max(3, int(round(config.window_s * config.rate_hz)))
        self._measured = self.DeclareAbstractInputPort(
            "X_WE_measured", AbstractValue.Make(RigidTransform()))
        self._mode = self.DeclareVectorInputPort("mode", 1)
        self._index = self.DeclareVectorInputPort("primitive_index", 1)
        self._epoch = self.DeclareVectorInputPort("primitive_epoch", 1)
        self._axis = self.DeclareVectorInputPort("axis_E", 6)
        book = np.zeros(_BOOK)
        book[[_INDEX, _EPOCH]] = -1.0
        self._book = self.DeclareDiscreteState(book)
        self._buffer = self.DeclareDiscreteState(np.zeros(12 * self._n))
        self._out = self.DeclareDiscreteState(np.concatenate([np.zeros(7), [-1.0]]))
        self._conf = self.DeclareDiscreteState(np.zeros(1))
        self._est = self.DeclareDiscreteState(np.full(14, np.nan))  # [W fit (7), C fit (7)]
        self.DeclareStateOutputPort("screw_W", self._out)
        self.DeclareStateOutputPort("confidence", self._conf)
        self.DeclareVectorOutputPort("estimate_W", 7, self._calc_estimate,
                                     {self.discrete_state_ticket(self._est)})
        self.DeclarePeriodicDiscreteUpdateEvent(self._dt, 0.0, self._update)

    def _calc_estimate(self, context, output):
        output.SetFromVector(context.get_discrete_state(self._est).get_value()[:7])

    def _update(self, context, state):
        if self._mode.Eval(context)[0] != _PRIMITIVE:
            return
        index = int(self._index.Eval(context)[0])
        epoch = self._epoch.Eval(context)[0]
        book = context.get_discrete_state(self._book).get_value().copy()
        buffer = context.get_discrete_state(self._buffer).get_value().copy()
        out = context.get_discrete_state(self._out).get_value().copy()
        est = context.get_discrete_state(self._est).get_value().copy()
        if book[_INDEX] != index:  # a new primitive: start over
            book[:] = 0.0
            book[_INDEX], book[_EPOCH] = index, -1.0
            out[:] = 0.0
            out[7] = -1.0
            est[:] = np.nan
        X = self._measured.Eval(context)
        R, p = X.rotation().matrix(), X.translation()
        n = self._n
        if book[_EPOCH] != epoch:  # a new grasp interval of this primitive
            book[_EPOCH] = epoch
            if book[_COUNT] > 0:
                last = (int(book[_HEAD]) - 1) % n
                book[_A:_A + 12] = buffer[12 * last:12 * last + 12]
            else:
                book[_A:_A + 12] = pose_to_vector(X)
            book[_S:_S + 12] = pose_to_vector(X)
        R_A, p_A = vector_to_matrices(book[_A:_A + 12])
        R_S, p_S = vector_to_matrices(book[_S:_S + 12])
        R_SA = R_S @ R_A.T            # S A^-1 maps C to W in this interval
        p_SA = p_S - R_SA @ p_A
        R_C, p_C = _compose(R_A @ R_S.T, p_A - R_A @ R_S.T @ p_S, R, p)
        head = int(book[_HEAD])
        buffer[12 * head:12 * head + 12] = np.concatenate([R_C.ravel(), p_C])
        book[_HEAD] = (head + 1) % n
        book[_COUNT] = min(book[_COUNT] + 1, n)
        conf = self._fit(book, buffer, est, index, R_SA, p_SA, p)
        if book[_ACTIVE] and est[0:3] @ out[0:3] < 0.0:
            conf = 0.0  # an estimate turned against the blended axis is no evidence
        if conf >= 1.0:
            if not book[_ACTIVE]:
                book[_ACTIVE] = 1.0
                axis = self._axis.Eval(context)
                out[0:3] = R @ axis[0:3]
                out[3:6] = p + R @ axis[3:6]
                out[6] = self._h[index]
                out[7] = index
            target = (est[0:3], est[3:6] + ((p - est[3:6]) @ est[0:3]) * est[0:3], est[6])
            current = (out[0:3], out[3:6] + ((p - out[3:6]) @ out[0:3]) * out[0:3], out[6])
            c = self._config
            s, q, h = blend_step(current, target, self._dt, c.axis_rate_rad_s, c.point_rate_m_s,
                                 c.pitch_rate_m_per_rad_s if self._screw[index] else 0.0)
            out[0:7] = np.concatenate([s, q, [h]])
        state.get_mutable_vector(self._book).SetFromVector(book)
        state.get_mutable_vector(self._buffer).SetFromVector(buffer)
        state.get_mutable_vector(self._out).SetFromVector(out)
        state.get_mutable_vector(self._est).SetFromVector(est)
        state.get_mutable_vector(self._conf).SetAtIndex(0, conf)

    def _window(self, book, buffer):
        """The chained poses of the window in time order: (R (N, 3, 3), p (N, 3))."""
        count, head, n = int(book[_COUNT]), int(book[_HEAD]), self._n
        order = (np.arange(head - count, head)) % n
        rows = buffer.reshape(n, 12)[order]
        return rows[:, :9].reshape(-1, 3, 3), rows[:, 9:12]

    def _fit(self, book, buffer, est, index, R_SA, p_SA, p_WE):
        """Fit the window, write est (W and C), return the confidence (0 without a fit)."""
        if book[_COUNT] < 5:
            return 0.0
        c = self._config
        R, p = self._window(book, buffer)
        if self._screw[index]:
            steps = window_rotation(R, p)
            if steps[0] < 0.25 * c.min_rotation_rad:
                return 0.0  # too little to fit; the estimate stays as it was
            warm = None if np.isnan(est[7]) else (est[7:10], est[10:13], est[13])
            fit = fit_window_screw(R, p, self._fit_config, c.fit_points, warm, steps)
            min_motion = c.min_rotation_rad
            residual = max(fit.rms_rotation / c.max_rms_rotation_rad,
                           fit.rms_translation / c.max_rms_translation_m)
        else:
            fit = fit_window_translation(p)
            min_motion = c.min_translation_m
            residual = fit.rms_translation / c.max_rms_translation_m
        s_W, q_W = R_SA @ fit.s, R_SA @ fit.q + p_SA
        q_W = q_W + ((p_WE - q_W) @ s_W) * s_W
        est[:] = np.concatenate([s_W, q_W, [fit.h], fit.s, fit.q, [fit.h]])
        return min(1.0, fit.motion / min_motion) * min(1.0, 1.0 / max(residual, 1e-12))
