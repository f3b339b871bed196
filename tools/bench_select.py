#!/usr/bin/python3
"""Does `gripsim select` choose grips that hold? (results/select/)

Usage: tools/bench_select.py [--gripsim build/gripsim] [--out results/select] [--shapes NAME ...]
                             [--candidates 10] [--budget 100] [--eval-trials 24] [--jobs N]
                             [--mu 0.3:0.8] [--weight 1] [--pos-error-mm 1] [--yaw-error-deg 2]

For every shape (default: the built-in shapes and the 32 MPEG-7 silhouettes of tests/data/mpeg7,
the images at --size-mm 110):
  1. `gripsim select SHAPE --json --seed 1` under the variation model: the chosen configuration
     and the trials it spent;
  2. an independent evaluation, `gripsim select SHAPE --evaluate K --seed 1000003 --json`: every
     one of the N candidates runs K fresh trials (other seeds) under the same model;
  3. from the evaluation, the clean rate of select's choice, of the rank-1 grip, and of the
     oracle, the best of the N candidates. The maximum of N noisy rates is biased upwards (the
     winner's curse), so the oracle is also given split-half: chosen on the evaluation's first
     half of trials, scored on its second half.
Shapes without a feasible grip (select exits 2) are listed and left out of the means.
Writes OUT/per_shape.csv, OUT/summary.md and OUT/summary.json; intervals are 95 % percentile
bootstrap intervals over shapes (2000 replicates, seed 1), paired differences on the same draws.
"""
import argparse
import csv
import json
import os
import random
import subprocess
import sys
import time

REPLICATES = 2000
EVAL_SEED = 1000003


def builtin_shapes(gripsim):
    out = subprocess.run([gripsim, "shapes"], check=True, capture_output=True, text=True).stdout
    return [line.split()[0] for line in out.splitlines() if line.strip()]


def mpeg7_shapes(root):
    folder = os.path.join(root, "tests", "data", "mpeg7")
    return sorted(os.path.join(folder, f) for f in os.listdir(folder) if f.endswith(".png"))


def run_select(gripsim, shape, extra, args):
    cmd = [gripsim, "select", shape, "--json", "--candidates", str(args.candidates),
           "--mu", args.mu, "--weight", args.weight, "--pos-error-mm", args.pos_error_mm,
           "--yaw-error-deg", args.yaw_error_deg] + extra
    if shape.endswith(".png"):
        cmd += ["--size-mm", "110"]
    if args.jobs:
        cmd += ["--jobs", str(args.jobs)]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode == 2:
        return None, p.stderr.strip()
    if p.returncode != 0:
        sys.exit(f"bench_select.py: {' '.join(cmd)} exited {p.returncode}: {p.stderr.strip()}")
    return json.loads(p.stdout), ""


def bootstrap(values, rng):
    """Mean and 95 % percentile interval over shapes."""
    n = len(values)
    if n == 0:
        return float("nan"), float("nan"), float("nan")
    means = sorted(sum(values[rng.randrange(n)] for _ in range(n)) / n for _ in range(REPLICATES))
    return sum(values) / n, means[int(0.025 * REPLICATES)], means[int(0.975 * REPLICATES) - 1]


def shape_row(args, i, shapes, shape, infeasible):
    """One shape: select's choice and the evaluation of every candidate (None without a feasible grip,
    noted in infeasible)."""
    name = os.path.splitext(os.path.basename(shape))[0] if os.path.sep in shape else shape
    sel, why = run_select(args.gripsim, shape, ["--seed", "1", "--budget", str(args.budget)], args)
    if sel is None:
        infeasible.append((name, why))
        print(f"[{i + 1}/{len(shapes)}] {name}: {why}", file=sys.stderr)
        return None
    ev, _ = run_select(args.gripsim, shape, ["--seed", str(EVAL_SEED), "--evaluate", str(args.eval_trials)], args)
    rate = {c["config_id"]: c["p_clean"] for c in ev["candidates"]}
    # Split halves of the evaluation: the oracle chosen on its first half of trials (ties: the
    # better rank), scored on the second.
    half = args.eval_trials // 2
    clean = lambda seq: sum(o == "clean" for o in seq) / max(1, len(seq))
    first = {c["config_id"]: (clean(c["outcomes"][:half]), -c["rank"]) for c in ev["candidates"]}
    second = {c["config_id"]: clean(c["outcomes"][half:]) for c in ev["candidates"]}
    split_oracle = second[max(first, key=lambda k: first[k])]
    rank1 = min(ev["candidates"], key=lambda c: c["rank"])["config_id"]
    row = {
        "shape": name,
        "candidates": len(ev["candidates"]),
        "chosen_config": sel["config_id"],
        "chosen_rank": sel["rank"],
        "select_p_clean": sel["p_clean"],
        "select_trials": sel["total_trials"],
        "status": sel["status"],
        "chosen_eval": rate[sel["config_id"]],
        "rank1_config": rank1,
        "rank1_eval": rate[rank1],
        "oracle_config": max(rate, key=lambda k: (rate[k], -k)),
        "oracle_eval": max(rate.values()),
        "oracle_split_half": split_oracle,
        "eval_trials": args.eval_trials,
    }
    print(f"[{i + 1}/{len(shapes)}] {name}: chosen {row['chosen_config']} (rank {row['chosen_rank']}) "
          f"{row['chosen_eval']:.2f}, rank-1 {row['rank1_eval']:.2f}, oracle {row['oracle_eval']:.2f}, "
          f"{row['select_trials']} trials", file=sys.stderr)
    return row


