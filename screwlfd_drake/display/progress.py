"""Progress bars of the long commands: simulated time against its bound.

One bar (tqdm, on stderr) per simulation: simulated seconds out of the
experiment's duration bound, the current mode, the real-time factor, and the
wall time left at the present rate (an upper bound: a skill usually ends
before its bound). Its last line, left on screen, is how the run ended.

    with SimProgress(60.0, "peg forward") as bar:
        bar.update(t, "primitive 1 of 2: 12.0 mm")
        bar.finish("done")

Loops that cannot be handed a bar (the teachers) call `report(t, status)`,
which feeds the bar `activated` by the command, if any.
"""

import sys
import time
from contextlib import contextmanager

from tqdm import tqdm

_FORMAT = ("{desc}: {percentage:3.0f}%|{bar:18}| {n:.1f}/{total:.1f} s simulated "
           "[{elapsed} elapsed, at most {remaining} left{postfix}]")
_FINAL_FORMAT = ("{desc}: {percentage:3.0f}%|{bar:18}| {n:.1f}/{total:.1f} s simulated "
                 "[{elapsed}{postfix}]")


class SimProgress:
    """A tqdm bar of simulated time; `update` is cheap enough to call every step."""

    def __init__(self, total_s, desc, file=None, every_s=0.25):
        self._file = file if file is not None else sys.stderr
        tty = getattr(self._file, "isatty", lambda: False)()
        self._bar = tqdm(total=float(total_s), desc=desc, file=self._file,
                         bar_format=_FORMAT, mininterval=0.5 if tty else 10.0,
                         dynamic_ncols=tty, leave=True)
        self._start = time.perf_counter()
        self._every_s = every_s
        self._next_t = 0.0
        self._t = 0.0
        self._status = ""

    def _postfix(self):
        wall = max(time.perf_counter() - self._start, 1e-9)
        status = f"{self._status}, " if self._status else ""
        return f"{status}{self._t / wall:.2f}x real time"   # tqdm puts ', ' before it

    def update(self, t, status="", total_s=None):
        """Simulated time t (s) reached, in mode `status`."""
        if total_s is not None and total_s != self._bar.total:
            self._bar.total = float(total_s)
        if t < self._next_t:
            return
        self._next_t = t + self._every_s
        self._t, self._status = t, status
        self._bar.postfix = self._postfix()
        self._bar.update(min(t, self._bar.total) - self._bar.n)

    def finish(self, status, t=None):
        """The final line: how the run ended, at simulated time t (default: the last)."""
        if t is not None:
            self._t = t
            self._bar.update(min(t, self._bar.total) - self._bar.n)
        self._status = status
        self._bar.postfix = self._postfix()
        self._bar.bar_format = _FINAL_FORMAT
        self._bar.refresh()

    def close(self):
        self._bar.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


_active = []


@contextmanager
def activated(total_s, desc, file=None):
    """A bar that `report` feeds while the block runs."""
    with SimProgress(total_s, desc, file) as bar:
        _active.append(bar)
        try:
            yield bar
        finally:
            _active.remove(bar)


def report(t, status="", total_s=None):
    """Feeds the activated bar, if a command opened one; else does nothing."""
    if _active:
        _active[-1].update(t, status, total_s)
