"""Time inside our Python LeafSystems, per system class, without cProfile.

`with CallbackTimer() as timer:` replaces, on every LeafSystem subclass of
screwlfd_drake, each method defined in the class body by a wrapper that
accumulates its exclusive time under the class name (a callback that
Evals another of our systems' ports is charged only its own part). Systems
must be BUILT inside the block: Drake keeps the bound method it was given at
port declaration, so only systems constructed while the wrappers are in
place are timed. `timer.time(key, fn)` wraps any other callable (e.g. the
simulator monitor).

The clock is this thread's CPU time by default: on a shared machine, wall
time charges a callback for every preemption that hits it, CPU time does not
(Drake simulates on the calling thread). What a callback spends in C++ on its
own behalf (a plant query it Evals) counts as its time; the wrappers' own
cost is estimated from the call count (`overhead_s`) and reported apart, not
subtracted.
"""

import importlib
import inspect
import pkgutil
import time
from collections import defaultdict

from pydrake.systems.framework import LeafSystem

import screwlfd_drake

# Not systems; __main__ would run the command line on import.
_SKIPPED = ("screwlfd_drake.bench", "screwlfd_drake.commands", "screwlfd_drake.cli",
            "screwlfd_drake.__main__")


def _import_all():
    for info in pkgutil.walk_packages(screwlfd_drake.__path__, "screwlfd_drake."):
        if not info.name.startswith(_SKIPPED):
            try:
                importlib.import_module(info.name)
            except ImportError:
                pass   # an optional dependency (e.g. plotting) missing: not a system


def _our_leaf_systems():
    seen, todo = [], list(LeafSystem.__subclasses__())
    while todo:
        cls = todo.pop()
        todo.extend(cls.__subclasses__())
        if cls.__module__.startswith("screwlfd_drake.") and cls not in seen:
            seen.append(cls)
    return seen


class CallbackTimer:
    def __init__(self, clock=time.thread_time):
        self.clock = clock
        self.seconds = defaultdict(float)
        self.calls = defaultdict(int)
        self.longest = defaultdict(float)  # the longest single call (exclusive), s
        self._stack = []
        self._patched = []

    def time(self, key, fn):
        """fn wrapped so that its exclusive wall time counts under `key`."""
        stack, seconds, calls, longest = self._stack, self.seconds, self.calls, self.longest
        clock = self.clock

        def timed(*args, **kwargs):
            start = clock()
            stack.append(0.0)
            try:
                return fn(*args, **kwargs)
            finally:
                elapsed = clock() - start
                own = elapsed - stack.pop()
                seconds[key] += own
                calls[key] += 1
                if own > longest[key]:
                    longest[key] = own
                if stack:
                    stack[-1] += elapsed
        return timed

    def __enter__(self):
        _import_all()
        for cls in _our_leaf_systems():
            for name, value in list(vars(cls).items()):
                if inspect.isfunction(value) and not name.startswith("__"):
                    setattr(cls, name, self.time(cls.__name__, value))
                    self._patched.append((cls, name, value))
        return self

    def __exit__(self, *exc):
        for cls, name, value in self._patched:
            setattr(cls, name, value)
        self._patched.clear()
        return False

    def reset(self):
        self.seconds.clear()
        self.calls.clear()
        self.longest.clear()

    @property
    def total_s(self):
        return sum(self.seconds.values())

    def overhead_s(self):
        """Estimated cost of the wrappers themselves over all calls so far."""
        probe = self.time("_probe", lambda: None)
        n = 20000
        start = self.clock()
        for _ in range(n):
            probe()
        per_call = (self.clock() - start) / n
        self.seconds.pop("_probe")
        self.calls.pop("_probe")
        self.longest.pop("_probe")
        return per_call * sum(self.calls.values())
