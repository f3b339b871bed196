# The module as a Python user expects it: NumPy scalars wherever a number goes, TypeError for a
# wrong type and ValueError for a bad value (both naming the keyword), messages in Python's
# terms, .best a dict, rank(weights=), snapshot(yaw_error_deg=), and an import that fails at
# once, saying what to do, in an interpreter the module was not built for.
import json
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import gripsim


@pytest.fixture(scope="module")
def duck():
    return gripsim.rank("duck")


def test_numpy_scalars_are_numbers(duck):
    r = gripsim.rank("duck", mu=np.float32(0.5), pos_error_mm=np.int64(2), weight=np.float64(1),
                     eta_mm=np.array(101.5), min_region_mm=np.int32(6))  # 0.5 is exact in float32
    assert r.configurations.tobytes() == gripsim.rank("duck", mu=0.5).configurations.tobytes()
    shape = gripsim.load("duck")
    assert gripsim.rank(shape, mu=np.float16(0.5)).counts["configurations"] > 0


def test_a_numpy_integer_config_id_simulates_that_configuration(duck):
    cid = duck.configurations["config_id"][0]
    assert isinstance(cid, np.integer)
    trial = gripsim.simulate(duck, config=cid, mu=np.float64(0.5), seed=np.uint8(1),
                             physics={"hold_s": np.float32(0.2), "disturbance": np.bool_(False)})
    assert trial["config_id"] == int(cid)
    assert trial["conditions"]["mu"] == 0.5
    assert trial["physics"]["hold_s"] == pytest.approx(0.2)


@pytest.mark.parametrize("call, keyword", [
    (lambda: gripsim.rank("duck", mu="high"), "mu"),
    (lambda: gripsim.rank("duck", pos_error_mm=None), "pos_error_mm"),
    (lambda: gripsim.rank("duck", weight=True), "weight"),
    (lambda: gripsim.rank("duck", eta_mm=1j), "eta_mm"),
    (lambda: gripsim.rank(42), "shape"),
    (lambda: gripsim.rank(None), "shape"),
    (lambda: gripsim.load(3.5), "source"),
    (lambda: gripsim.load("duck", mesh_unit=1), "mesh_unit"),
    (lambda: gripsim.load("duck", size_mm="big"), "size_mm"),
    (lambda: gripsim.rank("duck", weights=3), "weights"),
    (lambda: gripsim.simulate("duck", config=1.5), "config"),
    (lambda: gripsim.simulate("duck", config=None), "config"),
    (lambda: gripsim.simulate("duck", seed=1.0), "seed"),
    (lambda: gripsim.simulate("duck", engine=1), "engine"),
    (lambda: gripsim.simulate("duck", physics=[("hold_s", 1)]), "physics"),
    (lambda: gripsim.simulate("duck", physics={"hold_s": "abc"}), "physics['hold_s']"),
    (lambda: gripsim.simulate("duck", physics={"disturbance": 1}), "physics['disturbance']"),
    (lambda: gripsim.simulate("duck", physics={"solver_iterations": 2.5}), "physics['solver_iterations']"),
    (lambda: gripsim.snapshot("duck", width="640"), "width"),
    (lambda: gripsim.snapshot("duck", moments="closed"), "moments"),
    (lambda: gripsim.snapshot("duck", overlay_contacts=1), "overlay_contacts"),
    (lambda: gripsim.snapshot("duck", yaw_error_deg="1"), "yaw_error_deg"),
    (lambda: gripsim.read_campaign(5), "db"),
])
def test_a_wrong_type_is_a_type_error_naming_the_keyword(call, keyword):
    with pytest.raises(TypeError) as e:
        call()
    assert str(e.value).startswith(keyword + ": expected "), str(e.value)


@pytest.mark.parametrize("call, keyword", [
    (lambda: gripsim.rank("duck", mu=np.float64(-1)), "mu"),
    (lambda: gripsim.rank("duck", pos_error_mm=np.nan), "pos_error_mm"),
    (lambda: gripsim.simulate("duck", config="worst"), "config"),
    (lambda: gripsim.simulate("duck", config=np.int64(100000)), "config"),
    (lambda: gripsim.simulate("duck", seed=-1), "seed"),
    (lambda: gripsim.simulate("duck", mu=10), "mu"),
    (lambda: gripsim.snapshot("duck", width=np.int64(3)), "width"),
    (lambda: gripsim.snapshot("duck", height=9000), "height"),
    (lambda: gripsim.snapshot("duck", samples=0), "samples"),
    (lambda: gripsim.snapshot("duck", yaw_error_deg=-1), "yaw_error_deg"),
    (lambda: gripsim.snapshot("duck", camera="fisheye"), "camera"),
])
def test_a_bad_value_is_a_value_error_naming_the_keyword(call, keyword):
    with pytest.raises(ValueError) as e:
        call()
    assert str(e.value).startswith(keyword + ": "), str(e.value)


