"""Jobs for the local backend's tests, importable by a spawned worker without Drake."""

import os


def double_or_die(x):
    if x == "die":
        os._exit(9)  # a worker killed mid-trial (segfault, OOM killer)
    if x == "raise":
        raise ValueError("bad input\nsecond line")
    return 2 * x


def note_pid_and_sleep(path):
    with open(path, "w") as f:
        f.write(str(os.getpid()))
    import time
    time.sleep(60)
