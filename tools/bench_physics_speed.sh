#!/usr/bin/env bash
# Issue 13 point 6: gripsim's whole-trial rate beside the physics anchor's MuJoCo trial (its
# "elliptic + impratio 10, dt 2 ms" row), measured in one run on the same machine. Builds the
# anchor in /tmp/build-physics-speed and gripsim's bench_trial_rate (so the figure is of the
# current physics), alternates the anchor's `bench 5` and `bench_trial_rate 5` three times and
# writes results/bench/physics_speed.md. Not part of make build/test/demo/bench: it reads the
# anchor outside the repository.
# Usage: tools/bench_physics_speed.sh [ANCHOR_DIR] [BUILD_DIR]   (paths from the repository root)
set -euo pipefail
cd "$(dirname "$0")/.."
command="tools/bench_physics_speed.sh${*:+ $*}"
anchor=${1:-../shared/anchors/physics-speed}
build=${2:-build}
anchor_build=/tmp/build-physics-speed
alternations=3
rounds=5
# The anchor's trial: settle 0.2 + close 0.5 + lift 1 + hold 1 s (its RESULTS.md).
anchor_trial_s=2.7
anchor_row="elliptic + impratio 10, dt 2 ms"
out=results/bench/physics_speed.md

fail() { echo "bench_physics_speed: $*" >&2; exit 1; }

[ -f "$anchor/CMakeLists.txt" ] && [ -f "$anchor/bench.cpp" ] ||
  fail "no physics anchor in '$anchor' (expected its CMakeLists.txt and bench.cpp; pass the anchor's folder as ANCHOR_DIR)"
[ -f "$build/CMakeCache.txt" ] ||
  fail "'$build' is not a configured build: cmake -S . -B $build -DCMAKE_BUILD_TYPE=Release -DGRIPSIM_BUILD_BENCH=ON"

if [ ! -f "$anchor_build/CMakeCache.txt" ]; then
  cmake -S "$anchor" -B "$anchor_build" -DCMAKE_BUILD_TYPE=Release >&2 ||
    fail "configuring the anchor failed; it needs: apt-get install -y --no-install-recommends libmujoco-dev libbullet-dev"
fi
cmake --build "$anchor_build" --target bench -j2 >&2 || fail "building the anchor in $anchor_build failed"
cmake --build "$build" --target bench_trial_rate -j2 >&2 ||
  fail "building bench_trial_rate in $build failed (configured with -DGRIPSIM_BUILD_BENCH=ON?)"

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
date=$(date -u '+%Y-%m-%d %H:%M UTC')
load_before=$(uptime)
for a in $(seq "$alternations"); do
  echo "== alternation $a/$alternations: anchor bench $rounds, bench_trial_rate $rounds" >&2
  # The anchor times wall time: its process's CPU share of wall time shows how much of that
  # was waiting for a core.
  { TIMEFORMAT='%R %U %S'; time "$anchor_build/bench" "$rounds" > "$tmp/anchor$a.md"; } 2> "$tmp/anchor$a.time" ||
    { cat "$tmp/anchor$a.time" >&2; fail "the anchor's bench failed"; }
  "$build/tools/bench_trial_rate" "$rounds" > "$tmp/gripsim$a.md"
done
load_after=$(uptime)

# The median column of the anchor's MuJoCo row, found by the header's names.
anchorMs() {
  awk -F'|' -v row="$anchor_row" '
    /^\| engine \|/ { for (i = 1; i <= NF; ++i) { gsub(/^ +| +$/, "", $i); if ($i == "median") col = i } }
    col && $2 ~ /MuJoCo/ && index($3, row) { gsub(/ /, "", $col); print $col; exit }' "$1"
}
# Column COL (1: the first after "|") of the row named NAME in a bench_trial_rate table.
gripsimCell() {
  awk -F'|' -v name="$2" -v col="$3" '{ n = $2; gsub(/^ +| +$/, "", n) } n == name { v = $(col + 2); gsub(/^ +| +$/, "", v); print v; exit }' "$1"
}
median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2) }'; }

ratioOf() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", a / b }'; }

rows=""
for a in $(seq "$alternations"); do
  ms=$(anchorMs "$tmp/anchor$a.md")
  [ -n "$ms" ] || fail "the anchor's output has no MuJoCo '$anchor_row' row with a median (see $anchor/bench.cpp)"
  g=$(gripsimCell "$tmp/gripsim$a.md" "trials per core-second" 1)
  gw=$(gripsimCell "$tmp/gripsim$a.md" "trials per wall-second" 1)
  [ -n "$g" ] || fail "bench_trial_rate printed no 'trials per core-second'"
  m=$(awk -v ms="$ms" -v t="$anchor_trial_s" 'BEGIN { printf "%.2f", 1000 / (ms * t) }')
  cpu_share=$(tail -n1 "$tmp/anchor$a.time" | awk '{ printf "%.0f", 100 * ($2 + $3) / $1 }')
  echo "$m" >> "$tmp/anchor_rates"
  echo "$g" >> "$tmp/gripsim_rates"
  echo "$gw" >> "$tmp/gripsim_wall_rates"
  rows+="| $a | $ms | $m | $cpu_share % | $g | $gw | $(ratioOf "$g" "$m") | $(ratioOf "$gw" "$m") |"$'\n'