def test_the_value_is_in_the_message():
    with pytest.raises(ValueError, match=r"^mu: .*got 10"):
        gripsim.simulate("duck", mu=10)


def ascii_stl(path, size):
    """A box of size (x, y, z) as an ASCII STL."""
    x, y, z = size
    v = [(a * x, b * y, c * z) for a in (0, 1) for b in (0, 1) for c in (0, 1)]
    faces = [(0, 1, 3), (0, 3, 2), (4, 6, 7), (4, 7, 5), (0, 4, 5), (0, 5, 1),
             (2, 3, 7), (2, 7, 6), (0, 2, 6), (0, 6, 4), (1, 5, 7), (1, 7, 3)]
    lines = ["solid box"]
    for f in faces:
        lines += ["facet normal 0 0 0", "outer loop"] + [f"vertex {' '.join(map(str, v[i]))}" for i in f]
        lines += ["endloop", "endfacet"]
    path.write_text("\n".join(lines + ["endsolid box"]) + "\n")


def test_messages_are_in_python_terms(tmp_path, exe):
    tiny = tmp_path / "box_in_metres.stl"
    ascii_stl(tiny, (0.08, 0.05, 0.04))  # 0.08 mm across read as mm
    with pytest.raises(ValueError) as e:
        gripsim.load(tiny)
    assert 'mesh_unit="m"' in str(e.value) and "--" not in str(e.value), str(e.value)
    cli = subprocess.run([exe, "rank", str(tiny)], capture_output=True, text=True)
    assert "--mesh-unit m" in cli.stderr  # the command line keeps its own terms
    small = tmp_path / "box_small.stl"
    ascii_stl(small, (4, 3, 2))  # 4 mm across: a note, not an error
    shape = gripsim.load(small)
    assert shape.notes and all("--" not in n for n in shape.notes), shape.notes
    assert any('mesh_unit="m"' in n for n in shape.notes)
    assert gripsim.load(tiny, mesh_unit="m").area_mm2 == pytest.approx(80 * 50, rel=1e-3)


def test_best_is_a_dict_of_the_best_configuration(duck):
    best = duck.best
    assert isinstance(best, dict)
    assert list(best) == list(duck.configurations.dtype.names)
    assert best["config_id"] == duck.configurations["config_id"][0]
    assert best["rank"] == 1 and isinstance(best["config_id"], int) and isinstance(best["quality"], float)
    assert best["quality"] == duck.configurations["quality"][0]
    too_big = np.array([[0, 0], [1, 0], [1, 1], [0, 1]]) * 400.0  # 400 mm square: beyond the hand's reach
    assert gripsim.rank(too_big).best is None


def weights_dict():
    crit = {c: {"transform": "clip", "clip_at": 10.0, "weight": 0.0} for c in
            ["c1", "c2", "c3", "c4", "c5", "c6", "s1", "s2", "s3", "s4"]}
    crit["c5"]["weight"] = 3.0  # rank by the real focus's centring alone
    return {"format": "gripsim-weights 1", "campaign": "test", "model": "", "clip_level": 0.9,
            "intercept": 1.0, "criteria": crit, "validation": {}}


