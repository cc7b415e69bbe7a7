"""Where a sweep's jobs run: worker processes on this machine, or a Ray cluster.

    backend = make_backend("local", workers=2)      # or make_backend("ray", address=...)
    for index, ok, value in backend.map(function, payloads):
        ...                                          # in the order they finish

Rules shared by both backends:
- `function` is a module-level function (imported by name in the worker);
  ok is False when the job raised or its worker died, value then the reason
  in one line; the other jobs go on;
- jobs are not retried: a crash is reported once;
- the caller's loop runs in this process, so whatever it writes per
  finished job is written before the next one is waited for.

Local: `workers` spawned processes (Drake objects do not survive a fork),
each fed one job at a time over a pipe, so a worker that dies is known by its
job; a worker ignores Ctrl-C (the sweep stops them), exits when the sweep's
process is gone, and is replaced after `max_jobs_per_worker` jobs to keep
memory bounded. Ray: one task per job (1 CPU each) on the cluster at
`address` (None: the Ray this process already started, else a new local
one on 127.0.0.1 only).
"""

import multiprocessing
import os
import signal
import threading
import time
from collections import deque
from multiprocessing.connection import wait

from screwlfd_drake.errors import UserError

RAY_INSTALL_HINT = "--backend ray needs Ray: pip install -e '.[cluster]' (or pip install 'ray[default]')"


def _one_line(e):
    text = f"{type(e).__name__}: {e}".splitlines()
    return text[0] if text else type(e).__name__


def _exit_with_parent(parent):
    # A sweep killed outright (SIGKILL) leaves its workers behind; one would
    # finish its trial, minutes of a core, for no one.
    while os.getppid() == parent:
        time.sleep(0.5)
    os._exit(1)


def _worker_main(conn, function, max_jobs):
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    threading.Thread(target=_exit_with_parent, args=(os.getppid(),), daemon=True).start()
    for _ in range(max_jobs):
        message = conn.recv()
        if message is None:
            return
        index, payload = message
        try:
            result = (index, True, function(payload))
        except Exception as e:
            result = (index, False, _one_line(e))
        conn.send(result)


class _Worker:
    def __init__(self, context, function, max_jobs):
        self.conn, child = context.Pipe()
        self.process = context.Process(target=_worker_main, args=(child, function, max_jobs),
                                       daemon=True)
        self.process.start()
        child.close()
        self.job = None
        self.jobs_left = max_jobs

    def give(self, index, payload):
        self.conn.send((index, payload))
        self.job = index
        self.jobs_left -= 1

    def stop(self, force):
        try:
            if force:
                self.process.terminate()
            elif self.process.is_alive():
                self.conn.send(None)
        except (OSError, ValueError):
            pass
        self.process.join(timeout=5)
        if self.process.is_alive():
            self.process.kill()
            self.process.join()
        self.conn.close()


class LocalBackend:
    name = "local"

    MAX_JOBS = 8

    def __init__(self, workers=0, max_jobs_per_worker=MAX_JOBS):
        self.workers = workers or multiprocessing.cpu_count()
        self.max_jobs = max_jobs_per_worker

    def describe(self):
        return f"{self.workers} local worker process(es)"

    def close(self):
        pass

    def map(self, function, payloads):
        context = multiprocessing.get_context("spawn")
        todo = deque(enumerate(payloads))
        pool = []
        finished = False
        try:
            while todo or any(w.job is not None for w in pool):
                idle = sum(w.job is None for w in pool)
                while len(pool) < self.workers and len(todo) > idle:
                    pool.append(_Worker(context, function, self.max_jobs))
                    idle += 1
                for w in pool:
                    if w.job is None and todo:
                        w.give(*todo.popleft())
                busy = [w for w in pool if w.job is not None]
                ready = wait([w.conn for w in busy] + [w.process.sentinel for w in busy])
                for w in busy:
                    if w.conn not in ready and w.process.sentinel not in ready:
                        continue
                    result = self._receive(w)
                    w.job = None
                    yield result
                    if w.jobs_left == 0 or not w.process.is_alive():
                        w.stop(force=False)
                        pool.remove(w)
            finished = True
        finally:
            for w in pool:
                w.stop(force=not finished)

    @staticmethod
    def _receive(w):
        try:
            if w.conn.poll():
                return w.conn.recv()
        except (EOFError, OSError):
            pass
        w.process.join(timeout=5)
        return (w.job, False, f"worker process died (exit code {w.process.exitcode})")


def loopback_only(ray):
    """Keep a Ray started here on 127.0.0.1: on Linux Ray swaps a loopback
    node address for the machine's own network address, unless its
    single-machine mode (the one it uses on macOS and Windows) is set, by this
    environment variable for the processes it starts and by the constant for
    this one."""
    os.environ["RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER"] = "0"
    constants = getattr(getattr(ray, "_private", None), "ray_constants", None)
    if constants is not None and hasattr(constants, "ENABLE_RAY_CLUSTER"):
        constants.ENABLE_RAY_CLUSTER = False


class RayBackend:
    name = "ray"

    def __init__(self, address=None):
        try:
            import ray  # noqa: F401
        except ImportError:
            raise UserError(RAY_INSTALL_HINT) from None
        self.address = address
        self._started = False

    def _start(self):
        import ray

        if ray.is_initialized():
            return ray
        try:
            if self.address:
                ray.init(address=self.address)
            else:
                loopback_only(ray)
                ray.init(_node_ip_address="127.0.0.1", include_dashboard=False)
        except Exception as e:
            where = f"the cluster at {self.address}" if self.address else "a local Ray"
            raise UserError(f"--backend ray: cannot start or reach {where}: {_one_line(e)}") \
                from None
        self._started = True
        return ray

    def describe(self):
        ray = self._start()
        return f"a Ray cluster of {int(ray.cluster_resources().get('CPU', 0))} CPU(s)"

    def close(self):
        if self._started:
            import ray
            ray.shutdown()
            self._started = False

    def map(self, function, payloads):
        ray = self._start()
        # max_calls: a fresh worker process after as many jobs as a local one.
        remote = ray.remote(num_cpus=1, max_retries=0, max_calls=LocalBackend.MAX_JOBS)(function)
        pending = {remote.remote(p): i for i, p in enumerate(payloads)}
        try:
            while pending:
                ready, _ = ray.wait(list(pending), num_returns=1)
                index = pending.pop(ready[0])
                try:
                    result = (index, True, ray.get(ready[0]))
                except ray.exceptions.RayTaskError as e:
                    result = (index, False, _one_line(e.cause or e))
                except ray.exceptions.RayError as e:
                    result = (index, False, f"Ray worker lost: {_one_line(e)}")
                yield result
        finally:
            for ref in pending:
                ray.cancel(ref, force=True)


def make_backend(name, workers=0, address=None):
    if name == "local":
        return LocalBackend(workers)
    if name == "ray":
        return RayBackend(address)
    raise UserError(f"--backend: unknown {name!r} (known: local, ray)")
