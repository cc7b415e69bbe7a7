"""The real wrist sensor's reading, as the controller wants it."""

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem

from drake import lcmt_force_torque


class FtReceiver(LeafSystem):
    """lcmt_force_torque (sensor frame S) -> wrench on the tool in E, tared.

    @system
    name: FtReceiver
    input_ports:
    - lcmt_force_torque   (abstract, the sensor driver's message, frame S)
    - X_WE                (abstract RigidTransform, from forward kinematics)
    output_ports:
    - wrench_E            (6-vector [tx, ty, tz, fx, fy, fz], environment on
                           tool, in E about E's origin)
    @endsystem

    A sensor measures the wrench its tool side applies to it; the environment's
    wrench on the tool is the reading minus the tool's own weight. The sensor
    driver is assumed tared with the tool hanging free in the orientation
    `X_WE_tare` (its bias then holds that pose's weight), so the compensation
    adds back the weight in the tare pose and removes it in the current one.
    """

    def __init__(self, X_SE: RigidTransform, tool_mass_kg: float, p_E_com,
                 X_WE_tare: RigidTransform = None, gravity_W=(0.0, 0.0, -9.81)):
        super().__init__()
        self._X_ES = X_SE.inverse()
        self._m_g = tool_mass_kg * np.asarray(gravity_W, dtype=float)
        self._p_E_com = np.asarray(p_E_com, dtype=float)
        self._tare = (np.zeros(6) if X_WE_tare is None
                      else self._weight_wrench_E(X_WE_tare.rotation().matrix()))
        self._msg = self.DeclareAbstractInputPort(
            "lcmt_force_torque", AbstractValue.Make(lcmt_force_torque()))
        self._X_WE = self.DeclareAbstractInputPort("X_WE", AbstractValue.Make(RigidTransform()))
        self.DeclareVectorOutputPort("wrench_E", 6, self._calc)

    def _weight_wrench_E(self, R_WE):
        f = R_WE.T @ self._m_g
        return np.concatenate([np.cross(self._p_E_com, f), f])

    def _calc(self, context, output):
        msg = self._msg.Eval(context)
        f_S = np.array([msg.fx, msg.fy, msg.fz])
        tau_S = np.array([msg.tx, msg.ty, msg.tz])
        R_ES = self._X_ES.rotation().matrix()
        p_ES = self._X_ES.translation()
        # What the tool applies to the sensor, moved to E's origin and frame.
        f_E = R_ES @ f_S
        tau_E = R_ES @ tau_S + np.cross(p_ES, f_E)
        # The tool is in equilibrium: sensor-on-tool + weight + environment = 0;
        # the reading (tool-on-sensor) is minus sensor-on-tool.
        reading = np.concatenate([tau_E, f_E]) + self._tare
        weight = self._weight_wrench_E(self._X_WE.Eval(context).rotation().matrix())
        output.SetFromVector(reading - weight)
