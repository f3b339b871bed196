# The module under test (PYTHONPATH=build/python) and the command line it is compared with
# (GRIPSIM_EXE, set by ctest; otherwise build/gripsim, beside build/python/gripsim/).
import os
import pathlib
import subprocess

import pytest

import gripsim


@pytest.fixture(scope="session")
def exe():
    path = os.environ.get("GRIPSIM_EXE") or str(pathlib.Path(gripsim.__file__).resolve().parents[2] / "gripsim")
    assert os.access(path, os.X_OK), f"no gripsim executable at {path}"
    return path


@pytest.fixture(scope="session")
def run(exe):
    def run_cli(*args, cwd=None):
        done = subprocess.run([exe, *args], capture_output=True, text=True, cwd=cwd)
        assert done.returncode == 0, done.stderr
        return done.stdout
    return run_cli


@pytest.fixture(scope="session")
def campaign_db(tmp_path_factory, run):
    """A tiny campaign (2 shapes x 2 configurations x 2 frictions), run by the command line."""
    d = tmp_path_factory.mktemp("campaign")
    (d / "tiny.yaml").write_text("shapes: [disk, duck]\nconfigurations: {top: 2}\nseed: 5\n"
                                 "conditions: {mu: [0.3, 0.9], pos_error_mm: 1}\nphysics: {hold_s: 0.2}\n")
    run("campaign", str(d / "tiny.yaml"), "-q", "--jobs", "2", "--db", str(d / "campaign.db"))
    return d / "campaign.db"
