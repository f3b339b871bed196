#!/usr/bin/env bash
# make demo: the main job on the built-in shapes, every output under results/.
#   1. rank every built-in shape (results/rank/<shape>/: configurations.csv, grasps.csv,
#      summary.json, rank.txt)
#   2. the thesis's analyses: Table 5.1 over the built-in shapes, every table and figure of
#      duck, shazia and bridge (results/analysis/)
#   3. 2D figures of the five best grips of each shape (results/figures/<shape>/)
#   4. the reference physics campaign (results/campaigns/reference.db, exported as CSV)
#   5. the criterion-versus-success report (results/report/)
#   6. rendered contact sheets of the campaign's shapes (results/snapshots/)
# Re-running resumes the campaign instead of repeating finished trials.
set -euo pipefail
build=${1:-build}
gripsim="$build/gripsim"
cd "$(dirname "$0")/.."
[ -x "$gripsim" ] || { echo "demo: $gripsim is missing; run make build" >&2; exit 1; }
step() { printf '\n== %s\n' "$*" >&2; }

shapes=$("$gripsim" shapes | awk '{print $1}')

step "rank the built-in shapes -> results/rank"
for s in $shapes; do
  mkdir -p "results/rank/$s"
  "$gripsim" rank "$s" --out "results/rank/$s" > "results/rank/$s/rank.txt"
  head -1 "results/rank/$s/rank.txt" >&2
done

step "thesis analyses (Table 5.1 over the built-in shapes; duck, shazia, bridge) -> results/analysis"
mkdir -p results/analysis
"$gripsim" analyse --all-builtin --out results/analysis > /dev/null
cat results/analysis/table_5_1.txt >&2
for s in duck shazia bridge; do
  "$gripsim" analyse "$s" --seed 1 --out "results/analysis/$s" > /dev/null
  "$gripsim" draw "$s" --top 6 --out "results/analysis/$s/figures" > /dev/null
done

step "2D grip figures of the five best grips -> results/figures"
for s in $shapes; do "$gripsim" draw "$s" --top 5 --out "results/figures/$s" > /dev/null; done

step "reference campaign -> results/campaigns/reference.db"
"$gripsim" campaign scenes/campaigns/reference.yaml --db results/campaigns/reference.db
"$gripsim" export results/campaigns/reference.db --csv results/campaigns/reference.csv

step "criterion-versus-success report -> results/report"
"$gripsim" report results/campaigns/reference.db --out results/report

step "rendered contact sheets of the top grips -> results/snapshots"
for s in $shapes; do "$gripsim" snapshot "$s" --top 5 --mu 0.5 --out results/snapshots > /dev/null; done

step "done: results/report/index.html is the headline"
