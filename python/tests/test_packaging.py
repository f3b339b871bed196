# `pip install .` (pyproject.toml, setup.py) without building: the backend and its requirements
# are the ones Debian ships, the version is the module's, and the wheel's package is the one
# the build tree has. The install itself (a whole CMake build) is checked by hand, as the
# README shows it.
import importlib.util
import pathlib
import subprocess
import sys
import tomllib

import gripsim

ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_pyproject_uses_debians_setuptools_backend():
    meta = tomllib.loads((ROOT / "pyproject.toml").read_text())
    assert meta["build-system"]["build-backend"] == "setuptools.build_meta"
    for requirement in meta["build-system"]["requires"]:
        name = requirement.split(">")[0].split("=")[0].strip()
        assert importlib.util.find_spec(name) is not None, f"{name}: not installed (tools/install-deps.sh)"
    assert meta["project"]["name"] == "gripsim"
    assert "numpy" in meta["project"]["dependencies"]


def test_setup_gives_the_modules_version():
    done = subprocess.run([sys.executable, str(ROOT / "setup.py"), "--version"], capture_output=True, text=True,
                          cwd=ROOT)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip().splitlines()[-1] == gripsim.__version__


def test_the_package_is_the_build_trees():
    package = pathlib.Path(gripsim.__file__).resolve().parent
    assert package.name == "gripsim"
    assert list(package.glob("_gripsim*.so")), "the compiled part beside __init__.py"
