"""The Python API: lazy top-level exports, `python -m`, --version, the README's example."""

import os
import re
import subprocess
import sys
from pathlib import Path

import screwlfd_drake

REPO = Path(__file__).resolve().parents[1]


def _python(*args):
    return subprocess.run([sys.executable, *args], capture_output=True, text=True, cwd=REPO,
                          timeout=120)


def test_importing_the_package_does_not_load_drake():
    out = _python("-c", "import sys, screwlfd_drake; print('pydrake' in sys.modules)")
    assert out.stdout.strip() == "False", out.stderr


def test_every_export_resolves():
    for name in screwlfd_drake.__all__:
        assert getattr(screwlfd_drake, name) is not None, name


def test_python_dash_m_and_version():
    out = _python("-m", "screwlfd_drake", "--version")
    assert out.returncode == 0 and out.stdout.strip() == f"screwlfd {screwlfd_drake.__version__}"
    assert _python("-m", "screwlfd_drake").returncode == 2   # help, as `screwlfd`


def test_the_readme_example_runs(tmp_path, monkeypatch):
    readme = (REPO / "README.md").read_text()
    example = re.search(r"<!-- python-example -->\s*```python\n(.*?)```", readme, re.S).group(1)
    assert 8 <= len(example.strip().splitlines()) <= 14
    # Run where it writes its files; the repository's data and experiments are beside it.
    for name in ("experiments", "screwlfd_drake"):
        os.symlink(REPO / name, tmp_path / name)
    monkeypatch.chdir(tmp_path)
    namespace = {}
    exec(compile(example, "README.md", "exec"), namespace)
    assert namespace["result"].success, namespace["result"].summary()
    assert (tmp_path / "trial.png").stat().st_size > 10_000
