#!/usr/bin/env bash
# The two-engine check of the grip's wrench space (docs/design.md §Wrench space): the best grip of
# ten built-in shapes at mu 0.5 and 1.0 (disturbance phase off), one trial each on Bullet and on
# MuJoCo, their wrench_force_n, wrench_torque_nmm and grip_force_n side by side, and the median of
# MuJoCo over Bullet over the pairs both held. Writes results/fidelity/wrench_engines.md (or $2).
#   tools/wrench_engines.sh [build/gripsim] [results/fidelity/wrench_engines.md]
set -euo pipefail
exe=${1:-build/gripsim}
out=${2:-results/fidelity/wrench_engines.md}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
shapes="brick bridge calliper disk duck ghost lshape nut rabbit shazia"
for shape in $shapes; do
  for mu in 0.5 1.0; do
    for eng in bullet mujoco; do
      "$exe" simulate "$shape" --config best --mu "$mu" --engine "$eng" --physics disturbance=false --json \
        > "$tmp/$shape-$mu-$eng.json"
    done
  done
done
python3 - "$tmp" "$out" $shapes <<'PY'
import json, statistics, sys
tmp, out, shapes = sys.argv[1], sys.argv[2], sys.argv[3:]
def f(x, d=1):
    return "-" if x is None else f"{x:.{d}f}"
rows, force, torque, grip = [], [], [], []
for s in shapes:
    for mu in ("0.5", "1.0"):
        b = json.load(open(f"{tmp}/{s}-{mu}-bullet.json"))
        m = json.load(open(f"{tmp}/{s}-{mu}-mujoco.json"))
        rows.append(f"| {s} | {mu} | {b['outcome']} | {m['outcome']} | {f(b['wrench_force_n'])} | {f(m['wrench_force_n'])} "
                    f"| {f(b['wrench_torque_nmm'], 0)} | {f(m['wrench_torque_nmm'], 0)} | {f(b['grip_force_n'])} "
                    f"| {f(m['grip_force_n'])} | {b['wrench_note'] or m['wrench_note']} |")
        if b['wrench_force_n'] and m['wrench_force_n']:
            force.append(m['wrench_force_n'] / b['wrench_force_n'])
        if b['wrench_torque_nmm'] and m['wrench_torque_nmm']:
            torque.append(m['wrench_torque_nmm'] / b['wrench_torque_nmm'])
        if b['grip_force_n'] and m['grip_force_n']:
            grip.append(m['grip_force_n'] / b['grip_force_n'])
with open(out, "w") as o:
    o.write("# The grip's wrench space on both engines\n\n"
            "Regenerate: `tools/wrench_engines.sh build/gripsim`. The best grip of each of "
            f"{len(shapes)} built-in shapes at mu 0.5 and 1.0, weight 1, seed 1, disturbance phase off; one "
            "trial per engine. MuJoCo over Bullet, median over the pairs where both have a figure: "
            f"wrench_force_n {statistics.median(force):.3f} ({len(force)} pairs), wrench_torque_nmm "
            f"{statistics.median(torque):.3f} ({len(torque)}), grip_force_n {statistics.median(grip):.3f} ({len(grip)}).\n\n"
            "| shape | mu | Bullet | MuJoCo | wrench force N, Bullet | MuJoCo | wrench torque N mm, Bullet | MuJoCo "
            "| grip force N, Bullet | MuJoCo | note |\n|---|---|---|---|---|---|---|---|---|---|---|\n")
    o.write("\n".join(rows) + "\n")
print(open(out).read())
PY
