"""Shared helpers for the LeafSystem unit tests: stepping a lone system."""

import numpy as np
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.systems.analysis import Simulator


def simulator_for(system):
    """(simulator, context) for a system alone; inputs still to be fixed."""
    simulator = Simulator(system)
    return simulator, simulator.get_mutable_context()


def advance_ticks(simulator, ticks, period_s=1e-3):
    """Advance by a whole number of ticks.

    Drake handles the update due at the end time at the start of the next
    AdvanceTo, so after this call `ticks` updates have run and the next one
    will sample whatever the inputs are fixed to by then.
    """
    done = round(simulator.get_context().get_time() / period_s)
    # k * period, as Drake times its periodic events; t + n * period drifts.
    simulator.AdvanceTo((done + ticks) * period_s)


def value(system, context, name):
    """A vector output port's value as a numpy array (a float for 1-vectors)."""
    v = np.array(system.GetOutputPort(name).Eval(context))
    return float(v[0]) if v.shape == (1,) else v


def pose(rpy=(0.0, 0.0, 0.0), p=(0.0, 0.0, 0.0)):
    return RigidTransform(RollPitchYaw(*rpy), np.asarray(p, dtype=float))


def wrench(torque=(0.0, 0.0, 0.0), force=(0.0, 0.0, 0.0)):
    """[tx, ty, tz, fx, fy, fz]."""
    return np.concatenate([np.asarray(torque, float), np.asarray(force, float)])
