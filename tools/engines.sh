#!/usr/bin/env bash
# make engines: the two-engine campaign from scratch, scenes/campaigns/engines.yaml:
# every trial in Bullet and in MuJoCo. Writes results/engines/ (engines.db, engines.csv with one
# row per trial and engine, report/ with its "Two engines" section and each engine's end-state
# snapshot of the trials they disagree on most). JOBS=N limits the cores used.
set -euo pipefail
build=${1:-build}
gripsim="$build/gripsim"
cd "$(dirname "$0")/.."
[ -x "$gripsim" ] || { echo "engines: $gripsim is missing; run make build" >&2; exit 1; }
jobs=${JOBS:-$(nproc)}
out=results/engines
rm -rf "$out"
mkdir -p "$out"
"$gripsim" campaign scenes/campaigns/engines.yaml --db "$out/engines.db" --jobs "$jobs" -q
"$gripsim" export "$out/engines.db" --csv "$out/engines.csv"
"$gripsim" report "$out/engines.db" --out "$out/report" -q
/usr/bin/python3 tools/engine_snapshots.py "$out/engines.db" "$out/report" --gripsim "$gripsim" -- -q
/usr/bin/python3 tools/gallery.py "$out/engines.db" "$out/report" --gripsim "$gripsim" --shapes-dir scenes/campaigns -- -q
