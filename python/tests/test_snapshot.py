# snapshot() returns the moments the command line writes as PNGs, pixel for pixel.
import numpy as np
import pytest

import gripsim


def test_snapshot_equals_the_cli_pngs(tmp_path, run):
    image = pytest.importorskip("matplotlib.image")
    run("snapshot", "duck", "--size", "80x60", "--moments", "closed,lifted", "--seed", "2", "--out", str(tmp_path))
    shots = gripsim.snapshot("duck", width=80, height=60, moments=["closed", "lifted"], seed=2)
    assert sorted(shots) == ["closed", "lifted"]
    best = gripsim.rank("duck").best["config_id"]
    for moment, pixels in shots.items():
        assert pixels.shape == (60, 80, 3) and pixels.dtype == np.uint8
        png = image.imread(str(tmp_path / f"duck_config{best}_{moment}.png"))
        assert np.array_equal(pixels, np.rint(png[:, :, :3] * 255).astype(np.uint8))


def test_snapshot_bad_options_are_value_errors():
    with pytest.raises(ValueError, match="^moments: unknown moment 'opened'"):
        gripsim.snapshot("duck", moments=["opened"])
    with pytest.raises(ValueError, match="^camera: "):
        gripsim.snapshot("duck", camera="fisheye")
    with pytest.raises(ValueError, match="^width: "):
        gripsim.snapshot("duck", width=8)
