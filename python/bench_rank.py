#!/usr/bin/env python3
"""gripsim.rank from Python against the same rankings in C++ (build/bench_rank), issue 17.

Usage: PYTHONPATH=build/python /usr/bin/python3 python/bench_rank.py [BUILD_DIR] > results/bench/bench_python.md

Both sides time the ranking of a contour loaded beforehand, as repetitions of many calls,
and report the median over repetitions of the mean wall time per call. Python is timed twice:
rank() alone, and rank() plus building the configurations and grasps arrays.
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


def cpp_medians(build):
    pattern = "rank/builtin/(" + "|".join(SHAPES) + ")$"
    out = subprocess.run([os.path.join(build, "bench_rank"), "--benchmark_filter=" + pattern,
                          "--benchmark_repetitions=%d" % REPETITIONS, "--benchmark_report_aggregates_only=true",
                          "--benchmark_min_time=%g" % MIN_SECONDS, "--benchmark_format=json"],
                         capture_output=True, text=True, check=True).stdout
    medians = {}
    for b in json.loads(out)["benchmarks"]:
        if b.get("aggregate_name") == "median":
            scale = {"us": 1.0, "ms": 1e3, "ns": 1e-3}[b["time_unit"]]
            medians[b["run_name"].split("/")[-1]] = b["real_time"] * scale
    return medians


def python_median(call):
    n = 1
    while True:  # calls per repetition: enough for MIN_SECONDS
        t = time.perf_counter()
        for _ in range(n):
            call()
        if time.perf_counter() - t >= MIN_SECONDS:
            break
        n *= 2
    means = []
    for _ in range(REPETITIONS):
        t = time.perf_counter()
        for _ in range(n):
            call()
        means.append((time.perf_counter() - t) / n * 1e6)
    return statistics.median(means)


def main():
    build = sys.argv[1] if len(sys.argv) > 1 else "build"
    load_before = os.getloadavg()
    cpp = cpp_medians(build)
    rows = []
    for name in SHAPES:
        shape = gripsim.load(name)
        alone = python_median(lambda: gripsim.rank(shape))

        def with_arrays():
            r = gripsim.rank(shape)
            return r.configurations, r.grasps
        arrays = python_median(with_arrays)
        rows.append((name, cpp[name], alone, arrays))
    load_after = os.getloadavg()
    uptime = subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()
    print("# bench_python: gripsim.rank from Python against C++\n")
    print("Regenerate with `PYTHONPATH=build/python /usr/bin/python3 python/bench_rank.py build`")
    print("(Release build). Median over %d repetitions of the mean wall time per call, each repetition"
          % REPETITIONS)
    print("at least %g s; C++ is build/bench_rank's rank/builtin/NAME (real time), the contour loaded" % MIN_SECONDS)
    print("before timing on both sides. The issue's bound: rank() at most 1.20 x the C++ time.\n")
    print("| shape | C++ us | Python rank() us | ratio | rank() + arrays us | ratio |")
    print("| --- | ---: | ---: | ---: | ---: | ---: |")
    for name, c, a, b in rows:
        print("| %s | %.1f | %.1f | %.3f | %.1f | %.3f |" % (name, c, a, a / c, b, b / c))
    print("\nMachine load (1, 5, 15 min) before: %.2f %.2f %.2f; after: %.2f %.2f %.2f; `uptime` after: %s"
          % (*load_before, *load_after, uptime))
    print("\nThe machine was shared with other builds while this ran (2 cores): absolute times are")
    print("noisy, the ratios are the figures to read.")


if __name__ == "__main__":
    main()
