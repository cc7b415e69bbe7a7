from dataclasses import dataclass, field
from typing import List, Optional

import pytest

from screwlfd_drake.config_io import load_yaml_config
from screwlfd_drake.errors import UserError


@dataclass
class Sim:
    duration_s: float = 10.0
    realtime: bool = False


@dataclass
class Example:
    task: str = "peg"
    seed: int = 0
    fractions: List[float] = field(default_factory=list)
    demo: Optional[str] = None
    sim: Sim = field(default_factory=Sim)


def test_loads_nested_fields_and_defaults():
    e = load_yaml_config(Example, text="task: lock\nsim: {duration_s: 3}\nfractions: [0.5]")
    assert e.task == "lock" and e.sim.duration_s == 3.0 and e.fractions == [0.5]
    assert e.seed == 0 and e.demo is None


@pytest.mark.parametrize("text, message", [
    ("tsk: lock", "tsk: unknown field"),
    ("seed: abc", "seed: expected an integer, got 'abc'"),
    ("sim: {duration_s: ten}", "sim.duration_s: expected a number, got 'ten'"),
    ("sim: {foo: 1}", "sim.foo: unknown field"),
    ("fractions: [0.5, x]", "fractions[1]: expected a number"),
    ("sim: 3", "sim: expected a mapping"),
    ("task: [unclosed", "not valid YAML"),
])
def test_bad_input_names_the_field(text, message):
    with pytest.raises(UserError, match=message.replace("[", r"\[").replace("]", r"\]")):
        load_yaml_config(Example, text=text)


def test_missing_file(tmp_path):
    with pytest.raises(UserError, match="no such file"):
        load_yaml_config(Example, tmp_path / "nope.yaml")
