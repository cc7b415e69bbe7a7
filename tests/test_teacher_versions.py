"""Per-task versions: a recording and a row name the sources and models they were made from."""

import pytest

from screwlfd_drake.evaluation import conditions
from screwlfd_drake.evaluation.conditions import key_dict
from screwlfd_drake.paths import MODELS_DIR
from screwlfd_drake.tasks import ALL_TASK_NAMES, TASK_NAMES
from screwlfd_drake.teacher import versions


def _clear_caches():
    for f in (versions.models_digest, versions.task_digest, versions.teacher_version):
        f.cache_clear()


@pytest.fixture
def fresh_caches():
    _clear_caches()
    yield
    _clear_caches()


def test_every_model_file_belongs_to_a_task():
    # A model file no task names would not enter any version or key.
    claimed = {p.resolve() for t in ALL_TASK_NAMES for p in versions.task_model_files(t)}
    on_disk = {p.resolve() for ext in ("*.sdf", "*.urdf") for p in MODELS_DIR.rglob(ext)}
    assert on_disk <= claimed


def test_a_task_records_from_its_module_and_what_the_teacher_imports():
    modules = versions.task_modules("battery")
    assert {"base", "battery", "battery_fixture"} <= set(modules)
    assert "novel" not in modules


def test_a_changed_model_changes_only_its_tasks_version_and_keys(monkeypatch, tmp_path,
                                                                fresh_caches):
    real = versions.task_model_files
    block = tmp_path / "screw_block.sdf"
    block.write_bytes(real("screw")[-1].read_bytes())

    def files(task):   # every task's models, the screw's block a copy we may edit
        return real(task)[:-1] + [block] if task == "screw" else real(task)

    monkeypatch.setattr(versions, "task_model_files", files)
    monkeypatch.setattr(versions, "_model_names", lambda t: [(p.name, p) for p in files(t)])
    monkeypatch.setattr(versions, "_LEGACY_TEACHER", {t: versions.task_digest(t) for t in TASK_NAMES})
    monkeypatch.setattr(versions, "_LEGACY_MODELS",
                        {t: versions.models_digest(t) for t in ALL_TASK_NAMES})
    _clear_caches()
    assert {versions.teacher_version(t) for t in TASK_NAMES} == {versions._LEGACY_VERSION}
    assert key_dict({"task": "screw"}) == {"task": "screw"}

    block.write_text(block.read_text() + "<!-- edited -->\n")
    _clear_caches()
    assert conditions.models_changed("screw") and not conditions.models_changed("novel_screw")
    assert key_dict({"task": "screw"})["models"] == versions.models_digest("screw")
    assert key_dict({"task": "peg"}) == {"task": "peg"}
    assert versions.teacher_version("screw") != versions._LEGACY_VERSION
    assert versions.teacher_version("lock") == versions._LEGACY_VERSION
