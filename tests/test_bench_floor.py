"""bench/floor.py: the chain really runs every stage every tick, and its rows read as costs."""

import re

from screwlfd_drake.bench import floor


def test_every_stage_of_the_chain_updates_every_tick():
    # Each stage writes its input + 1: after 11 ticks stage k reads k + 1,
    # so none is skipped and the chain really is a chain.
    from pydrake.systems.analysis import Simulator
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import ConstantVectorSource
    b = DiagramBuilder()
    previous = b.AddSystem(ConstantVectorSource([0.0])).get_output_port()
    stages = []
    for _ in range(3):
        stage = b.AddSystem(floor._chain_system(True))
        b.Connect(previous, stage.get_input_port())
        previous = stage.get_output_port()
        stages.append(stage)
    simulator = Simulator(b.Build())
    simulator.AdvanceTo(0.0105)   # ticks at 0, 1, ..., 10 ms
    context = simulator.get_context()
    values = [s.get_output_port().Eval(s.GetMyContextFromRoot(context))[0] for s in stages]
    assert values == [1.0, 2.0, 3.0]


def test_the_rows_give_a_cost_per_system():
    rows = floor.floor_rows(0.05)
    assert len(rows) == 2
    for _, text in rows:
        assert re.match(r"\d+\.\d us per system per step", text)