def write_results(args, rows, infeasible, t0):
    """per_shape.csv, summary.json and summary.md in args.out; the summary printed."""
    with open(os.path.join(args.out, "per_shape.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()) if rows else ["shape"])
        w.writeheader()
        w.writerows(rows)

    rng = random.Random(1)
    col = lambda k: [r[k] for r in rows]
    stats = {}
    for key in ("chosen_eval", "rank1_eval", "oracle_eval", "oracle_split_half", "select_trials"):
        stats[key] = bootstrap(col(key), random.Random(1))
    # Paired differences on the same resampled shapes.
    n = len(rows)
    diffs = {"chosen_minus_rank1": [r["chosen_eval"] - r["rank1_eval"] for r in rows],
             "oracle_minus_chosen": [r["oracle_eval"] - r["chosen_eval"] for r in rows],
             "split_oracle_minus_chosen": [r["oracle_split_half"] - r["chosen_eval"] for r in rows]}
    for k, v in diffs.items():
        stats[k] = bootstrap(v, random.Random(1))
    del rng
    summary = {
        "shapes": n,
        "infeasible": [s for s, _ in infeasible],
        "variation": {"mu": args.mu, "weight": args.weight, "pos_error_mm": args.pos_error_mm,
                      "yaw_error_deg": args.yaw_error_deg},
        "candidates": args.candidates, "budget": args.budget, "eval_trials": args.eval_trials,
        "stats": {k: {"mean": m, "lo": lo, "hi": hi} for k, (m, lo, hi) in stats.items()},
        "wall_s": time.time() - t0,
    }
    with open(os.path.join(args.out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2)
    fmt = lambda k, pct=True: (f"{100 * stats[k][0]:.1f} % [{100 * stats[k][1]:.1f}, {100 * stats[k][2]:.1f}]" if pct
                               else f"{stats[k][0]:.1f} [{stats[k][1]:.1f}, {stats[k][2]:.1f}]")
    lines = [
        "# gripsim select against the rank-1 grip and the oracle",
        "",
        f"Written by `tools/bench_select.py` over {n} shapes"
        + (f" ({len(infeasible)} without a feasible grip left out: {', '.join(s for s, _ in infeasible)})" if infeasible else "")
        + f", {summary['wall_s'] / 60:.1f} min.",
        f"Variation model: mu {args.mu}, weight {args.weight}, palm error {args.pos_error_mm} mm / {args.yaw_error_deg} deg"
        f" (std dev), every trial perturbed as `simulate --samples`. Candidates {args.candidates}, budget {args.budget};"
        f" the evaluation: {args.eval_trials} fresh trials of every candidate (seed {EVAL_SEED}).",
        "",
        "Mean over shapes, 95 % bootstrap interval over shapes:",
        "",
        "| measure | value |",
        "| --- | --- |",
        f"| clean rate of select's choice | {fmt('chosen_eval')} |",
        f"| clean rate of the rank-1 grip | {fmt('rank1_eval')} |",
        f"| clean rate of the oracle (best of the candidates in the evaluation; biased up) | {fmt('oracle_eval')} |",
        f"| oracle split-half (chosen on half the evaluation, scored on the other) | {fmt('oracle_split_half')} |",
        f"| choice minus rank-1 (paired) | {fmt('chosen_minus_rank1')} |",
        f"| oracle minus choice (paired) | {fmt('oracle_minus_chosen')} |",
        f"| split-half oracle minus choice (paired) | {fmt('split_oracle_minus_chosen')} |",
        f"| trials spent per decision | {fmt('select_trials', False)} |",
        "",
        "Per shape: `per_shape.csv`.",
    ]
    with open(os.path.join(args.out, "summary.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))



def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap.add_argument("--gripsim", default=os.path.join(root, "build", "gripsim"))
    ap.add_argument("--out", default=os.path.join(root, "results", "select"))
    ap.add_argument("--shapes", nargs="*", help="built-in names or files (default: built-ins and MPEG-7)")
    ap.add_argument("--candidates", type=int, default=10)
    ap.add_argument("--budget", type=int, default=100)
    ap.add_argument("--eval-trials", type=int, default=24)
    ap.add_argument("--jobs", type=int, default=0)
    ap.add_argument("--mu", default="0.3:0.8")
    ap.add_argument("--weight", default="1")
    ap.add_argument("--pos-error-mm", default="1")
    ap.add_argument("--yaw-error-deg", default="2")
    args = ap.parse_args()
    if args.eval_trials < 24:
        sys.exit("bench_select.py: --eval-trials must be at least 24")
    shapes = args.shapes or builtin_shapes(args.gripsim) + mpeg7_shapes(root)
    os.makedirs(args.out, exist_ok=True)

    rows, infeasible = [], []
    t0 = time.time()
    for i, shape in enumerate(shapes):
        row = shape_row(args, i, shapes, shape, infeasible)
        if row is not None:
            rows.append(row)
    write_results(args, rows, infeasible, t0)


if __name__ == "__main__":
    main()
