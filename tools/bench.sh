#!/usr/bin/env bash
# make bench: runs every benchmark of tools/bench and rewrites its figures under results/bench/
# (CSV from Google Benchmark, median of repetitions). The .md notes beside them explain each
# figure and the machine it was measured on. Run it on a quiet machine: timings on a loaded
# one say little.
set -euo pipefail
build=${1:-build}
cd "$(dirname "$0")/.."
mkdir -p results/bench
for b in bench_rank bench_analyse bench_trial bench_campaign bench_render; do
  exe="$build/tools/$b"
  [ -x "$exe" ] || { echo "bench: $exe missing (built with GRIPSIM_BUILD_BENCH=ON?)" >&2; exit 1; }
  echo "== $b" >&2
  "$exe" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
    --benchmark_out="results/bench/$b.csv" --benchmark_out_format=csv
done
/usr/bin/python3 tools/bench_summary.py results/bench/bench_rank.csv > results/bench/bench_rank.md
