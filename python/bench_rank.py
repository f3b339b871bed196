#!/usr/bin/env python3
"""gripsim.rank from Python against the same rankings in C++ (build/tools/bench_rank).

Usage: PYTHONPATH=build/python /usr/bin/python3 python/bench_rank.py [BUILD_DIR] > results/bench/bench_python.md

Both sides time the ranking of a contour loaded beforehand, as repetitions of many calls
(C++ and Python repetitions interleaved), and report the median over repetitions of the mean
CPU time per call. Python is timed twice: rank() alone, and rank() plus building the
configurations and grasps arrays.
"""
import json
import os
import statistics
import subprocess
import sys
import time

import gripsim

SHAPES = ["duck", "star", "rabbit", "disk", "nut", "shazia"]
REPETITIONS = 9
MIN_SECONDS = 0.2  # per repetition


def cpp_time(build, name):
    """CPU us per call of one bench_rank repetition of rank/builtin/NAME."""
    out = subprocess.run([os.path.join(build, "tools", "bench_rank"), "--benchmark_filter=rank/builtin/%s$" % name,
                          "--benchmark_min_time=%g" % MIN_SECONDS, "--benchmark_format=json"],
                         capture_output=True, text=True, check=True).stdout
    b = json.loads(out)["benchmarks"][0]
    return b["cpu_time"] * {"us": 1.0, "ms": 1e3, "ns": 1e-3}[b["time_unit"]]


def calls_for(call):
    n = 1
    while True:  # calls per repetition: enough for MIN_SECONDS
        t = time.process_time()
        for _ in range(n):
            call()
        if time.process_time() - t >= MIN_SECONDS:
            return n
        n *= 2


def python_time(call, n):
    """CPU us per call over n calls."""
    t = time.process_time()
    for _ in range(n):
        call()
    return (time.process_time() - t) / n * 1e6


def main():
    build = sys.argv[1] if len(sys.argv) > 1 else "build"
    load_before = os.getloadavg()
    rows = []
    for name in SHAPES:
        shape = gripsim.load(name)

        def alone():
            return gripsim.rank(shape)

        def with_arrays():
            r = gripsim.rank(shape)
            return r.configurations, r.grasps
        n_alone, n_arrays = calls_for(alone), calls_for(with_arrays)
        times = {"cpp": [], "alone": [], "arrays": []}
        for _ in range(REPETITIONS):  # interleaved, so that both sides see the same load
            times["cpp"].append(cpp_time(build, name))
            times["alone"].append(python_time(alone, n_alone))
            times["arrays"].append(python_time(with_arrays, n_arrays))
        rows.append((name, *(statistics.median(times[k]) for k in ("cpp", "alone", "arrays"))))
    load_after = os.getloadavg()
    uptime = subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()
    print("# bench_python: gripsim.rank from Python against C++\n")
    print("Regenerate with `PYTHONPATH=build/python /usr/bin/python3 python/bench_rank.py build`")
    print("(Release build). Median over %d repetitions of the mean CPU time per call (each repetition at"
          % REPETITIONS)
    print("least %g s; C++ and Python repetitions interleaved so that both see the same load). C++ is" % MIN_SECONDS)
    print("build/tools/bench_rank's rank/builtin/NAME, one repetition per run; the contour is loaded")
    print("before timing on both sides. The issue's bound: rank() at most 1.20 x the C++ time.\n")
    print("| shape | C++ us | Python rank() us | ratio | rank() + arrays us | ratio |")
    print("| --- | ---: | ---: | ---: | ---: | ---: |")
    for name, c, a, b in rows:
        print("| %s | %.1f | %.1f | %.3f | %.1f | %.3f |" % (name, c, a, a / c, b, b / c))
    print("\nMachine load (1, 5, 15 min) before: %.2f %.2f %.2f; after: %.2f %.2f %.2f; `uptime` after: %s"
          % (*load_before, *load_after, uptime))
    print("\nThe load above says whether anything else ran beside it (2 cores here; about 1 is this")
    print("benchmark alone). C++ and Python share the load: the ratios are the figures to read.")


if __name__ == "__main__":
    main()
