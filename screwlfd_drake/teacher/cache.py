"""Teacher demonstrations of any seed: bundled if shipped, else recorded once and cached.

    teacher_demonstration_path(task, seed)   the file: data/TASK_SEED.npz if
                                             bundled, else the cache's copy,
                                             recorded by the simulated teacher
                                             on first use

Cache rules:
- folder: $SCREWLFD_CACHE_DIR, else $XDG_CACHE_HOME/screwlfd, else
  ~/.cache/screwlfd; files `demonstrations/TASK_SEED_VERSION.npz` in the
  bundled format (recorder.save_bundled);
- VERSION (`teacher_version(task)`, teacher/versions.py) is a hash of what a
  recording of the task is made from: the teacher's sources, the tasks/
  modules they and the task import, and the task's models. A change to
  one of those records that task anew; a change elsewhere (station,
  controller) does not;
- a recording whose forward task check fails is not cached
  (TeacherFailed, a UserError naming task and seed), nor one the teacher's
  validation rejects;
- files are written atomically, so two processes recording the same seed
  at once leave one whole file.
"""

import hashlib
import os
import sys
from pathlib import Path

from screwlfd_drake.errors import UserError
from screwlfd_drake.paths import DATA_DIR
from screwlfd_drake.tasks import task_info
from screwlfd_drake.teacher.versions import teacher_version


class TeacherFailed(UserError):
    """The simulated teacher's demonstration did not reach the task's success state."""


def cache_root():
    explicit = os.environ.get("SCREWLFD_CACHE_DIR")
    if explicit:
        return Path(explicit)
    xdg = os.environ.get("XDG_CACHE_HOME")
    return (Path(xdg) if xdg else Path.home() / ".cache") / "screwlfd"


def bundled_path(task, seed):
    return DATA_DIR / f"{task}_{seed}.npz"


def is_bundled(task, seed):
    task_info(task)
    return bundled_path(task, seed).is_file()


def demonstration_id(task, seed):
    """What identifies the demonstration's content: the bundled file's name and
    hash, or the teacher's task, seed and code version (recording is seeded)."""
    if is_bundled(task, seed):
        digest = hashlib.sha256(bundled_path(task, seed).read_bytes()).hexdigest()
        return f"bundled:{task}_{seed}:{digest[:12]}"
    return f"teacher:{task}_{seed}@{teacher_version(task)}"


def cached_path(task, seed, version=None):
    return cache_root() / "demonstrations" / f"{task}_{seed}_{version or teacher_version(task)}.npz"


def record(task, seed):
    """(Demonstration, success) of the simulated teacher at `seed`, nominal fixture
    (DemonstrationRejected, a UserError, if the recording breaks validation.py)."""
    from screwlfd_drake.teacher.demonstrate import record_demonstration

    demo, report = record_demonstration(task, seed)
    return demo, report.success


def record_to_cache(task, seed, quiet=False):
    """Record seed's demonstration into the cache (TeacherFailed if its check fails)."""
    from screwlfd_drake.teacher.recorder import save_bundled

    path = cached_path(task, seed)
    if not quiet:
        print(f"recording the {task} teacher demonstration, seed {seed} (not bundled) "
              f"into {path}", file=sys.stderr, flush=True)
    demo, success = record(task, seed)
    if not success:
        raise TeacherFailed(f"the {task} teacher demonstration, seed {seed}, did not reach the "
                            "task's success state (not cached)")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise UserError(f"cannot create the demonstration cache {path.parent}: {e.strerror}") \
            from None
    save_bundled(demo, path)
    return path


def teacher_demonstration_path(task, seed, quiet=False):
    """The demonstration file of teacher `seed` (see the module docstring)."""
    if seed < 0:
        raise UserError(f"teacher seed must be >= 0, got {seed}")
    if is_bundled(task, seed):
        return bundled_path(task, seed)
    path = cached_path(task, seed)
    return path if path.is_file() else record_to_cache(task, seed, quiet)


def materialize(task, seed, version, data):
    """The cache file of a demonstration recorded elsewhere (a sweep's driver),
    written from its bytes if this machine has none: a worker on another node
    learns from the driver's recording, not from one of its own."""
    path = cached_path(task, seed, version)
    if not path.is_file():
        from screwlfd_drake.demonstrations.atomic_write import atomic_write
        path.parent.mkdir(parents=True, exist_ok=True)
        atomic_write(path, lambda f: f.write(data), binary=True)
    return path
