#!/usr/bin/python3
"""Summarises bench_rank's CSV (Google Benchmark, aggregates) as the Markdown note committed
beside it: per-shape medians with the counts, and the median over shapes against the goal."""
import csv
import statistics
import sys


def main(path):
    rows = {}
    with open(path, newline="") as f:
        lines = f.read().splitlines()
    start = next(i for i, l in enumerate(lines) if l.startswith("name,"))
    for r in csv.DictReader(lines[start:]):
        if not r["name"].endswith("_median"):
            continue
        name = r["name"][: -len("_median")]
        rows[name] = r
    print("# bench_rank: contour -> ranked configurations\n")
    print("Regenerate with `make bench` (tools/bench.sh). Image decoding is excluded: each")
    print("silhouette is loaded once before timing (MPEG-7 scaled to 150 mm). Times are the")
    print("median of 5 repetitions, CPU time on one core.\n")
    print("| shape | vertices | regions | triplets | grasps | configurations | CPU us |")
    print("| --- | ---: | ---: | ---: | ---: | ---: | ---: |")
    cpu = {}
    for name, r in rows.items():
        us = float(r["cpu_time"])
        unit = r["time_unit"]
        us = us * {"ns": 1e-3, "us": 1.0, "ms": 1e3}[unit]
        cpu[name] = us
        shape = name.replace("rank/", "")
        print(f"| {shape} | {float(r['vertices']):.0f} | {float(r['regions']):.0f} | "
              f"{float(r['triplets']):.0f} | {float(r['grasps']):.0f} | {float(r['configs']):.0f} | {us:.1f} |")
    builtin = [v for k, v in cpu.items() if "/builtin/" in k]
    mpeg7 = [v for k, v in cpu.items() if "/mpeg7/" in k]
    allv = list(cpu.values())
    print()
    print(f"Median over all {len(allv)} shapes: **{statistics.median(allv) / 1000:.3f} ms** "
          f"(goal 0.2 ms, least acceptable 1 ms); built-in {statistics.median(builtin) / 1000:.3f} ms, "
          f"MPEG-7 {statistics.median(mpeg7) / 1000:.3f} ms; slowest {max(allv) / 1000:.2f} ms.")


if __name__ == "__main__":
    main(sys.argv[1])
