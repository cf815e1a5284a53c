"""The wheel: built from the source tree, installed into a fresh virtual environment (the test
environment's dependencies on its path, amphijax only from the wheel), run from another
directory. Everything the package reads at run time must ship in it: a non-editable install
once ended the first `amphijax takeoff` in a FileNotFoundError for its flight-test file."""

import json
import os
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest

ROOT = Path(__file__).parents[1]
pytestmark = pytest.mark.slow


def _run(cmd, **kwargs):
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=600, **kwargs)
    assert p.returncode == 0, (cmd, p.stdout[-2000:], p.stderr[-3000:])
    return p


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """(python, amphijax script, environment, working directory) of the installed wheel."""
    tmp = tmp_path_factory.mktemp("wheel")
    # from a copy of what the build reads: setuptools reuses a build/ folder in the source tree,
    # whose stale files would hide a data file missing from the package list
    src = tmp / "src"
    shutil.copytree(ROOT / "amphijax", src / "amphijax", ignore=shutil.ignore_patterns("__pycache__"))
    for name in ("pyproject.toml", "README.md", "LICENSE"):
        shutil.copy2(ROOT / name, src / name)
    build = _run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(tmp / "dist"), str(src)])
    assert "warning" not in (build.stdout + build.stderr).lower(), build.stdout + build.stderr
    wheel = next((tmp / "dist").glob("amphijax-*.whl"))
    venv = tmp / "venv"
    _run([sys.executable, "-m", "venv", "--without-pip", str(venv)])
    python = venv / "bin" / "python"
    # amphijax from the wheel alone; its dependencies from the test environment (PYTHONPATH
    # entries do not run the editable install's .pth hook, so the source tree stays out)
    env = {**os.environ, "PYTHONPATH": sysconfig.get_paths()["purelib"]}
    _run([sys.executable, "-m", "pip", "--python", str(python), "install", "--no-deps", "--no-index", "-q",
          str(wheel)], env=env)
    work = tmp / "elsewhere"
    work.mkdir()
    return python, venv / "bin" / "amphijax", env, work


def test_wheel_ships_every_data_file(installed):
    python, _, env, work = installed
    code = ("import amphijax, json, pathlib; from importlib import resources; "
            "root = pathlib.Path(str(resources.files('amphijax') / 'data')); "
            "print(json.dumps({'file': amphijax.__file__, "
            "'data': sorted(str(p.relative_to(root)) for p in root.rglob('*.toml'))}))")
    out = json.loads(_run([str(python), "-c", code], env=env, cwd=work).stdout)
    assert str(ROOT) not in out["file"] and "site-packages" in out["file"]
    data = ROOT / "amphijax" / "data"
    source = sorted(str(p.relative_to(data)) for p in data.rglob("*.toml"))
    assert out["data"] == source
    # the readers of that data, from the installed copy
    code = ("import amphijax; from amphijax.indicators import flight_test; from amphijax import tank; "
            "flight_test(); [amphijax.load_aircraft(n) for n in ('ag600-class', 'icon-a5')]; "
            "tank.load_tank_test(); print('ok')")
    _run([str(python), "-c", code], env=env, cwd=work)


def test_installed_command_runs_a_takeoff(installed):
    _, script, env, work = installed
    version = _run([str(script), "--version"], env=env, cwd=work).stdout.strip()
    assert version.startswith("amphijax ")
    out = json.loads(_run([str(script), "takeoff", "--json"], env=env, cwd=work).stdout.strip().splitlines()[-1])
    assert out["status"] == "lifted off" and 600 < out["liftoff_distance_m"] < 850
