"""CartesianAdmittance: the 6D M-B-K pose correction in the EE frame."""

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem

from screwlfd_drake.controller.config import CartesianAdmittanceConfig
from screwlfd_drake.systems._pose import make_pose, rotvec_matrix
from screwlfd_drake.systems.modes import AdmittanceMode


_FROZEN, _RESET = float(AdmittanceMode.FROZEN), float(AdmittanceMode.RESET)
_ZERO6 = np.zeros(6)


class CartesianAdmittance(LeafSystem):
    """Corrects the desired pose by M dx'' + B dx' + K dx = w, clamped per axis.

    @system
    name: CartesianAdmittance
    input_ports:
    - wrench_E
    - X_WE_desired
    - mode
    output_ports:
    - X_WE_command
    - correction
    @endsystem

    - wrench_E: 6-vector [tx, ty, tz, fx, fy, fz], the wrench the environment
      applies to the tool, in the EE frame E about E's origin. The correction
      yields to it: a push along +x moves the command along +x.
    - X_WE_desired: RigidTransform, the nominal pose D.
    - mode: an `AdmittanceMode`: 1 integrate, 0 keep the correction frozen
      (a safe hold), -1 set it to zero.
    - X_WE_command: X_WD * X_DC, the correction C = (exp(dtheta), dp)
      applied in the desired EE frame (direct feedthrough of X_WE_desired).
    - correction: 6-vector dx = [dp (m), dtheta (rad, rotation vector)], the
      paper's order and the order of the M, B, K diagonals.

    Semi-implicit Euler per tick: v += dt M^-1 (w - B v - K dx), dx += dt v.
    An axis that reaches its limit (correction_limit_*) stops there with zero
    velocity, so the correction does not wind up against a hard contact.
    """

    def __init__(self, config=CartesianAdmittanceConfig(), period_s=1e-3):
        super().__init__()
        self._dt = period_s
        self._M = np.asarray(config.M_diag, dtype=float)
        self._B = np.asarray(config.B_diag, dtype=float)
        self._K = np.asarray(config.K_diag, dtype=float)
        if not (self._M.shape == self._B.shape == self._K.shape == (6,)):
            raise ValueError("admittance M_diag, B_diag and K_diag need 6 entries each")
        self._limit = np.array([config.correction_limit_translation_m] * 3
                               + [config.correction_limit_rotation_rad] * 3)
        # v+ = v + dt M^-1 (w - B v - K x), as v+ = a v + b x + c w.
        self._a = 1.0 - period_s * self._B / self._M
        self._b = -period_s * self._K / self._M
        self._c = period_s / self._M
        self._a_list, self._b_list, self._c_list = self._a.tolist(), self._b.tolist(), self._c.tolist()
        self._limit_list = self._limit.tolist()
        self._wrench = self.DeclareVectorInputPort("wrench_E", 6)
        self._desired = self.DeclareAbstractInputPort(
            "X_WE_desired", AbstractValue.Make(RigidTransform()))
        self._mode = self.DeclareVectorInputPort("mode", 1)
        self._correction = self.DeclareDiscreteState(6)
        self._velocity = self.DeclareDiscreteState(6)
        self.DeclareAbstractOutputPort(
            "X_WE_command", lambda: AbstractValue.Make(RigidTransform()), self._calc_command,
            {self.discrete_state_ticket(self._correction),
             self.input_port_ticket(self._desired.get_index())})
        self.DeclareStateOutputPort("correction", self._correction)
        self.DeclarePeriodicDiscreteUpdateEvent(period_s, 0.0, self._update)

    def _update(self, context, state):
        mode = self._mode.Eval(context)[0]
        if mode == _FROZEN:
            return
        if mode == _RESET:
            state.set_value(self._correction, _ZERO6)
            state.set_value(self._velocity, _ZERO6)
            return
        # Per axis in Python floats (the same IEEE operations in the same
        # order as the vector form; numpy's per-call cost dominates at 6 entries).
        tx, ty, tz, fx, fy, fz = self._wrench.Eval(context).tolist()
        values = context.get_discrete_state()
        dt = self._dt
        x, v = [], []
        for a, b, c, limit, x_i, v_i, w_i in zip(
                self._a_list, self._b_list, self._c_list, self._limit_list,
                values.get_value(self._correction).tolist(),
                values.get_value(self._velocity).tolist(),
                (fx, fy, fz, tx, ty, tz)):   # [tau, F] -> the paper's [F, tau]
            v_i = a * v_i + b * x_i + c * w_i
            x_i = x_i + dt * v_i
            if abs(x_i) > limit:
                x_i, v_i = min(max(x_i, -limit), limit), 0.0
            x.append(x_i)
            v.append(v_i)
        state.set_value(self._correction, x)
        state.set_value(self._velocity, v)

    def _calc_command(self, context, output):
        X_WD = self._desired.Eval(context)
        dx = context.get_discrete_state(self._correction).get_value()
        R_WD = X_WD.rotation().matrix()
        output.set_value(make_pose(R_WD @ rotvec_matrix(dx[3:].tolist()),
                                   X_WD.translation() + R_WD @ dx[:3]))
