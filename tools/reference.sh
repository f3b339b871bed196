#!/usr/bin/env bash
# make reference: the reference physics campaign from scratch (results/campaigns/reference.db,
# exported as CSV) and its criterion-versus-success report (results/report/), the figures the
# README's headline quotes. Rerun it whenever the physics changes; `make demo` checks its own
# trials against this database.
set -euo pipefail
build=${1:-build}
gripsim="$build/gripsim"
cd "$(dirname "$0")/.."
[ -x "$gripsim" ] || { echo "reference: $gripsim is missing; run make build" >&2; exit 1; }
mkdir -p results/campaigns
rm -f results/campaigns/reference.db
"$gripsim" campaign scenes/campaigns/reference.yaml --db results/campaigns/reference.db
"$gripsim" export results/campaigns/reference.db --csv results/campaigns/reference.csv
"$gripsim" report results/campaigns/reference.db --out results/report
# The gallery's pictures (the report draws and simulates nothing itself); the report rewritten with them.
/usr/bin/python3 tools/gallery.py results/campaigns/reference.db results/report --gripsim "$gripsim" --shapes-dir scenes/campaigns -- -q
