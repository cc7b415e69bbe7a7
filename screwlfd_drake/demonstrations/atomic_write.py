"""Write a file so that a failure never leaves a half-written or overwritten one."""

import os
import tempfile
from pathlib import Path

from screwlfd_drake.errors import UserError


def atomic_write(path, write, binary=False):
    """Call write(f) on a temporary file beside `path`, then rename it over `path`.

    On any failure the temporary file is removed and `path` is left as it was.
    OSErrors become UserError.
    """
    path = Path(path)
    try:
        fd, tmp = tempfile.mkstemp(dir=path.parent if str(path.parent) else ".",
                                   prefix=f".{path.name}.", suffix=".tmp")
    except OSError as e:
        raise UserError(f"cannot write {path}: {e.strerror}") from None
    try:
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600; a saved file gets the usual mode
        with os.fdopen(fd, "wb" if binary else "w") as f:
            write(f)
        os.replace(tmp, path)
    except OSError as e:
        _remove_quietly(tmp)
        raise UserError(f"cannot write {path}: {e.strerror}") from None
    except BaseException:
        _remove_quietly(tmp)
        raise


def _remove_quietly(p):
    try:
        os.unlink(p)
    except OSError:
        pass
