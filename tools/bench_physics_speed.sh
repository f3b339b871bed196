#!/usr/bin/env bash
# gripsim's whole-trial rate in each engine beside the physics anchor's MuJoCo trial
# (its "elliptic + impratio 10, dt 2 ms" row), measured in one run on the
# same machine. Builds the anchor in /tmp/build-physics-speed and gripsim's bench_trial_rate (so
# the figure is of the current physics), alternates the anchor's `bench 5` and
# `bench_trial_rate 5 ENGINE` for every engine ($ENGINES, default "bullet mujoco") three times
# and writes results/bench/physics_speed.md. Not part of make build/test/demo/bench: it reads
# the anchor outside the repository.
# Usage: tools/bench_physics_speed.sh ANCHOR_DIR [BUILD_DIR]   (paths from the repository root)
# ANCHOR_DIR: the physics anchor's folder (its CMakeLists.txt, bench.cpp and RESULTS.md), outside
# this repository; BUILD_DIR: gripsim's build folder (default build).
set -euo pipefail
cd "$(dirname "$0")/.."
command="tools/bench_physics_speed.sh${*:+ $*}"
if [ $# -lt 1 ]; then
  echo "usage: tools/bench_physics_speed.sh ANCHOR_DIR [BUILD_DIR] (ANCHOR_DIR: the physics anchor's folder)" >&2
  exit 2
fi
anchor=$1
build=${2:-build}
anchor_build=/tmp/build-physics-speed
alternations=3
rounds=5
# The anchor's trial: settle 0.2 + close 0.5 + lift 1 + hold 1 s (its RESULTS.md).
anchor_trial_s=2.7
anchor_row="elliptic + impratio 10, dt 2 ms"
out=results/bench/physics_speed.md
engines=${ENGINES:-bullet mujoco}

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
cmake -S . -B "$build" -DGRIPSIM_BUILD_BENCH=ON >&2 || fail "configuring $build with the benchmarks failed"
cmake --build "$build" --target bench_trial_rate -j2 >&2 ||
  fail "building bench_trial_rate in $build failed (configured with -DGRIPSIM_BUILD_BENCH=ON?)"

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
date=$(date -u '+%Y-%m-%d %H:%M UTC')
load_before=$(uptime)
for a in $(seq "$alternations"); do
  echo "== alternation $a/$alternations: anchor bench $rounds, bench_trial_rate $rounds for $engines" >&2
  # The anchor times wall time: its process's CPU share of wall time shows how much of that
  # was waiting for a core.
  { TIMEFORMAT='%R %U %S'; time "$anchor_build/bench" "$rounds" > "$tmp/anchor$a.md"; } 2> "$tmp/anchor$a.time" ||
    { cat "$tmp/anchor$a.time" >&2; fail "the anchor's bench failed"; }
  for e in $engines; do
    "$build/tools/bench_trial_rate" "$rounds" "$e" > "$tmp/$e$a.md" || fail "bench_trial_rate $rounds $e failed"
  done
done
# The profile: one more run per engine with the step timers on (untimed above: the timers
# cost a little), where each phase's time goes.
for e in $engines; do
  "$build/tools/bench_trial_rate" "$rounds" "$e" --profile > "$tmp/${e}_profile.md" ||
    fail "bench_trial_rate $rounds $e --profile failed"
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

anchor_rows=""
for a in $(seq "$alternations"); do
  ms=$(anchorMs "$tmp/anchor$a.md")
  [ -n "$ms" ] || fail "the anchor's output has no MuJoCo '$anchor_row' row with a median (see $anchor/bench.cpp)"
  m=$(awk -v ms="$ms" -v t="$anchor_trial_s" 'BEGIN { printf "%.2f", 1000 / (ms * t) }')
  cpu_share=$(tail -n1 "$tmp/anchor$a.time" | awk '{ printf "%.0f", 100 * ($2 + $3) / $1 }')
  echo "$m" >> "$tmp/anchor_rates"
  anchor_rows+="| $a | $ms | $m | $cpu_share % |"$'\n'
done
anchor_rate=$(median < "$tmp/anchor_rates")

# Per engine: the median rates over the alternations, the ratios, and the phase breakdown.
summary_rows=""
alternation_rows=""
phase_sections=""
for e in $engines; do
  for a in $(seq "$alternations"); do
    g=$(gripsimCell "$tmp/$e$a.md" "trials per core-second" 1)
    gw=$(gripsimCell "$tmp/$e$a.md" "trials per wall-second" 1)
    [ -n "$g" ] || fail "bench_trial_rate $e printed no 'trials per core-second'"
    echo "$g" >> "$tmp/${e}_rates"
    echo "$gw" >> "$tmp/${e}_wall_rates"
    alternation_rows+="| $e | $a | $g | $gw | $(ratioOf "$g" "$(sed -n "${a}p" "$tmp/anchor_rates")") |"$'\n'
  done
  rate=$(median < "$tmp/${e}_rates")
  wall_rate=$(median < "$tmp/${e}_wall_rates")
  echo "$rate" > "$tmp/${e}_rate"
  last="$tmp/$e$alternations.md"
  summary_rows+="| $e | **$rate** | $wall_rate | **$(ratioOf "$rate" "$anchor_rate")** | $(ratioOf "$wall_rate" "$anchor_rate") | $(gripsimCell "$last" time_step_s 1) / $(gripsimCell "$last" solver_iterations 1) | $(gripsimCell "$last" "steps per trial" 1) / $(gripsimCell "$last" "simulated s per trial" 1) | $(gripsimCell "$last" "successes per round" 1) |"$'\n'
  # Phase shares and ms per trial: the median over the alternations of each run's median.
  phases=$(awk -F'|' '/^\| phase \|/ { on = 1; next } on && /^\|---/ { next } on && /^\|/ { n = $2; gsub(/ /, "", n); print n } on && !/^\|/ { exit }' "$tmp/${e}1.md")
  phase_sections+=$'\n'"**$e**"$'\n\n'"| phase | share of wall time | ms per trial |"$'\n'"| --- | --- | --- |"$'\n'
  for p in $phases; do
    share=$(for a in $(seq "$alternations"); do gripsimCell "$tmp/$e$a.md" "$p" 1 | tr -d ' %'; done | median)
    pms=$(for a in $(seq "$alternations"); do gripsimCell "$tmp/$e$a.md" "$p" 2; done | median)
    phase_sections+="| $p | $(printf '%.1f' "$share") % | $(printf '%.1f' "$pms") |"$'\n'
  done
done
engine_ratio=""
if [ -f "$tmp/bullet_rate" ] && [ -f "$tmp/mujoco_rate" ]; then
  engine_ratio="MuJoCo / Bullet, trials per core-second on the same trials: **$(ratioOf "$(cat "$tmp/mujoco_rate")" "$(cat "$tmp/bullet_rate")")** (results/fidelity/ has each engine's convergence)."
fi
first_engine=${engines%% *}
settings=$(awk '/^\| setting \|/ { on = 1 } on' "$tmp/$first_engine$alternations.md")
commit=$(git rev-parse --short HEAD)
[ -z "$(git status --porcelain -- CMakeLists.txt core sim tools models)" ] || commit+=" plus uncommitted changes"

mkdir -p results/bench
cat > "$out.tmp" <<EOF
# Physics speed: gripsim's trial in each engine beside the physics anchor

Written by \`$command\` (from the repository root), $date, gripsim at $commit.
Machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //').
Load (\`uptime\`) before: \`$load_before\`
Load after: \`$load_after\` (the run's own thread adds about 1)

MuJoCo anchor ($anchor_row): **$anchor_rate** trials per core-second (median of $alternations alternations, from its wall time).

| engine | trials per core-second | per wall-second | ratio to the anchor | by wall time | time step (s) / solver iterations | steps / simulated s per trial | successes per round |
| --- | --- | --- | --- | --- | --- | --- | --- |
$summary_rows
$engine_ratio

Each alternation runs the anchor's \`$anchor_build/bench $rounds\` (Bullet and MuJoCo in
double precision, $rounds timed runs of each setting after a warm-up), then
\`$build/tools/bench_trial_rate $rounds ENGINE\` for each engine ($rounds rounds of every
built-in shape's rank-1 configuration under the default TrialConditions and PhysicsSettings,
disturbance phase off, one thread, after one warm-up trial). The anchor's rate is 1000 / (ms per
simulated second x $anchor_trial_s s of its close-lift-hold trial), from the median of its
runs; gripsim's is trials per second of process CPU time (\`CLOCK_PROCESS_CPUTIME_ID\`), set-up
included, median over rounds. The anchor times wall time around its stepping loop (set-up
excluded), so on a loaded machine its rate counts the time it waited for a core and the ratio
flatters gripsim; the ratio by wall time counts the waiting on both sides. On a quiet machine
(anchor CPU share near 100 %) the two agree.

| alternation | anchor ms per sim s (median) | anchor trials per s | anchor process CPU / wall |
| --- | --- | --- | --- |
$anchor_rows
| engine | alternation | gripsim trials per core-s | per wall-s | ratio to that alternation's anchor |
| --- | --- | --- | --- | --- |
$alternation_rows
Phase breakdown of gripsim's trial: each phase's share of a round's wall time and its ms per
trial (median over rounds, then over alternations):
$phase_sections
Profile: where a trial's time goes, per phase, in ms per trial (one more run of
\`bench_trial_rate $rounds ENGINE --profile\` per engine, the engines' own timers on: Bullet's
profile zones, MuJoCo's \`mjData::timer\`). "engine step" is the time inside the engine's step;
within it, collision detection, building the constraint rows from contacts and joints, the
solver (MuJoCo's noslip pass included), and the rest (dynamics, integration, the adapter's
controllers); "protocol" is the phase's time outside the engine's step (set-up, the wrench LPs
at the end of the hold, the judgement). Contacts and constraint rows per step are means.
$(for e in $engines; do printf '\n'; cat "$tmp/${e}_profile.md"; done)

gripsim's settings and trial conditions (the first engine's run):

$settings
EOF
mv "$out.tmp" "$out"
echo "bench_physics_speed: MuJoCo anchor $anchor_rate trials per core-second; wrote $out" >&2
