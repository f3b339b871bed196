#!/usr/bin/python3
"""Closing the loop, last step of `make loop` (tools/loop.sh): top-1 and top-3 clean
success on held-out shapes of the plain sum's ranking against the learned weights' ranking.

Usage: tools/loop_compare.py SUM.csv LEARNED.csv WEIGHTS.json OUT_DIR
SUM.csv, LEARNED.csv: `gripsim export` of the two test campaigns (the same shapes and
conditions, ranked by the sum and by the learned weights; `rank` is each campaign's own rank,
`success` the clean label). Writes OUT_DIR/selection.csv (per shape) and OUT_DIR/summary.md,
and prints the summary. Intervals: 95% percentile bootstrap over shapes (2000 replicates,
seed 1), the same draws for both rankings and their paired difference.
"""
import csv
import json
import os
import random
import sys

REPLICATES = 2000
SEED = 1
TOP_K = 3


def per_shape(path):
    """{shape: (top-1 clean rate, top-3 clean rate, trials)} of one exported campaign."""
    trials = list(csv.DictReader(open(path, newline="")))
    engines = sorted({r.get("engine", "bullet") for r in trials})  # no column: before engines, Bullet
    if len(engines) > 1:  # the rates would pool the engines
        sys.exit(f"loop_compare.py: {path} holds trials of several engines ({', '.join(engines)}); compare one engine's trials")
    by_config = {}
    for r in trials:
        if r["status"] not in ("success", "failure"):  # unstable and errors: neither
            continue
        c = by_config.setdefault((r["shape"], int(r["rank"])), [0, 0])
        c[0] += int(r["success"])
        c[1] += 1
    shapes = {}
    for (shape, rank), (ok, n) in by_config.items():
        shapes.setdefault(shape, {})[rank] = ok / n
    out = {}
    for shape, rates in shapes.items():
        ranks = sorted(rates)
        top = [rates[k] for k in ranks[:TOP_K]]
        out[shape] = (rates[ranks[0]], sum(top) / len(top), sum(by_config[(shape, k)][1] for k in ranks))
    return out


def interval(values):
    v = sorted(values)
    at = lambda q: v[min(len(v) - 1, int(q * (len(v) - 1) + 0.5))]
    return at(0.025), at(0.975)


def main():
    if len(sys.argv) != 5:
        sys.exit("usage: loop_compare.py SUM.csv LEARNED.csv WEIGHTS.json OUT_DIR")
    sum_csv, learned_csv, weights_json, out = sys.argv[1:]
    s, l = per_shape(sum_csv), per_shape(learned_csv)
    if sorted(s) != sorted(l):
        sys.exit("loop_compare.py: the two campaigns have different shapes")
    shapes = sorted(s)
    weights = json.load(open(weights_json))
    rng = random.Random(SEED)
    draws = [[rng.randrange(len(shapes)) for _ in shapes] for _ in range(REPLICATES)]
    mean = lambda xs: sum(xs) / len(xs)

    def figure(rate_of):
        point = mean([rate_of(sh) for sh in shapes])
        lo, hi = interval([mean([rate_of(shapes[i]) for i in d]) for d in draws])
        return point, lo, hi

    rows = {}
    for k, name in ((0, "top1"), (1, "top3")):
        rows[name] = {"sum": figure(lambda sh: s[sh][k]), "learned": figure(lambda sh: l[sh][k]),
                      "learned - sum": figure(lambda sh: l[sh][k] - s[sh][k])}

    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "selection.csv"), "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["shape", "sum_top1", "sum_top3", "sum_trials", "learned_top1", "learned_top3", "learned_trials"])
        for sh in shapes:
            w.writerow([sh, f"{s[sh][0]:.6g}", f"{s[sh][1]:.6g}", s[sh][2], f"{l[sh][0]:.6g}", f"{l[sh][1]:.6g}", l[sh][2]])
    fmt = lambda p: f"{p[0]:.3f} [{p[1]:.3f}, {p[2]:.3f}]"
    val = weights.get("validation", {})
    nested = val.get("nested_loso_auc")
    lines = [
        "# Closing the loop: the sum against learned weights on held-out shapes",
        "",
        f"Weights learned by `gripsim report` from campaign '{weights['campaign']}' "
        f"(scenes/campaigns/loop_learn.yaml; nested leave-one-shape-out AUC "
        f"{nested if nested is None else f'{nested:.3f}'} against the sum's {val.get('sum_auc', float('nan')):.3f} there), "
        f"then the {len(shapes)} held-out shapes ({', '.join(shapes)}) ranked by the plain sum "
        "(loop_test_sum.yaml) and by the learned weights (loop_test_learned.yaml), the best "
        f"{TOP_K} configurations of each run under the same conditions and seeds.",
        "",
        "Clean success rate of the best configuration (top-1) and mean of the best three (top-3), "
        f"mean over shapes; 95% percentile bootstrap intervals over shapes ({REPLICATES} replicates, "
        f"seed {SEED}; the same draws for both rankings, so the difference is paired).",
        "",
        "| selection | sum | learned | learned - sum |",
        "| --- | --- | --- | --- |",
    ]
    for name in ("top1", "top3"):
        r = rows[name]
        lines.append(f"| {name} | {fmt(r['sum'])} | {fmt(r['learned'])} | {fmt(r['learned - sum'])} |")
    lines += ["", "Per shape (clean rate; trials of the ranked configurations):", "",
              "| shape | sum top1 | sum top3 | learned top1 | learned top3 |", "| --- | --- | --- | --- | --- |"]
    for sh in shapes:
        lines.append(f"| {sh} | {s[sh][0]:.3f} | {s[sh][1]:.3f} | {l[sh][0]:.3f} | {l[sh][1]:.3f} |")
    lines += ["", f"With {len(shapes)} shapes the intervals are wide: read the difference's interval, not the point.", ""]
    text = "\n".join(lines)
    open(os.path.join(out, "summary.md"), "w").write(text)
    print(text)


if __name__ == "__main__":
    main()
