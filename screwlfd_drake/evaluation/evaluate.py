"""evaluate(sweep_path, out_dir): a sweep YAML run from Python, as `screwlfd evaluate`.

Loads the sweep (evaluation/sweeps.py), runs it (trial sweeps on the local
worker pool or Ray, resuming from out_dir/trials.jsonl), then writes the
report files into out_dir, each atomically. Returns the paths written.
"""

from pathlib import Path

from screwlfd_drake.demonstrations.atomic_write import atomic_write
from screwlfd_drake.errors import UserError


def evaluate(sweep_path, out_dir, backend="local", address=None, retry_errors=False):
    from screwlfd_drake.evaluation.sweeps import SWEEP_KINDS, load_sweep

    kind, sweep = load_sweep(sweep_path)
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise UserError(f"{out}: exists and is not a directory")
    options = {"retry_errors": retry_errors}
    if kind == "trials":
        from screwlfd_drake.evaluation.backends import make_backend
        options["backend"] = make_backend(backend, sweep.workers, address)
    files = SWEEP_KINDS[kind][2](sweep, out, f"screwlfd evaluate {sweep_path} -o {out_dir}",
                                 options)
    out.mkdir(parents=True, exist_ok=True)
    for name, (data, binary) in files.items():
        atomic_write(out / name, lambda f, d=data: f.write(d), binary=binary)
    return [out / name for name in files]
