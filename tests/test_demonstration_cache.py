"""Teacher demonstrations of seeds that are not bundled: recorded once, cached, reused.

The recorder is replaced by one that hands back a bundled demonstration, so
these tests simulate nothing; the real recording is the slow test at the end.
"""

import pytest

from screwlfd_drake.demonstrations.demonstration import load_demonstration
from screwlfd_drake.teacher import cache
from screwlfd_drake.teacher.cache import TeacherFailed
from screwlfd_drake.trial.scenario import DemonstrationSource, make_experiment
from screwlfd_drake.trial.skill_source import demonstration_path


@pytest.fixture
def recorder(tmp_path, monkeypatch):
    """Records go to a fresh cache; `calls` lists (task, seed) per recording."""
    monkeypatch.setenv("SCREWLFD_CACHE_DIR", str(tmp_path / "cache"))
    calls, outcome = [], {"success": True}

    def fake_record(task, seed):
        calls.append((task, seed))
        return load_demonstration(cache.bundled_path(task, 0)), outcome["success"]

    monkeypatch.setattr(cache, "record", fake_record)
    return calls, outcome


def test_bundled_seed_is_read_from_the_package(recorder):
    calls, _ = recorder
    assert cache.teacher_demonstration_path("peg", 3) == cache.bundled_path("peg", 3)
    assert cache.demonstration_id("peg", 3).startswith("bundled:peg_3:")
    assert calls == []


def test_other_seed_is_recorded_once_then_reused(recorder, tmp_path):
    calls, _ = recorder
    path = cache.teacher_demonstration_path("lock", 7, quiet=True)
    assert path == tmp_path / "cache" / "demonstrations" / f"lock_7_{cache.teacher_version('lock')}.npz"
    assert load_demonstration(path).num_samples > 0
    mtime = path.stat().st_mtime_ns
    assert cache.teacher_demonstration_path("lock", 7) == path
    assert calls == [("lock", 7)] and path.stat().st_mtime_ns == mtime
    assert cache.demonstration_id("lock", 7) == f"teacher:lock_7@{cache.teacher_version('lock')}"


def test_version_is_a_hash_of_the_teacher_and_task_sources():
    v = cache.teacher_version("peg")
    assert len(v) == 12 and int(v, 16) >= 0
    assert cache.cached_path("peg", 9).name == f"peg_9_{v}.npz"


def test_failed_demonstration_is_not_cached(recorder):
    calls, outcome = recorder
    outcome["success"] = False
    with pytest.raises(TeacherFailed, match="peg teacher demonstration, seed 11, did not reach"):
        cache.teacher_demonstration_path("peg", 11, quiet=True)
    assert not cache.cached_path("peg", 11).exists()
    outcome["success"] = True
    cache.teacher_demonstration_path("peg", 11, quiet=True)
    assert calls == [("peg", 11), ("peg", 11)]


def test_experiment_naming_an_unbundled_teacher_seed_uses_the_cache(recorder):
    calls, _ = recorder
    e = make_experiment(task="peg", demonstration=DemonstrationSource(teacher_seed=8))
    assert demonstration_path(e) == cache.cached_path("peg", 8)
    assert calls == [("peg", 8)]


def test_materialize_writes_a_recording_made_elsewhere(recorder):
    data = cache.bundled_path("peg", 1).read_bytes()
    path = cache.materialize("peg", 12, "abc", data)
    assert path.read_bytes() == data and path.name == "peg_12_abc.npz"


@pytest.mark.slow
def test_real_recording_of_an_unbundled_peg_seed(tmp_path, monkeypatch):
    monkeypatch.setenv("SCREWLFD_CACHE_DIR", str(tmp_path))
    path = cache.teacher_demonstration_path("peg", 5, quiet=True)
    demo = load_demonstration(path)
    assert demo.contact_onset > 0 and len(demo.boundaries) >= 1
    assert cache.teacher_demonstration_path("peg", 5) == path