def test_rank_takes_weights_as_a_file_or_a_dict(tmp_path, run):
    path = tmp_path / "weights.json"
    path.write_text(json.dumps(weights_dict()))
    by_file = gripsim.rank("duck", weights=path)
    by_dict = gripsim.rank("duck", weights=weights_dict())
    t = by_file.configurations
    assert "learned_score" in t.dtype.names
    assert t.tobytes() == by_dict.configurations.tobytes()
    assert np.all(np.diff(t["learned_score"]) <= 0)
    assert list(t["rank"]) == list(range(1, len(t) + 1))
    assert by_file.best["learned_score"] == t["learned_score"][0]
    assert t["config_id"][0] == t["config_id"][np.argmin(t["c5"])]
    run("rank", "duck", "--weights", str(path), "--out", str(tmp_path / "cli"))
    with open(tmp_path / "cli" / "configurations.csv") as f:
        header = f.readline().strip().split(",")
        first = dict(zip(header, f.readline().strip().split(",")))
    assert int(first["config_id"]) == t["config_id"][0]
    assert float(first["learned_score"]) == pytest.approx(t["learned_score"][0], abs=1e-6)
    assert "learned_score" not in gripsim.rank("duck").configurations.dtype.names
    with pytest.raises(FileNotFoundError):
        gripsim.rank("duck", weights=tmp_path / "none.json")
    bad = weights_dict()
    bad["criteria"]["c4"]["weight"] = "heavy"
    with pytest.raises(ValueError, match=r"criteria\.c4\.weight"):
        gripsim.rank("duck", weights=bad)


def test_snapshot_takes_yaw_error_deg():
    shots = gripsim.snapshot("duck", moments=["closed"], width=32, height=24, samples=1, yaw_error_deg=np.float64(2),
                             physics={"hold_s": 0.1, "disturbance": False})
    assert list(shots) == ["closed"] and shots["closed"].shape == (24, 32, 3)


def package_parent():
    return str(pathlib.Path(gripsim.__file__).resolve().parents[1])


def test_an_interpreter_without_numpy_fails_at_import_saying_what_to_do(tmp_path):
    # A venv of this interpreter without its site-packages: no NumPy there, as in a pyenv python3.
    venv = tmp_path / "bare"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True)
    env = dict(os.environ, PYTHONPATH=package_parent())
    done = subprocess.run([str(venv / "bin" / "python"), "-c", "import gripsim"], capture_output=True, text=True,
                          env=env, cwd=tmp_path)
    assert done.returncode != 0
    last = done.stderr.strip().splitlines()[-1]
    assert last.startswith("ImportError: gripsim was built for "), done.stderr
    assert gripsim._BUILT_FOR in last and "-DPython_EXECUTABLE=" in last and "NumPy" in last


def test_a_module_for_another_python_fails_at_import_saying_what_to_do(tmp_path):
    # The package with a compiled part for another interpreter: _gripsim is not importable.
    package = tmp_path / "gripsim"
    package.mkdir()
    (package / "__init__.py").write_text(pathlib.Path(gripsim.__file__).read_text())
    (package / "_gripsim.cpython-20-x86_64-linux-gnu.so").write_text("")
    env = dict(os.environ, PYTHONPATH=str(tmp_path))
    done = subprocess.run([sys.executable, "-c", "import gripsim"], capture_output=True, text=True, env=env,
                          cwd=tmp_path)  # not the build tree's folder, whose gripsim/ would come first
    assert done.returncode != 0
    last = done.stderr.strip().splitlines()[-1]
    assert last.startswith("ImportError: gripsim was built for "), done.stderr
    assert "-DPython_EXECUTABLE=" + sys.executable in last


def test_a_mesh_is_simulated_at_its_own_height_and_the_given_mass(tmp_path):
    bottle = tmp_path / "bottle.stl"
    ascii_stl(bottle, (0.07, 0.055, 0.191))  # metres
    shape = gripsim.load(bottle, mesh_unit="m")
    assert shape.height_mm == pytest.approx(191, abs=1e-3)
    assert gripsim.load("duck").height_mm is None
    fast = {"hold_s": 0.1, "disturbance": False}
    trial = gripsim.simulate(shape, mass_kg=np.float64(0.066), physics=fast)
    assert trial["object_height_mm"] == pytest.approx(191, abs=2)
    assert trial["object_mass_kg"] == pytest.approx(0.066)
    trial = gripsim.simulate(shape, density_kg_m3=500, object_height_mm=100, weight=2, physics=fast)
    assert trial["object_height_mm"] == 100
    assert trial["object_mass_kg"] == pytest.approx(2 * 500 * 0.07 * 0.055 * 0.1, rel=1e-3)
    duck = gripsim.simulate("duck", physics=fast)
    assert (duck["object_height_mm"], duck["object_mass_kg"]) == (50, 0.3)
    with pytest.raises(ValueError, match=r"^mass_kg: "):
        gripsim.simulate(shape, mass_kg=0)
    with pytest.raises(TypeError, match=r"^density_kg_m3: expected a number"):
        gripsim.simulate(shape, density_kg_m3="light")
