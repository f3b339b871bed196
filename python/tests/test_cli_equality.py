# rank() equals configurations.csv / grasps.csv to the last printed digit, simulate() equals
# simulate --json exactly, read_campaign() equals gripsim export row for row.
import csv
import io
import json
import math

import numpy as np
import pytest

import gripsim


def printed(value):
    """A cell as the CSV prints it: integers as such, reals with six decimals, NaN empty."""
    if isinstance(value, (np.integer, int)):
        return str(int(value))
    if isinstance(value, str):
        return value
    if math.isnan(value):
        return ""
    if math.isinf(value):
        return "inf" if value > 0 else "-inf"
    return "%.6f" % value


def csv_rows(path):
    with open(path, newline="") as f:
        return list(csv.reader(f))


def assert_table_equals_csv(table, path):
    rows = csv_rows(path)
    assert list(table.dtype.names) == rows[0]
    assert len(table) == len(rows) - 1
    for record, row in zip(table, rows[1:]):
        assert [printed(record[name]) for name in table.dtype.names] == row


@pytest.mark.parametrize("shape,args,kwargs", [
    ("duck", [], {}),
    ("star", [], {}),
    ("disk", [], {}),
    ("lshape", ["--mu", "0.3", "--weight", "2", "--pos-error-mm", "3"], {"mu": 0.3, "weight": 2, "pos_error_mm": 3}),
    ("shazia", ["--eta-mm", "90", "--min-region-mm", "8"], {"eta_mm": 90, "min_region_mm": 8}),
])
def test_rank_equals_csv(tmp_path, run, shape, args, kwargs):
    run("rank", shape, *args, "--out", str(tmp_path))
    result = gripsim.rank(shape, **kwargs)
    assert_table_equals_csv(result.configurations, tmp_path / "configurations.csv")
    assert_table_equals_csv(result.grasps, tmp_path / "grasps.csv")
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert result.counts == summary["counts"]
    assert result.best["config_id"] == summary["best"]["config_id"]
    assert result.best["quality"] == summary["best"]["quality"]


def test_rank_of_an_array_equals_its_contour_file(tmp_path, run):
    vertices = gripsim.load("triangle").vertices
    path = tmp_path / "triangle.txt"
    path.write_text("".join("%r %r\n" % (x, y) for x, y in vertices))
    run("rank", str(path), "--out", str(tmp_path))
    assert_table_equals_csv(gripsim.rank(vertices).configurations, tmp_path / "configurations.csv")


@pytest.mark.parametrize("shape,config,kwargs", [
    ("duck", "best", {}),
    ("star", 2, {"mu": 0.3, "seed": 7, "pos_error_mm": 2}),
    ("disk", "best", {"mu": 0.8, "weight": 2, "seed": 3}),
    ("square", 1, {"mu": 0.4, "seed": 11, "pos_error_mm": 1.5, "yaw_error_deg": 3, "physics": {"hold_s": 0.2}}),
    ("brick", "best", {"engine": "bullet", "seed": 2, "physics": {"hold_s": 0.1, "engine": "bullet"}}),
])
def test_simulate_equals_json(run, shape, config, kwargs):
    args = ["simulate", shape, "--json", "--config", str(config)]
    flags = {"mu": "--mu", "seed": "--seed", "pos_error_mm": "--pos-error-mm", "weight": "--weight",
             "yaw_error_deg": "--yaw-error-deg", "engine": "--engine"}
    for key, value in kwargs.items():
        if key == "physics":
            args += [arg for k, v in value.items() for arg in ("--physics", f"{k}={v}")]
        else:
            args += [flags[key], str(value)]
    expected = json.loads(run(*args))
    assert expected["engine"] == expected["physics"]["engine"] == kwargs.get("engine", "bullet")
    assert gripsim.simulate(shape, config=config, **kwargs) == expected


def test_simulate_of_a_rank_result_uses_its_ids(run):
    result = gripsim.rank("nut")
    cid = int(result.configurations["config_id"][3])
    expected = json.loads(run("simulate", "nut", "--json", "--config", str(cid), "--seed", "4"))
    assert gripsim.simulate(result, config=cid, seed=4) == expected


def test_read_campaign_equals_export(tmp_path, run, campaign_db):
    out = tmp_path / "export.csv"
    run("export", str(campaign_db), "--csv", str(out))
    rows = csv_rows(out)
    trials = gripsim.read_campaign(str(campaign_db))
    assert list(trials.dtype.names) == rows[0]
    assert len(trials) == len(rows) - 1 == 8
    for record, row in zip(trials, rows[1:]):
        for name, text in zip(rows[0], row):
            value = record[name]
            kind = trials.dtype[name].kind
            if kind == "f":
                assert (math.isnan(value) and text == "") or value == float(text), name
            elif kind == "b":
                assert str(int(value)) == text, name
            else:
                assert str(value) == text, name


