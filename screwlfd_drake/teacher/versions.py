"""What a recording and a trial were made from: per-task source and model digests.

- `task_model_files(task)`: the model files a task's world loads, the Panda's
  and the task's own (its `models` / `model_file` attributes).
- `models_digest(task)`: 12 hex digits of sha256 over those files.
- `teacher_version(task)`: 12 hex digits of sha256 over what a recording of
  `task` is made from: the teacher's sources (teacher/*.py but this file
  and cache.py, which name recordings, not make them), tasks/__init__.py,
  the task's module and every tasks/ module it imports, and its models.
  An edit to one task's sources or models records that task anew and
  leaves the others' recordings and rows alone.

Legacy: until 2026-12-22 one version, a hash of every teacher/ and tasks/
source, named every task's recordings (69ad7681f779 since 2026-12-16) and
the keys held no models. A task whose per-task digest is still the one its
files had then keeps that name, so its cached recordings and committed rows
keep their keys (the files are the same bytes; data/legacy_versions.yaml,
decisions V9).
"""

import ast
import hashlib
from functools import lru_cache
from pathlib import Path

import yaml

from screwlfd_drake.paths import DATA_DIR, MODELS_DIR, PACKAGE_DIR

_NOT_RECORDING = {"cache.py", "versions.py"}
PANDA_MODELS = (MODELS_DIR / "panda_arm.urdf", MODELS_DIR / "panda_hand.urdf")

_LEGACY = yaml.safe_load((DATA_DIR / "legacy_versions.yaml").read_text())
_LEGACY_VERSION = _LEGACY["version"]
_LEGACY_TEACHER = _LEGACY["teacher"]
_LEGACY_MODELS = _LEGACY["models"]


def task_model_files(task):
    """[Path] of the model files the world of `task` loads."""
    from screwlfd_drake.tasks import make_task
    t = make_task(task)
    own = list(getattr(t, "models", ()) or ())
    if getattr(t, "model_file", None):
        own.append(t.model_file)
    return list(PANDA_MODELS) + [Path(p) for p in own]


def _digest(named_files):
    h = hashlib.sha256()
    for name, path in named_files:
        h.update(f"{name}\0".encode())
        h.update(path.read_bytes())
    return h.hexdigest()[:12]


def _model_names(task):
    return [(f"models/{p.relative_to(MODELS_DIR).as_posix()}", p) for p in task_model_files(task)]


@lru_cache(maxsize=None)
def models_digest(task):
    """12 hex digits over the task's model files (names and bytes)."""
    return _digest(_model_names(task))


def models_changed(task):
    """Whether the task's models differ from the ones every committed row was made with."""
    return models_digest(task) != _LEGACY_MODELS.get(task)


def _imported_task_modules(path):
    tree = ast.parse(path.read_text())
    return [node.module.rsplit(".", 1)[1] for node in ast.walk(tree)
            if isinstance(node, ast.ImportFrom) and node.module
            and node.module.startswith("screwlfd_drake.tasks.")]


def task_modules(task):
    """Names of the tasks/ modules a recording of `task` imports, sorted: the
    task's class's module, those the teacher's sources import (the scripts of
    every task share files), and what those import in turn."""
    from screwlfd_drake.tasks import task_info
    todo = [task_info(task).task_class.split(":")[0]]
    for path in (PACKAGE_DIR / "teacher").glob("*.py"):
        if path.name not in _NOT_RECORDING:
            todo += _imported_task_modules(path)
    seen = set()
    while todo:
        name = todo.pop()
        if name not in seen:
            seen.add(name)
            todo += _imported_task_modules(PACKAGE_DIR / "tasks" / f"{name}.py")
    return sorted(seen)


def _teacher_files(task):
    files = [(f"teacher/{p.name}", p) for p in sorted((PACKAGE_DIR / "teacher").glob("*.py"))
             if p.name not in _NOT_RECORDING]
    files.append(("tasks/__init__.py", PACKAGE_DIR / "tasks" / "__init__.py"))
    files += [(f"tasks/{m}.py", PACKAGE_DIR / "tasks" / f"{m}.py") for m in task_modules(task)]
    return files + _model_names(task)


@lru_cache(maxsize=None)
def task_digest(task):
    """12 hex digits over what a recording of `task` is made from (module docstring)."""
    return _digest(_teacher_files(task))


@lru_cache(maxsize=None)
def teacher_version(task):
    """The version that names `task`'s recordings: the legacy one while its
    files are unchanged, else its digest."""
    digest = task_digest(task)
    return _LEGACY_VERSION if digest == _LEGACY_TEACHER.get(task) else digest
