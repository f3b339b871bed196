#!/usr/bin/env bash
# make loop: closing the loop (thesis 7.3.1's learned weights). Learns weights on seven built-in
# shapes (scenes/campaigns/loop_learn.yaml), then runs the other seven ranked by the plain sum
# (loop_test_sum.yaml) and by the learned weights (loop_test_learned.yaml), and reports top-1 and
# top-3 clean success of both with bootstrap intervals over shapes (tools/loop_compare.py).
# About 590 trials; writes results/loop/ from scratch. JOBS=N limits the cores used.
set -euo pipefail
build=${1:-build}
gripsim="$build/gripsim"
cd "$(dirname "$0")/.."
[ -x "$gripsim" ] || { echo "loop: $gripsim is missing; run make build" >&2; exit 1; }
jobs=${JOBS:-$(nproc)}
out=results/loop
rm -rf "$out"
mkdir -p "$out"
"$gripsim" campaign scenes/campaigns/loop_learn.yaml --db "$out/learn.db" --jobs "$jobs" -q
"$gripsim" report "$out/learn.db" --out "$out/learn_report" --no-plots -q
cp "$out/learn_report/weights.json" "$out/weights.json"
for r in sum learned; do
  "$gripsim" campaign "scenes/campaigns/loop_test_$r.yaml" --db "$out/test_$r.db" --jobs "$jobs" -q
  "$gripsim" export "$out/test_$r.db" --csv "$out/test_$r.csv"
done
/usr/bin/python3 tools/loop_compare.py "$out/test_sum.csv" "$out/test_learned.csv" "$out/weights.json" "$out"
