"""Loading configuration dataclasses from YAML with errors a user can act on.

`pydrake.common.yaml.yaml_load_typed` does the loading; before it runs, the
YAML tree is checked against the dataclass schema so that a bad file fails
with one line naming the file and the dotted field (`sim.duration_s: expected
a number, got 'ten'`), as a `UserError`, rather than with a bare ValueError.
"""

import dataclasses
import math
import typing
from pathlib import Path

import yaml
from pydrake.common.yaml import yaml_load_typed

from screwlfd_drake.errors import UserError

_NAMES = {bool: "true or false", int: "an integer", float: "a number", str: "a string"}


def _yaml_fields(schema):
    """The dataclass fields a YAML file may set (metadata yaml=False: set by code)."""
    return [f for f in dataclasses.fields(schema) if f.metadata.get("yaml", True)]


def _check(value, hint, where, default=None):
    """Raise UserError if the YAML value cannot be loaded as `hint`.

    `default` is the value the field would have: a list of numbers is a
    fixed-size vector (a gain per axis, a bias per channel) and must be as
    long as a non-empty default.
    """
    origin = typing.get_origin(hint)
    args = typing.get_args(hint)
    if origin is typing.Union:
        if value is None and type(None) in args:
            return
        options = [a for a in args if a is not type(None)]
        errors = []
        for option in options:
            try:
                _check(value, option, where, default)
                return
            except UserError as e:
                errors.append(str(e))
        raise UserError(errors[0])
    if dataclasses.is_dataclass(hint):
        if not isinstance(value, dict):
            raise UserError(f"{where}: expected a mapping of fields, got {value!r}")
        hints = typing.get_type_hints(hint)
        known = {f.name for f in _yaml_fields(hint)}
        for key in value:
            if key not in known:
                raise UserError(f"{where}.{key}: unknown field (known: {', '.join(sorted(known))})"
                                .lstrip("."))
        for key, sub in value.items():
            _check(sub, hints[key], f"{where}.{key}".lstrip("."), _field_default(hint, key, default))
        return
    if origin in (list, typing.List):
        if not isinstance(value, list):
            raise UserError(f"{where}: expected a list, got {value!r}")
        for i, item in enumerate(value):
            _check(item, args[0] if args else typing.Any, f"{where}[{i}]")
        if args and args[0] is float and default and len(value) != len(default):
            raise UserError(f"{where}: expected {len(default)} numbers, got {len(value)}")
        return
    if origin in (dict, typing.Dict):
        if not isinstance(value, dict):
            raise UserError(f"{where}: expected a mapping, got {value!r}")
        for k, item in value.items():
            _check(item, args[1] if args else typing.Any, f"{where}.{k}")
        return
    if hint is float:
        ok = isinstance(value, (int, float)) and not isinstance(value, bool)
        if ok and not math.isfinite(value):
            raise UserError(f"{where}: expected a finite number, got {value}")
    elif hint is int:
        ok = isinstance(value, int) and not isinstance(value, bool)
    elif hint in (bool, str):
        ok = isinstance(value, hint)
    else:
        ok = True  # typing.Any and other open types: checked by their user
    if not ok:
        raise UserError(f"{where}: expected {_NAMES.get(hint, hint)}, got {value!r}")


def _field_default(schema, name, instance=None):
    """The value field `name` has in `instance`, or by the schema's default."""
    if instance is not None:
        return getattr(instance, name, None)
    f = next(f for f in dataclasses.fields(schema) if f.name == name)
    if f.default_factory is not dataclasses.MISSING:
        return f.default_factory()
    return None if f.default is dataclasses.MISSING else f.default


def check_tree(tree, schema, where, label, defaults=None):
    """UserError `label: where.field: ...` if a parsed YAML tree does not fit `schema`."""
    try:
        _check(tree, schema, where, defaults)
    except UserError as e:
        raise UserError(f"{label}: {e}") from None


def overlay(config, tree, where, label):
    """`config` (a dataclass instance) with the fields of a parsed YAML tree laid
    over it; UserError `label: where.field: ...` if the tree does not fit."""
    check_tree(tree, type(config), where, label, config)
    return yaml_load_typed(schema=type(config), data=yaml.safe_dump(tree), defaults=config)


def read_yaml_tree(path=None, *, text=None):
    """The parsed YAML of a file (or text): a tree of dicts and lists; UserError if unreadable."""
    label = str(path) if path is not None else "<yaml>"
    if text is None:
        try:
            text = Path(path).read_text()
        except FileNotFoundError:
            raise UserError(f"{label}: no such file") from None
        except IsADirectoryError:
            raise UserError(f"{label}: is a folder, not a YAML file") from None
        except (OSError, UnicodeDecodeError) as e:
            raise UserError(f"{label}: cannot read ({getattr(e, 'strerror', None) or e})") from None
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        line = f" line {mark.line + 1}" if mark else ""
        raise UserError(f"{label}:{line} not valid YAML") from None


def load_typed(schema, tree, defaults, label):
    """`yaml_load_typed` of a checked tree on top of `defaults`; UserError on bad input."""
    check_tree(tree, schema, "", label, defaults)
    try:
        return yaml_load_typed(schema=schema, data=yaml.safe_dump(tree), defaults=defaults)
    except (RuntimeError, ValueError) as e:
        raise UserError(f"{label}: {e}") from None


def load_yaml_config(schema, path=None, *, text=None):
    """An instance of dataclass `schema` from a YAML file (or text) on the
    schema's defaults; UserError on bad input."""
    label = str(path) if path is not None else "<yaml>"
    tree = read_yaml_tree(path, text=text)
    return load_typed(schema, {} if tree is None else tree, schema(), label)
