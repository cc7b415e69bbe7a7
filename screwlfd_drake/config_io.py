"""Loading configuration dataclasses from YAML with errors a user can act on.

`pydrake.common.yaml.yaml_load_typed` does the loading; before it runs, the
YAML tree is checked against the dataclass schema so that a bad file fails
with one line naming the file and the dotted field (`sim.duration_s: expected
a number, got 'ten'`), as a `UserError`, rather than with a bare ValueError.
"""

import dataclasses
import typing
from pathlib import Path

import yaml
from pydrake.common.yaml import yaml_load_typed

from screwlfd_drake.errors import UserError

_NAMES = {bool: "true or false", int: "an integer", float: "a number", str: "a string"}


def _check(value, hint, where):
    """Raise UserError if the YAML value cannot be loaded as `hint`."""
    origin = typing.get_origin(hint)
    args = typing.get_args(hint)
    if origin is typing.Union:
        if value is None and type(None) in args:
            return
        options = [a for a in args if a is not type(None)]
        errors = []
        for option in options:
            try:
                _check(value, option, where)
                return
            except UserError as e:
                errors.append(str(e))
        raise UserError(errors[0])
    if dataclasses.is_dataclass(hint):
        if not isinstance(value, dict):
            raise UserError(f"{where}: expected a mapping of fields, got {value!r}")
        hints = typing.get_type_hints(hint)
        known = {f.name for f in dataclasses.fields(hint)}
        for key in value:
            if key not in known:
                raise UserError(f"{where}.{key}: unknown field (known: {', '.join(sorted(known))})"
                                .lstrip("."))
        for key, sub in value.items():
            _check(sub, hints[key], f"{where}.{key}".lstrip("."))
        return
    if origin in (list, typing.List):
        if not isinstance(value, list):
            raise UserError(f"{where}: expected a list, got {value!r}")
        for i, item in enumerate(value):
            _check(item, args[0] if args else typing.Any, f"{where}[{i}]")
        return
    if origin in (dict, typing.Dict):
        if not isinstance(value, dict):
            raise UserError(f"{where}: expected a mapping, got {value!r}")
        for k, item in value.items():
            _check(item, args[1] if args else typing.Any, f"{where}.{k}")
        return
    if hint is float:
        ok = isinstance(value, (int, float)) and not isinstance(value, bool)
    elif hint is int:
        ok = isinstance(value, int) and not isinstance(value, bool)
    elif hint in (bool, str):
        ok = isinstance(value, hint)
    else:
        ok = True  # typing.Any and other open types: checked by their user
    if not ok:
        raise UserError(f"{where}: expected {_NAMES.get(hint, hint)}, got {value!r}")


def check_tree(tree, schema, where, label):
    """UserError `label: where.field: ...` if a parsed YAML tree does not fit `schema`."""
    try:
        _check(tree, schema, where)
    except UserError as e:
        raise UserError(f"{label}: {e}") from None


def overlay(config, tree, where, label):
    """`config` (a dataclass instance) with the fields of a parsed YAML tree laid
    over it; UserError `label: where.field: ...` if the tree does not fit."""
    check_tree(tree, type(config), where, label)
    return yaml_load_typed(schema=type(config), data=yaml.safe_dump(tree), defaults=config)


def load_yaml_config(schema, path=None, *, text=None):
    """An instance of dataclass `schema` from a YAML file (or text); UserError on bad input."""
    label = str(path) if path is not None else "<yaml>"
    if text is None:
        try:
            text = Path(path).read_text()
        except FileNotFoundError:
            raise UserError(f"{label}: no such file") from None
        except OSError as e:
            raise UserError(f"{label}: cannot read ({e.strerror})") from None
    try:
        tree = yaml.safe_load(text)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        line = f" line {mark.line + 1}" if mark else ""
        raise UserError(f"{label}:{line} not valid YAML") from None
    if tree is None:
        tree = {}
    try:
        _check(tree, schema, "")
    except UserError as e:
        raise UserError(f"{label}: {e}") from None
    # Top-level fields typed Dict[str, Any] hold raw subtrees (checked later
    # against their own schema); yaml_load_typed cannot build Any, so they
    # are set after it ran.
    raw = {name: tree.pop(name) for name in _raw_fields(schema) if name in tree}
    try:
        config = yaml_load_typed(schema=schema, data=yaml.safe_dump(tree))
    except (RuntimeError, ValueError) as e:
        raise UserError(f"{label}: {e}") from None
    for name, value in raw.items():
        setattr(config, name, value)
    return config


def _raw_fields(schema):
    hints = typing.get_type_hints(schema)
    return [f.name for f in dataclasses.fields(schema)
            if typing.get_origin(hints[f.name]) is dict
            and typing.get_args(hints[f.name])[1:] == (typing.Any,)]