done
anchor_rate=$(median < "$tmp/anchor_rates")
gripsim_rate=$(median < "$tmp/gripsim_rates")
gripsim_wall_rate=$(median < "$tmp/gripsim_wall_rates")
ratio=$(ratioOf "$gripsim_rate" "$anchor_rate")
wall_ratio=$(ratioOf "$gripsim_wall_rate" "$anchor_rate")

# Phase shares and ms per trial: the median over the alternations of each run's median.
phases=$(awk -F'|' '/^\| phase \|/ { on = 1; next } on && /^\|---/ { next } on && /^\|/ { n = $2; gsub(/ /, "", n); print n } on && !/^\|/ { exit }' "$tmp/gripsim1.md")
phase_rows=""
for p in $phases; do
  share=$(for a in $(seq "$alternations"); do gripsimCell "$tmp/gripsim$a.md" "$p" 1 | tr -d ' %'; done | median)
  ms=$(for a in $(seq "$alternations"); do gripsimCell "$tmp/gripsim$a.md" "$p" 2; done | median)
  phase_rows+="| $p | $(printf '%.1f' "$share") % | $(printf '%.1f' "$ms") |"$'\n'
done
last="$tmp/gripsim$alternations.md"
settings=$(awk '/^\| setting \|/ { on = 1 } on' "$last")
commit=$(git rev-parse --short HEAD)
[ -z "$(git status --porcelain -- CMakeLists.txt core sim tools models)" ] || commit+=" plus uncommitted changes"

mkdir -p results/bench
cat > "$out.tmp" <<EOF
# Physics speed: gripsim's trial beside the physics anchor (issue 13 point 6)

Written by \`$command\` (from the repository root), $date, gripsim at $commit.
Machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //').
Load (\`uptime\`) before: \`$load_before\`
Load after: \`$load_after\` (the run's own thread adds about 1)

| | median of $alternations alternations |
| --- | --- |
| gripsim, trials per core-second | **$gripsim_rate** |
| MuJoCo anchor ($anchor_row), trials per core-second (from its wall time) | **$anchor_rate** |
| ratio gripsim / MuJoCo anchor | **$ratio** |
| the same by wall time: gripsim trials per wall-second, ratio | $gripsim_wall_rate, $wall_ratio |
| gripsim time step (s) / solver iterations | $(gripsimCell "$last" time_step_s 1) / $(gripsimCell "$last" solver_iterations 1) |
| gripsim steps / simulated s per trial | $(gripsimCell "$last" "steps per trial" 1) / $(gripsimCell "$last" "simulated s per trial" 1) |
| gripsim successes per round | $(gripsimCell "$last" "successes per round" 1) |

Each alternation runs the anchor's \`$anchor_build/bench $rounds\` (Bullet and MuJoCo in
double precision, $rounds timed runs of each setting after a warm-up), then
\`$build/tools/bench_trial_rate $rounds\` ($rounds rounds of every built-in shape's rank-1
configuration under the default TrialConditions and PhysicsSettings, one thread, after one
warm-up trial). The anchor's rate is 1000 / (ms per simulated second x $anchor_trial_s s of its
close-lift-hold trial), from the median of its runs; gripsim's is trials per second of process
CPU time (\`CLOCK_PROCESS_CPUTIME_ID\`), set-up included, median over rounds. The anchor times
wall time around its stepping loop (set-up excluded), so on a loaded machine its rate counts
the time it waited for a core and the first ratio flatters gripsim; the ratio by wall time
counts the waiting on both sides. On a quiet machine (anchor CPU share near 100 %) the two
agree.

| alternation | anchor ms per sim s (median) | anchor trials per s | anchor process CPU / wall | gripsim trials per core-s | gripsim trials per wall-s | ratio | ratio by wall time |
| --- | --- | --- | --- | --- | --- | --- | --- |
$rows
Phase breakdown of gripsim's trial: each phase's share of a round's wall time and its ms per
trial (median over rounds, then over alternations):

| phase | share of wall time | ms per trial |
| --- | --- | --- |
$phase_rows
gripsim's settings and trial conditions:

$settings
EOF
mv "$out.tmp" "$out"
echo "bench_physics_speed: gripsim $gripsim_rate, MuJoCo anchor $anchor_rate trials per core-second, ratio $ratio; wrote $out" >&2