DATA = __import__("pathlib").Path(__file__).resolve().parents[2] / "tests" / "data"


def box_obj(path, scale):
    """An 80 x 40 x 20 mm box as an OBJ mesh, coordinates multiplied by scale."""
    corners = [(x, y, z) for x in (0, 80) for y in (0, 40) for z in (0, 20)]
    faces = [(1, 2, 4), (1, 4, 3), (5, 7, 8), (5, 8, 6), (1, 5, 6), (1, 6, 2),
             (3, 4, 8), (3, 8, 7), (1, 3, 7), (1, 7, 5), (2, 6, 8), (2, 8, 4)]
    path.write_text("".join("v %r %r %r\n" % tuple(c * scale for c in v) for v in corners) +
                    "".join("f %d %d %d\n" % f for f in faces))


def test_rank_of_an_image_equals_the_cli(tmp_path, run):
    image = DATA / "mpeg7" / "apple-1.png"
    run("rank", str(image), "--size-mm", "150", "--out", str(tmp_path))
    assert_table_equals_csv(gripsim.rank(gripsim.load(image, size_mm=150)).configurations,
                            tmp_path / "configurations.csv")


def test_rank_of_a_mesh_equals_the_cli_and_mesh_unit_scales(tmp_path, run):
    box_obj(tmp_path / "box_mm.obj", 1)
    box_obj(tmp_path / "box_m.obj", 0.001)
    run("rank", str(tmp_path / "box_mm.obj"), "--out", str(tmp_path))
    in_mm = gripsim.load(tmp_path / "box_mm.obj")
    assert_table_equals_csv(gripsim.rank(in_mm).configurations, tmp_path / "configurations.csv")
    in_m = gripsim.load(tmp_path / "box_m.obj", mesh_unit="m")
    assert in_m.area_mm2 == pytest.approx(3200) and in_mm.area_mm2 == pytest.approx(3200)
    metres = tmp_path / "metres"
    run("rank", str(tmp_path / "box_m.obj"), "--mesh-unit", "m", "--out", str(metres))
    assert_table_equals_csv(gripsim.rank(in_m).configurations, metres / "configurations.csv")
    with pytest.raises(ValueError, match="^mesh_unit: "):
        gripsim.load(tmp_path / "box_mm.obj", mesh_unit="inch")
    with pytest.raises(ValueError, match="^up: "):
        gripsim.load(tmp_path / "box_mm.obj", up="w")


def test_simulate_samples_equals_json(run):
    expected = json.loads(run("simulate", "square", "--json", "--mu", "0.3", "--weight", "3", "--samples", "4",
                              "--physics", "disturbance=false"))
    got = gripsim.simulate("square", mu=0.3, weight=3, samples=4, physics={"disturbance": False})
    assert got == expected
    assert got["samples"] == 4 and len(got["trials"]) == 4
    assert 0 <= got["p_clean_lo"] <= got["p_clean"] <= got["p_clean_hi"] <= 1
    with pytest.raises(ValueError, match="samples"):
        gripsim.simulate("square", samples=0)
    with pytest.raises(TypeError, match="samples"):
        gripsim.simulate("square", samples="four")


def test_select_equals_json(run):
    expected = json.loads(run("select", "calliper", "--json", "--mu", "0.3:0.8", "--pos-error-mm", "1",
                              "--candidates", "3", "--budget", "12", "--seed", "5"))
    got = gripsim.select("calliper", mu=(0.3, 0.8), pos_error_mm=1, candidates=3, budget=12, seed=5, jobs=1)
    for d in (expected, got):
        d.pop("wall_s")
    assert got == expected
    assert len(got["pose"]["object_from_palm"]) == 4
    with pytest.raises(ValueError, match="mu"):
        gripsim.select("calliper", mu="abc")


def test_select_sizes_a_mesh_as_the_cli(tmp_path, run):
    box_obj(tmp_path / "box.obj", 1)
    for extra, kwargs, height in (([], {}, "20 mm"), (["--object-height-mm", "35"], {"object_height_mm": 35}, "35 mm")):
        expected = json.loads(run("select", str(tmp_path / "box.obj"), "--json", "--candidates", "1", "--budget", "2",
                                  *extra))
        got = gripsim.select(tmp_path / "box.obj", candidates=1, budget=2, jobs=1, **kwargs)
        for d in (expected, got):
            d.pop("wall_s")
        assert got == expected
        assert height in got["pose"]["object_frame"]
