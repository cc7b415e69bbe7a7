"""CompliantHand: a person guiding the robot through a script of phases, yielding to force."""

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.framework import LeafSystem

from screwlfd_drake.teacher.motion import skewed_progress

# State layout: phase index, phase start time, anchor p (3) and rotation
# vector (3), compliance offsets [rx, ry, rz, x, y, z] in E (6), tremor
# gain, the hand's give beyond its push limit [x, y, z] in E (3).
_PHASE, _T0, _ANCHOR_P, _ANCHOR_R, _C, _TREMOR, _GIVE = (
    0, 1, slice(2, 5), slice(5, 8), slice(8, 14), 14, slice(15, 18))
_STATE_SIZE = 18


def _rotvec(R):
    aa = R.ToAngleAxis()
    return aa.axis() * aa.angle()


def _rot(v):
    from pydrake.common.eigen_geometry import AngleAxis
    angle = np.linalg.norm(v)
    return RotationMatrix(AngleAxis(angle, v / angle)) if angle > 1e-12 else RotationMatrix()


class CompliantHand(LeafSystem):
    """A person guiding the robot: bell-shaped moves, tremor, yielding to force.

    @system
    name: CompliantHand
    input_ports:
    - wrench_E      (6-vector [tx, ty, tz, fx, fy, fz], environment on tool, E)
    output_ports:
    - X_WE_command  (abstract RigidTransform)
    - phase         (1-vector: index of the current phase, len(phases) when done)
    @endsystem

    Each phase (script.Phase) moves from its anchor (the desired pose when it
    began) to `target(anchor)`, reacting to what the hand feels; the command
    is the desired pose offset by
    - compliance: towards `compliance * wrench` (first order, time constant
      `tau`), except along the approach axis z_E in a press phase, where an
      integral law keeps the phase's axial force,
          dc_z/dt = min(press_gain (press_N + f_z), press_speed),
      so that the hand comes onto a surface at most at `press_speed`;
    - give: a person leans on a part with at most `push_limit_N`; beyond it
      the hand gives way along the force, dg/dt = give_rate (|F| - limit) F/|F|,
      and re-extends (g decays with `give_tau`) once the force is below it.
      A pose target the part blocks then costs the push limit, not the
      target's depth times the hand's stiffness;
    - tremor: a small force of the person's hand; it moves the tool by its
      full amplitude in free space, attenuated by 1 / (1 + |F| / 1 N)
      against a contact.
    Phase switches happen in the periodic update; a guarded phase ends on
    the first sample whose |F| reaches its `until_contact_N`.
    """

    compliance = np.array([0.05, 0.05, 0.05, 3e-4, 3e-4, 2e-4])   # rad/Nm, m/N
    tau = 0.05
    press_gain = 0.002           # m/(N s)
    press_speed = 0.003          # m/s
    push_limit_N = 15.0
    give_rate = 0.01             # m/(N s)
    give_tau = 0.2
    max_give = 0.03              # m
    max_offset = np.array([0.1, 0.1, 0.2, 0.004, 0.004, 0.01])

    def __init__(self, phases, X_WO, X_OE0, tremor, period=1e-3):
        super().__init__()
        self._phases = phases
        self._X_WO = X_WO
        self._tremor = tremor
        self._period = period
        self._wrench = self.DeclareVectorInputPort("wrench_E", 6)
        x0 = np.zeros(_STATE_SIZE)
        x0[_TREMOR] = 0.0   # the tremor fades in: a step at t = 0 would jolt the arm
        x0[_ANCHOR_P] = X_OE0.translation()
        x0[_ANCHOR_R] = _rotvec(X_OE0.rotation())
        self._state = self.DeclareDiscreteState(x0)
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
        self.DeclareAbstractOutputPort("X_WE_command", lambda: AbstractValue.Make(RigidTransform()),
                                       self._command)
        self.DeclareVectorOutputPort("phase", 1, self._phase_out)

    @property
    def phases(self):
        return self._phases

    # The recorder's ground truth (recorder.ground_truth): the contact is
    # felt in the guarded phase, whose end (the onset) starts the first segment.
    @property
    def contact_phase(self):
        return next(i for i, ph in enumerate(self._phases) if ph.until_contact_N > 0)

    @property
    def contact_threshold_N(self):
        return self._phases[self.contact_phase].until_contact_N

    onset_starts_segment = True
    end_time = None              # ends when its last phase does

    @property
    def segment_phases(self):
        return [i for i, ph in enumerate(self._phases) if ph.segment_start]

    def _desired(self, x, t):
        """X_OE the script wants at time t, and the progress in the phase."""
        i = int(x[_PHASE])
        A = RigidTransform(_rot(x[_ANCHOR_R]), x[_ANCHOR_P])
        if i >= len(self._phases):
            return A, 1.0
        phase = self._phases[i]
        s = (t - x[_T0]) / phase.duration
        if phase.target is None:
            return A, s
        B = phase.target(A)
        k = np.clip(s, 0, 1) if phase.until_contact_N > 0 else skewed_progress(s, phase.skew)
        p = A.translation() + k * (B.translation() - A.translation())
        R = A.rotation() @ _rot(k * _rotvec(A.rotation().inverse() @ B.rotation()))
        return RigidTransform(R, p), s

    def _update(self, context, discrete_state):
        x = context.get_discrete_state_vector().value().copy()
        t = context.get_time()
        w = self._wrench.Eval(context)
        i = int(x[_PHASE])
        if i < len(self._phases):
            phase = self._phases[i]
            X, s = self._desired(x, t)
            force = np.linalg.norm(w[3:])
            if s >= 1.0 or (phase.until_contact_N > 0 and force >= phase.until_contact_N):
                x[_PHASE] = i + 1
                x[_T0] = t
                x[_ANCHOR_P] = X.translation()
                x[_ANCHOR_R] = _rotvec(X.rotation())
        c = x[_C]
        press = self._press_target(x, t)
        target = self.compliance * w
        dt = self._period
        c_new = c + dt / self.tau * (target - c)
        if press > 0:
            # The environment pushes back along -z_E when the tool pushes in.
            c_new[5] = c[5] + dt * min(self.press_gain * (press + w[5]), self.press_speed)
        x[_C] = np.clip(c_new, -self.max_offset, self.max_offset)
        x[_GIVE] = self._give(x[_GIVE], w[3:], dt)
        gain = 1.0 / (1.0 + np.linalg.norm(w[3:]))
        x[_TREMOR] += dt / self.tau * (gain - x[_TREMOR])
        discrete_state.get_mutable_vector().SetFromVector(x)

    def _give(self, g, F, dt):
        f = np.linalg.norm(F)
        if f > self.push_limit_N:
            g = g + dt * self.give_rate * (f - self.push_limit_N) * F / f
            n = np.linalg.norm(g)
            return g if n <= self.max_give else g * (self.max_give / n)
        return g * (1.0 - dt / self.give_tau)

    def _press_target(self, x, t):
        """The axial force to keep now: ramped from the previous phase's over
        the first 40 % of the phase, so that the tool meets a surface softly."""
        i = int(x[_PHASE])
        if i >= len(self._phases) or self._phases[i].press_N <= 0:
            return 0.0
        phase = self._phases[i]
        before = self._phases[i - 1].press_N if i > 0 else 0.0
        ramp = min(1.0, (t - x[_T0]) / (0.4 * phase.duration))
        return before + ramp * (phase.press_N - before)

    def _command(self, context, output):
        x = context.get_discrete_state_vector().value()
        t = context.get_time()
        X_OE, _ = self._desired(x, t)
        c = x[_C] + x[_TREMOR] * self._tremor(t)
        c[3:] += x[_GIVE]
        output.set_value(self._X_WO @ X_OE @ RigidTransform(_rot(c[:3]), c[3:]))

    def _phase_out(self, context, output):
        output.SetFromVector([context.get_discrete_state_vector()[_PHASE]])
