"""The framework's floor for a Python LeafSystem: what one costs per 1 ms step doing nothing.

A chain of `n` systems, each with one vector input, a 1 kHz discrete
update that writes input + 1 into its state, and either its state as the
output (no callback to serve it) or an output computed from the state (one
more Python callback per step, as a system with a calc output pays). The
CPU per step per system is the cost of the pydrake callbacks and the
framework's event and cache work for one system, with no work of ours in
it: what a controller of this many Python stages cannot go below.
"""

import time

N_SYSTEMS = 12   # the trial controller's and station's Python systems, about


def _chain_system(computed_output):
    from pydrake.systems.framework import LeafSystem

    class Stage(LeafSystem):
        def __init__(self):
            super().__init__()
            self._u = self.DeclareVectorInputPort("u", 1)
            self._x = self.DeclareDiscreteState(1)
            if computed_output:
                self.DeclareVectorOutputPort(
                    "y", 1, self._calc, {self.discrete_state_ticket(self._x)})
            else:
                self.DeclareStateOutputPort("y", self._x)
            self.DeclarePeriodicDiscreteUpdateEvent(1e-3, 0.0, self._update)

        def _calc(self, context, output):
            output.SetAtIndex(0, context.get_discrete_state(self._x).GetAtIndex(0))

        def _update(self, context, state):
            state.get_mutable_vector(self._x).SetAtIndex(0, self._u.Eval(context)[0] + 1.0)
    return Stage()


def python_system_floor(duration_s, n=N_SYSTEMS, computed_output=False):
    """CPU microseconds per 1 ms step per system of the chain (module docstring)."""
    from pydrake.systems.analysis import Simulator
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import ConstantVectorSource

    builder = DiagramBuilder()
    previous = builder.AddSystem(ConstantVectorSource([0.0])).get_output_port()
    for _ in range(n):
        stage = builder.AddSystem(_chain_system(computed_output))
        builder.Connect(previous, stage.get_input_port())
        previous = stage.get_output_port()
    simulator = Simulator(builder.Build())
    simulator.Initialize()
    start = time.process_time()
    simulator.AdvanceTo(duration_s)
    return 1e6 * (time.process_time() - start) / (duration_s * 1e3) / n


def floor_rows(duration_s):
    state = python_system_floor(duration_s)
    computed = python_system_floor(duration_s, computed_output=True)
    return [(f"{N_SYSTEMS} empty Python LeafSystems in a chain (1 kHz update, state output)",
             f"{state:.1f} us per system per step (CPU; {N_SYSTEMS * state:.0f} us for all)"),
            ("the same with a computed output read by the next",
             f"{computed:.1f} us per system per step (CPU; {N_SYSTEMS * computed:.0f} us for all)")]
