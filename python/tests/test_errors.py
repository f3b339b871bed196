# Bad input raises the documented exception with the command line's message; a few thousand
# malformed arrays and strings never crash the interpreter.
import math
import random
import subprocess

import numpy as np
import pytest

import gripsim


def cli_error(exe, *args):
    done = subprocess.run([exe, *args], capture_output=True, text=True)
    assert done.returncode == 2
    line = done.stderr.strip().splitlines()[-1]
    assert line.startswith("gripsim: error: ")
    return line[len("gripsim: error: "):]


def test_unknown_builtin_is_file_not_found_with_the_cli_message(exe):
    with pytest.raises(FileNotFoundError) as e:
        gripsim.load("duckk")
    assert e.value.strerror == cli_error(exe, "rank", "duckk")
    assert e.value.filename == "duckk"


def test_missing_file(tmp_path):
    with pytest.raises(OSError):
        gripsim.load(tmp_path / "none.txt")
    with pytest.raises(FileNotFoundError):
        gripsim.read_campaign(str(tmp_path / "none.db"))


def test_not_a_campaign_database(tmp_path):
    bad = tmp_path / "bad.db"
    bad.write_text("not sqlite")
    with pytest.raises(ValueError):
        gripsim.read_campaign(str(bad))


def test_bad_contour_file_has_the_cli_message(tmp_path, exe):
    bad = tmp_path / "bowtie.txt"
    bad.write_text("0 0\n10 10\n10 0\n0 10\n")
    with pytest.raises(ValueError) as e:
        gripsim.load(str(bad))
    assert str(e.value) == cli_error(exe, "rank", str(bad))


@pytest.mark.parametrize("vertices", [
    [[0, 0], [10, 10], [10, 0], [0, 10]],         # self-intersecting
    [[0, 0], [math.nan, 0], [0, 10]],              # NaN
    [[0, 0], [math.inf, 0], [0, 10]],              # infinite
    [[0, 0], [1, 1]],                              # too few vertices
    [[0, 0], [1, 1], [2, 2]],                      # no area
    np.zeros((0, 2)),
    np.zeros((5, 3)),
    np.zeros(6),
])
def test_bad_arrays_are_value_errors(vertices):
    with pytest.raises(ValueError):
        gripsim.load(np.asarray(vertices, dtype=float))


@pytest.mark.parametrize("source", [None, 3, 2.5, {"a": 1}, object(), [["a", "b"], ["c", "d"], ["e", "f"]]])
def test_wrong_types_are_type_or_value_errors(source):
    with pytest.raises((TypeError, ValueError)):
        gripsim.load(source)


def test_parameters_out_of_range_name_the_keyword():
    with pytest.raises(ValueError, match=r"^mu: "):
        gripsim.rank("duck", mu=-1)
    with pytest.raises(ValueError, match=r"^weight: "):
        gripsim.simulate("duck", weight=0)
    with pytest.raises(ValueError, match=r"^pos_error_mm: "):
        gripsim.simulate("duck", pos_error_mm=math.nan)
    with pytest.raises(ValueError, match=r"^config: "):
        gripsim.simulate("duck", config=100000)
    with pytest.raises(ValueError, match=r"^config: "):
        gripsim.simulate("duck", config="worst")
    with pytest.raises(ValueError, match=r"^physics: unknown setting 'gravity'"):
        gripsim.simulate("duck", physics={"gravity": 1})
    with pytest.raises(TypeError):
        gripsim.rank("duck", mu="high")


# The condition keywords are the trial's condition table: each documented with its range and
# default, and a keyword that is no condition refused as Python refuses an unknown keyword.
def test_condition_keywords_come_from_the_condition_table():
    for name in ("mu", "weight", "pos_error_mm", "yaw_error_deg"):
        for function in (gripsim.simulate, gripsim.select, gripsim.snapshot):
            assert name in function.__doc__, (function.__name__, name)
    assert "(0, 10), default 0.5" in gripsim.simulate.__doc__
    for function in (gripsim.simulate, gripsim.select, gripsim.snapshot):
        with pytest.raises(TypeError, match=rf"^{function.__name__}\(\) got an unexpected keyword argument 'gravity'$"):
            function("duck", gravity=1)
    with pytest.raises(ValueError, match=r"^yaw_error_deg: must be in \[0, 90\] deg, got 91$"):
        gripsim.simulate("duck", yaw_error_deg=91)


