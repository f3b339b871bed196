# simulate() releases the GIL: trials on a thread pool equal the same trials run one by one,
# bit for bit (each trial builds a fresh, deterministic world).
from concurrent.futures import ThreadPoolExecutor

import pytest

import gripsim

TRIALS = [("duck", "best", 0.3, 1), ("duck", "best", 0.8, 2), ("star", 1, 0.5, 3),
          ("disk", "best", 0.4, 4), ("nut", 2, 0.6, 5), ("square", "best", 0.9, 6)]


def trial(args):
    shape, config, mu, seed = args
    return gripsim.simulate(shape, config=config, mu=mu, seed=seed, pos_error_mm=1, physics={"hold_s": 0.2})


@pytest.mark.parametrize("workers", [2, 4])
def test_parallel_equals_sequential(workers):
    sequential = [trial(t) for t in TRIALS]
    with ThreadPoolExecutor(max_workers=workers) as pool:
        parallel = list(pool.map(trial, TRIALS))
    assert parallel == sequential


def test_parallel_rank_equals_sequential():
    shapes = ["duck", "star", "rabbit", "ghost"]
    sequential = [gripsim.rank(s).configurations.tobytes() for s in shapes]
    with ThreadPoolExecutor(max_workers=4) as pool:
        parallel = list(pool.map(lambda s: gripsim.rank(s).configurations.tobytes(), shapes))
    assert parallel == sequential
