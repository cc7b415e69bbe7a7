"""The real wrist sensor's lcmt_force_torque message as wrench_E."""

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem


class FtMessageToWrench(LeafSystem):
    """Environment wrench on the tool, in E about E's origin, from the sensor's load.

    @system
    name: FtMessageToWrench
    input_ports:
    - lcmt_force_torque  (abstract: the sensor's message)
    - X_WE               (abstract RigidTransform, for the tool's weight)
    output_ports:
    - wrench_E           (6-vector [tx, ty, tz, fx, fy, fz])
    @endsystem

    The message is taken as the load the tool puts on the sensor, in the
    sensor frame S (our model's ft_sensor frame) about S's origin. The tool
    is in equilibrium under the sensor's pull (minus the load), its weight
    and the environment, so the environment's wrench is the load minus the
    weight (mass `tool_mass` at `p_E_Tcm`, both in E), shifted to E and
    expressed in E, minus `bias`. If the sensor's driver was tared with the
    tool hanging free at orientation `R_WE_tare`, that pose's weight is
    added back first (the tare removed it).
    """

    def __init__(self, X_ES, tool_mass, p_E_Tcm, bias=None, gravity=9.81, R_WE_tare=None):
        super().__init__()
        self._R_ES = X_ES.rotation().matrix()
        self._p_ES = X_ES.translation()
        self._mass = tool_mass
        self._p_cm = np.asarray(p_E_Tcm, dtype=float)
        self._bias = np.zeros(6) if bias is None else np.asarray(bias, dtype=float)
        self._g = gravity
        self._tare = (np.zeros(6) if R_WE_tare is None
                      else self._weight_wrench(R_WE_tare.inverse() @ np.array([0.0, 0.0, -gravity])))
        from drake import lcmt_force_torque
        self._message = self.DeclareAbstractInputPort(
            "lcmt_force_torque", AbstractValue.Make(lcmt_force_torque()))
        self._X_WE = self.DeclareAbstractInputPort("X_WE", AbstractValue.Make(RigidTransform()))
        self.DeclareVectorOutputPort("wrench_E", 6, self._calc)

    def _weight_wrench(self, g_E):
        """The tool's weight as a wrench about E, in E."""
        weight = self._mass * np.asarray(g_E)
        return np.concatenate([np.cross(self._p_cm, weight), weight])

    def _calc(self, context, output):
        m = self._message.Eval(context)
        R = self._R_ES
        f = R @ np.array([m.fx, m.fy, m.fz])
        tau = R @ np.array([m.tx, m.ty, m.tz]) + np.cross(self._p_ES, f)
        g_E = self._X_WE.Eval(context).rotation().inverse() @ np.array([0.0, 0.0, -self._g])
        load = np.concatenate([tau, f]) + self._tare
        output.SetFromVector(load - self._weight_wrench(g_E) - self._bias)