def test_an_unknown_engine_names_the_accepted_ones(exe):
    with pytest.raises(ValueError, match=r"^engine: unknown engine 'ode' \(expected bullet or mujoco\)$"):
        gripsim.simulate("duck", engine="ode")
    with pytest.raises(ValueError, match=r"^physics: unknown engine 'Bullet'"):
        gripsim.simulate("duck", physics={"engine": "Bullet"})
    with pytest.raises(ValueError, match=r"^engine: 'mujoco' disagrees with physics' engine 'bullet'"):
        gripsim.simulate("duck", engine="mujoco", physics={"engine": "bullet"})
    with pytest.raises(ValueError, match=r"^engine: unknown engine"):
        gripsim.snapshot("duck", engine="ode")
    assert "bullet or mujoco" in cli_error(exe, "simulate", "duck", "--engine", "ode")


@pytest.mark.filterwarnings("ignore:Casting complex values")  # complex arrays are cast on purpose
def test_fuzz_malformed_arrays_and_strings():
    rng = random.Random(17)
    specials = [math.nan, math.inf, -math.inf, 0.0, -0.0, 1e300, -1e300, 1e-300, 5e-324]
    outcomes = {"ok": 0, "ValueError": 0, "TypeError": 0, "OSError": 0}
    for i in range(3000):
        kind = i % 4
        if kind == 0:  # random polygons, mostly self-intersecting
            n = rng.randint(0, 12)
            source = np.array([[rng.uniform(-100, 100), rng.uniform(-100, 100)] for _ in range(n)]).reshape(n, 2)
        elif kind == 1:  # special values planted in a valid square
            source = np.array([[0, 0], [50, 0], [50, 50], [0, 50]], dtype=float)
            for _ in range(rng.randint(1, 3)):
                source[rng.randrange(4), rng.randrange(2)] = rng.choice(specials)
        elif kind == 2:  # odd shapes and dtypes
            shape = rng.choice([(0,), (3,), (3, 1), (3, 3), (2, 2, 2), (1, 2), (4, 2)])
            dtype = rng.choice([float, int, np.float32, complex, bool, object, np.uint8])
            source = np.ones(shape, dtype=dtype) * (rng.random() > 0.5)
        else:  # strings: names, paths, bytes that are not shapes
            alphabet = "duck/.\\:*?\0\n é€🦆" + "abcdefghijklmnopqrstuvwxyz0123456789.-_"
            source = "".join(rng.choice(alphabet) for _ in range(rng.randint(0, 24)))
            if rng.random() < 0.1:
                source = rng.choice(["", "/", ".", "..", "/dev/null", "/proc", "x.png", "x.stl", "x.txt", "duck "])
        try:
            gripsim.load(source)
            outcomes["ok"] += 1
        except ValueError:
            outcomes["ValueError"] += 1
        except TypeError:
            outcomes["TypeError"] += 1
        except OSError:
            outcomes["OSError"] += 1
    assert sum(outcomes.values()) == 3000
    assert outcomes["ValueError"] > 0 and outcomes["OSError"] > 0


def test_to_pandas_without_pandas_is_an_import_error(monkeypatch):
    import builtins
    real_import = builtins.__import__

    def no_pandas(name, *args, **kwargs):
        if name == "pandas":
            raise ImportError("no pandas here")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_pandas)
    monkeypatch.delitem(__import__("sys").modules, "pandas", raising=False)
    with pytest.raises(ImportError, match="needs pandas"):
        gripsim.rank("square").to_pandas()


TRIAL_RANGES = {"mu": lambda v: 0 < v < 10, "weight": lambda v: 0 < v <= 100,
                "pos_error_mm": lambda v: 0 <= v <= 100, "yaw_error_deg": lambda v: 0 <= v <= 90}


def test_fuzz_parameters():
    rng = random.Random(7)
    triangle = gripsim.load("triangle")
    values = [math.nan, math.inf, -math.inf, -1.0, 0.0, 1e-300, 0.4, 2.0, 1e300, "0.4", None, [1], -(2 ** 70)]
    for _ in range(1000):
        kwargs = {k: rng.choice(values) for k in rng.sample(["mu", "pos_error_mm", "weight", "eta_mm",
                                                             "generation_mu", "min_region_mm"], rng.randint(1, 3))}
        try:
            gripsim.rank(triangle, **kwargs)
        except (ValueError, TypeError):
            pass
        trial = {k: rng.choice(values) for k in rng.sample(list(TRIAL_RANGES), 2)}
        seed = rng.choice([0, 1, -1, 2 ** 64, "x"])
        if seed in (0, 1) and all(isinstance(v, float) and TRIAL_RANGES[k](v) for k, v in trial.items()):
            continue  # a valid trial: not what this test is about
        with pytest.raises((ValueError, TypeError)):
            gripsim.simulate(triangle, seed=seed, **trial)
