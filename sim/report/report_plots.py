#!/usr/bin/python3
"""Plots of the criterion-versus-success report, drawn with matplotlib.

Usage: /usr/bin/python3 tools/report_plots.py DIR
Reads the CSV tables `gripsim report` wrote into DIR and writes the PNG figures beside them;
the Two engines figures when DIR has the section's tables (a store whose trials both engines ran).
Exits non-zero (the report then says plots are missing) when a table or matplotlib is absent.
"""
import csv
import math
import os
import sys
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

DPI = 110
# One size for the half-width figures and one for the wide ones: the page shows them side by side.
HALF = (6.5, 5)
WIDE = (11, 4)
METADATA = {"Software": None}  # no version stamp: the same tables give the same PNG bytes


def read(dir_, name):
    with open(os.path.join(dir_, name + ".csv"), newline="") as f:
        return list(csv.DictReader(f))


def num(s):
    return float(s) if s not in ("", None) else math.nan


def save(fig, dir_, name):
    fig.tight_layout()
    fig.savefig(os.path.join(dir_, name), dpi=DPI, metadata=METADATA)
    plt.close(fig)


def errors(rows, value, lo, hi):
    """Bar heights and matplotlib's yerr from a table's value and interval columns: no bar and no
    error bar where the value is undefined."""
    v = [num(r[value]) for r in rows]
    below = [a - num(r[lo]) for a, r in zip(v, rows)]
    above = [num(r[hi]) - a for a, r in zip(v, rows)]
    return [0 if math.isnan(a) else a for a in v], [below, above]


def bars_per_predictor(ax, rows, series, ylim, key="predictor"):
    """Bars per predictor (one per (value, lo, hi, label) of series) with their intervals; a
    predictor without a value gets "n/a" instead of a bar that would read as zero."""
    names = [r[key] for r in rows]
    x = range(len(names))
    w = 0.8 / len(series)
    for k, (value, lo, hi, label) in enumerate(series):
        v, err = errors(rows, value, lo, hi)
        ax.bar([i + (k - (len(series) - 1) / 2) * w for i in x], v, w, yerr=err, capsize=2, label=label)
    for i, r in enumerate(rows):
        if all(math.isnan(num(r[column])) for column, *_ in series):
            ax.text(i, max(ylim[0], 0) + 0.02 * (ylim[1] - ylim[0]), "n/a", ha="center", fontsize="small")
    ax.set_xticks(list(x))
    ax.set_xticklabels(names, rotation=45, ha="right")
    ax.set_xlim(-0.6, len(names) - 0.4)
    ax.set_ylim(*ylim)
    ax.legend(loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize="small")


def plot_auc(d):
    rows = read(d, "criteria")
    fig, ax = plt.subplots(figsize=WIDE)
    bars_per_predictor(ax, rows, (("auc_within", "auc_within_lo", "auc_within_hi", "within shapes"),
                                  ("auc_pooled", "auc_pooled_lo", "auc_pooled_hi", "pooled over shapes")),
                       (0, 1), key="criterion")
    ax.axhline(0.5, color="k", lw=1, ls="--")
    ax.set_ylabel("ROC-AUC, clean label (0.5: chance)")
    ax.set_title("Predictors of a clean grip, within shapes first (oriented: up is better)", fontsize="medium")
    save(fig, d, "auc.png")


def plot_forest(d):
    rows = read(d, "shapes")
    both = sorted((r for r in rows if r["outcomes"] == "both"), key=lambda r: num(r["auc_quality"]))
    one = [r for r in rows if r["outcomes"] != "both"]
    overall = {r["criterion"]: num(r["auc_within"]) for r in read(d, "criteria")}
    fig, ax = plt.subplots(figsize=(11, 1.2 + 0.32 * max(1, len(both))))
    for k, (name, label) in enumerate((("quality", "merged quality"), ("epsilon", "epsilon"))):
        y = [i + (0.15 if k else -0.15) for i in range(len(both))]
        v = [num(r[f"auc_{name}"]) for r in both]
        lo = [a - num(r[f"auc_{name}_lo"]) for a, r in zip(v, both)]
        hi = [num(r[f"auc_{name}_hi"]) - a for a, r in zip(v, both)]
        ax.errorbar(v, y, xerr=[lo, hi], fmt="o", ms=4, capsize=2, color=f"C{k}",
                    label=f"{label} (dotted: over all shapes, {overall.get(name, math.nan):.3f})")
        if not math.isnan(overall.get(name, math.nan)):
            ax.axvline(overall[name], color=f"C{k}", lw=1, ls=":")
    ax.axvline(0.5, color="k", lw=1, ls="--")
    ax.set_yticks(range(len(both)))
    ax.set_yticklabels([f"{r['shape']} ({r['n_success']}/{r['n_trials']} clean)" for r in both], fontsize="small")
    ax.set_xlim(0, 1)
    ax.set_ylim(-0.7, max(1, len(both)) - 0.3)
    ax.set_xlabel("AUC over the pairs of the shape's own trials (right is better; 0.5: chance)")
    title = "Per shape: does the predictor rank the shape's holding grips first?"
    if one:
        # Wrapped: a few long shape paths run past the figure's edge on one line.
        title += "\n" + "\n".join(textwrap.wrap("one outcome only, no AUC: " + ", ".join(
            f"{r['shape']} ({r['outcomes']})" for r in one), 95))
    ax.set_title(title, fontsize="medium")
    ax.legend(loc="lower right", fontsize="small")
    save(fig, d, "forest.png")


def plot_resistance(d):
    rows = read(d, "resistance")
    fig, ax = plt.subplots(figsize=WIDE)
    if not rows:
        ax.axis("off")
        ax.text(0.5, 0.5, "No trial has a resisted force or torque\n(the disturbance phase was off or no grip held)",
                ha="center", va="center")
        save(fig, d, "resistance.png")
        return
    # One sign convention on every figure: the lower-is-better predictors' Spearman turned, so up is predictive.
    oriented = []
    for r in rows:
        sign = -1 if r["better"] == "lower" else 1
        o = dict(r)
        for v, lo, hi in (("spearman_force", "force_lo", "force_hi"), ("spearman_torque", "torque_lo", "torque_hi")):
            a, b = sign * num(r[lo]), sign * num(r[hi])
            o[v], o[lo], o[hi] = sign * num(r[v]), min(a, b), max(a, b)
        oriented.append(o)
    bars_per_predictor(ax, oriented, (("spearman_force", "force_lo", "force_hi", "resisted force"),
                                      ("spearman_torque", "torque_lo", "torque_hi", "resisted torque")), (-1, 1))
    ax.axhline(0, color="k", lw=0.5)
    ax.set_ylabel("Spearman, oriented (up: better grips resist more)")
    ax.set_title("In-plane resistance of held grips (oriented: up is better; the CSV holds the raw values)",
                 fontsize="medium")
    save(fig, d, "resistance.png")


def plot_wrench(d):
    rows = read(d, "wrench")
    fig, ax = plt.subplots(figsize=WIDE)
    if not rows:
        ax.axis("off")
        ax.text(0.5, 0.5, "No clean or held trial has a wrench figure", ha="center", va="center")
        save(fig, d, "wrench.png")
        return
    bars_per_predictor(ax, rows, (("force_within", "force_within_lo", "force_within_hi", "wrench force"),
                                  ("torque_within", "torque_within_lo", "torque_within_hi", "wrench torque"),
                                  ("ratio_within", "ratio_within_lo", "ratio_within_hi", "force / (mu grip force)")),
                       (-1, 1))
    ax.axhline(0, color="k", lw=0.5)
    ax.set_ylabel("Spearman within shapes, oriented")
    ax.set_title("The grip's wrench space at the end of the hold, within shapes (oriented: up, better grips are "
                 "stronger)", fontsize="medium")
    save(fig, d, "wrench.png")


def auc_legend(d):
    """Predictor -> "within w, pooled p" from the baselines table."""
    out = {}
    for r in read(d, "baselines"):
        w, p = num(r["auc_within"]), num(r["auc_pooled"])
        out[r["predictor"]] = ("within " + ("n/a" if math.isnan(w) else f"{w:.3f}") + ", pooled " +
                               ("n/a" if math.isnan(p) else f"{p:.3f}"))
    return out


def plot_roc(d):
    rows = read(d, "roc")
    legend = auc_legend(d)
    fig, ax = plt.subplots(figsize=HALF)
    for name in dict.fromkeys(r["predictor"] for r in rows):
        pts = [(num(r["fpr"]), num(r["tpr"])) for r in rows if r["predictor"] == name]
        ax.plot([p[0] for p in pts], [p[1] for p in pts], label=f"{name}: AUC {legend.get(name, '')}")
    ax.plot([0, 1], [0, 1], "k--", lw=1)
    ax.set_xlabel("false positive rate")
    ax.set_ylabel("true positive rate")
    ax.set_title("ROC curves (pooled over shapes)")
    ax.legend(loc="lower right", fontsize="small")
    save(fig, d, "roc.png")


def plot_pr(d):
    # The four main predictors only (every baseline's curves are in pr.csv): eight curves are readable, twelve not.
    rows = [r for r in read(d, "pr") if r["predictor"] in ("quality", "grasp_quality", "epsilon", "learned")]
    fig, ax = plt.subplots(figsize=HALF)
    for k, name in enumerate(dict.fromkeys(r["predictor"] for r in rows)):
        for curve, style in (("pooled", "-"), ("within shapes", "--")):
            pts = [r for r in rows if r["predictor"] == name and r["curve"] == curve]
            if pts:
                ax.step([num(r["recall"]) for r in pts], [num(r["precision"]) for r in pts], where="post",
                        color=f"C{k}", ls=style, lw=1.2,
                        label=f"{name} {curve}: AP {num(pts[0]['average_precision']):.3f}")
    pooled = [r for r in rows if r["curve"] == "pooled" and r["predictor"] == "quality"]
    if pooled:  # at full recall every trial is picked: the precision there is the clean share
        ax.axhline(num(pooled[-1]["precision"]), color="k", lw=1, ls=":", label="clean share (chance)")
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1.02)
    ax.set_xlabel("recall (share of the clean trials picked)")
    ax.set_ylabel("precision (share of the picks that are clean)")
    ax.set_title("Precision-recall (solid: pooled; dashed: within shapes)")
    ax.legend(loc="lower left", fontsize="x-small", ncol=2)
    save(fig, d, "pr.png")


def plot_spearman(d):
    rows = read(d, "configurations")
    shapes = list(dict.fromkeys(r["shape"] for r in rows))
    colour = {s: plt.get_cmap("tab20")(i % 20) for i, s in enumerate(shapes)}
    # The sum's scale differs between shapes: its rank within the shape is what a selector uses.
    rank = {}
    for s in shapes:
        cs = sorted((r for r in rows if r["shape"] == s), key=lambda r: num(r["quality"]))
        for i, r in enumerate(cs):
            rank[(s, r["config_id"])] = i + 1
    fig, axes = plt.subplots(1, 2, figsize=(11, 5), sharey=True)
    for ax, panel in zip(axes, ("rank", "learned")):
        for s in shapes:
            pts = [r for r in rows if r["shape"] == s]
            xs = [rank[(s, r["config_id"])] if panel == "rank" else num(r["learned"]) for r in pts]
            ax.scatter(xs, [num(r["success_rate"]) for r in pts], s=[6 + 2 * num(r["n_trials"]) for r in pts],
                       alpha=0.6, color=colour[s], label=s)
        ax.set_ylim(-0.05, 1.05)
    # Two lines each: with the legend's two columns the panels are narrow and one-line labels overlap.
    axes[0].set_xlabel("quality rank within the shape\n(1: best tried grip by the sum)")
    axes[0].set_ylabel("clean rate of the configuration")
    axes[0].set_title("Plain sum, within each shape")
    ax = axes[1]
    if all(math.isnan(num(r["learned"])) for r in rows):
        ax.text(0.5, 0.5, "no learned fit\n(too few shapes or outcomes)", ha="center", va="center",
                transform=ax.transAxes)
    else:
        ax.plot([0, 1], [0, 1], "k--", lw=1)
    ax.set_xlim(-0.02, 1.02)
    ax.set_xlabel("learned probability\n(nested leave-one-shape-out; right is better)")
    ax.set_title("Learned weights")
    ncol = 1 if len(shapes) <= 16 else 2
    axes[1].legend(loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize="x-small", ncol=ncol, markerscale=0.6)
    fig.suptitle("Configurations: predictor against clean rate, coloured by shape (marker area: trials)")
    save(fig, d, "spearman.png")


def plot_selection(d):
    rows = read(d, "selection_summary")
    names = [r["predictor"] for r in rows]
    x = range(len(names))
    k = rows[0]["k"] if rows else "k"
    series = (("random_rate", "random_lo", "random_hi", "random tried grip"),
              ("top1_rate", "top1_lo", "top1_hi", "top-1"),
              ("topk_rate", "topk_lo", "topk_hi", f"top-{k}"))
    w = 0.8 / len(series)
    fig, ax = plt.subplots(figsize=HALF)
    for j, (value, lo, hi, label) in enumerate(series):
        v, err = errors(rows, value, lo, hi)
        ax.bar([i + (j - 1) * w for i in x], v, w, yerr=err, capsize=2, label=label)
    oracle = [num(r["oracle_top1"]) for r in rows]
    ax.scatter(list(x), oracle, marker="_", s=400, color="k", zorder=3, label="best tried grip (oracle)")
    ax.set_xticks(list(x))
    ax.set_xticklabels(names, rotation=30, ha="right")
    ax.set_ylim(0, 1.25)  # room for the legend above the bars
    ax.set_yticks([0, 0.2, 0.4, 0.6, 0.8, 1.0])
    ax.set_ylabel("clean rate (mean over shapes; up is better)")
    ax.set_title("Selecting grips by each predictor")
    ax.legend(fontsize="small", loc="upper center", ncol=2, framealpha=0.9)
    save(fig, d, "selection.png")


def plot_reliability(d):
    rows = [r for r in read(d, "reliability") if num(r["n_trials"]) > 0]
    fig, ax = plt.subplots(figsize=HALF)
    ax.plot([0, 1], [0, 1], "k--", lw=1, label="perfect calibration")
    for name in dict.fromkeys(r["model"] for r in rows):
        pts = [r for r in rows if r["model"] == name]
        x = [num(r["mean_predicted"]) for r in pts]
        y = [num(r["observed_rate"]) for r in pts]
        # Horizontal bars: the bin's range of prediction.
        ax.errorbar(x, y, xerr=[[a - num(r["p_lo"]) for a, r in zip(x, pts)], [num(r["p_hi"]) - a for a, r in zip(x, pts)]],
                    fmt="o-", capsize=2, label=name)
        for xi, yi, r in zip(x, y, pts):
            ax.annotate(r["n_trials"], (xi, yi), textcoords="offset points", xytext=(4, -10), fontsize="x-small")
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    ax.set_xlabel("predicted probability of a clean grip")
    ax.set_ylabel("observed clean rate")
    ax.set_title("Reliability (equal-count bins; labels: trials)")
    ax.legend(fontsize="small", loc="upper left")
    save(fig, d, "reliability.png")


def plot_conditions(d):
    rows = read(d, "conditions")
    conds = list(dict.fromkeys(r["condition"] for r in rows))
    fig, axes = plt.subplots(1, max(1, len(conds)), figsize=WIDE, squeeze=False)
    for ax, c in zip(axes[0], conds):
        quartiles = sorted({int(r["quality_quartile"]) for r in rows if r["condition"] == c})
        for j, q in enumerate(quartiles):
            pts = [r for r in rows if r["condition"] == c and int(r["quality_quartile"]) == q]
            xs = [(num(r["value_lo"]) + num(r["value_hi"])) / 2 for r in pts]
            span = (max(xs) - min(xs)) if len(xs) > 1 else 1
            xs = [x + (j - 1.5) * 0.015 * span for x in xs]  # side by side, not on top of each other
            v, err = errors(pts, "success_rate", "rate_lo", "rate_hi")
            ax.errorbar(xs, v, yerr=err, fmt="o-", ms=3, capsize=2, label=f"quartile {q}")
        ax.set_xlabel(c)
        ax.set_ylim(0, 1.05)
        ax.set_ylabel("clean rate (up is better)")
    axes[0][-1].legend(fontsize="x-small", title="quality rank within shape\n(1 = best quarter)",
                       title_fontsize="x-small", loc="upper left", bbox_to_anchor=(1.0, 1.0))
    fig.suptitle("Clean rate under the conditions, per within-shape quality quartile (95% intervals over shapes)")
    save(fig, d, "conditions.png")


def plot_weights(d):
    rows = [r for r in read(d, "learned_weights") if r["criterion"] != "intercept"]
    names = [r["criterion"] for r in rows]
    per_sd = [num(r["weight_per_sd"]) for r in rows]
    fig, ax = plt.subplots(figsize=HALF)
    # Per standard deviation of the transformed criterion: comparable between criteria.
    ax.bar(names, per_sd, color=["C3" if v < 0 else "C0" for v in per_sd])
    ax.set_xlabel("criterion (transform: " + ", ".join(dict.fromkeys(r["transform"] for r in rows)) + ")")
    ax.axhline(0, color="k", lw=0.5)
    ax.set_ylabel("weight per sd of the transformed criterion")
    ax.set_title("Learned weights (positive: lower value, more clean grips; red: warning)", fontsize="medium")
    save(fig, d, "learned_weights.png")


def plot_measures(d):
    rows = [r for r in read(d, "measures") if r["trials"] == "all"]
    crit = list(dict.fromkeys(r["criterion"] for r in rows))
    meas = list(dict.fromkeys(r["measure"] for r in rows))
    grid = [[math.nan] * len(meas) for _ in crit]
    for r in rows:
        grid[crit.index(r["criterion"])][meas.index(r["measure"])] = num(r["spearman"])
    fig, ax = plt.subplots(figsize=HALF)
    im = ax.imshow(grid, cmap="RdBu_r", vmin=-1, vmax=1, aspect="auto")
    ax.set_xticks(range(len(meas)))
    ax.set_xticklabels(meas, rotation=30, ha="right", fontsize="small")
    ax.set_yticks(range(len(crit)))
    ax.set_yticklabels(crit)
    for i in range(len(crit)):
        for j in range(len(meas)):
            if not math.isnan(grid[i][j]):
                ax.text(j, i, f"{grid[i][j]:.2f}", ha="center", va="center", fontsize="x-small")
    fig.colorbar(im, ax=ax, label="Spearman (all used trials)")
    ax.set_title("Criteria against the measures of thesis 7.3.1")
    save(fig, d, "measures.png")


def engine_names(d):
    """The two engines, from the outcome_<engine> columns of engines_pairs, in order."""
    with open(os.path.join(d, "engines_pairs.csv"), newline="") as f:
        return [c[len("outcome_"):] for c in next(csv.reader(f)) if c.startswith("outcome_")]


def plot_engines_auc(d):
    rows = [r for r in read(d, "engines_auc") if r["label"] == "clean"]
    a, b = engine_names(d)
    fig, ax = plt.subplots(figsize=WIDE)
    if not rows:
        ax.axis("off")
        ax.text(0.5, 0.5, "No trial succeeded or failed under one of the engines", ha="center", va="center")
        save(fig, d, "engines_auc.png")
        return
    bars_per_predictor(ax, rows, ((f"auc_{a}", f"{a}_lo", f"{a}_hi", a), (f"auc_{b}", f"{b}_lo", f"{b}_hi", b)), (0, 1))
    ax.axhline(0.5, color="k", lw=1, ls="--")
    ax.set_ylabel("ROC-AUC, clean label (0.5: chance)")
    ax.set_title(f"Predictors against each engine's label of the same trials ({a}, {b})", fontsize="medium")
    save(fig, d, "engines_auc.png")


def plot_engines_bland_altman(d):
    pairs = read(d, "engines_pairs")
    limits = {r["measure"]: r for r in read(d, "engines_bland_altman") if r["pairs"] == "both held or clean"}
    a, b = engine_names(d)
    held = [r for r in pairs if r[f"outcome_{a}"] in ("clean", "held") and r[f"outcome_{b}"] in ("clean", "held")]
    fig, axes = plt.subplots(1, 2, figsize=WIDE)
    for ax, (measure, label) in zip(axes, (("rotation_out_of_plane_deg", "tilt (deg)"),
                                           ("in_hand_shift_mm", "in-hand shift (mm)"))):
        xy = [(num(r[f"{measure}_{a}"]), num(r[f"{measure}_{b}"])) for r in held]
        xy = [(x, y) for x, y in xy if not (math.isnan(x) or math.isnan(y))]
        ax.scatter([(x + y) / 2 for x, y in xy], [y - x for x, y in xy], s=8, alpha=0.4)
        lim = limits.get(measure)
        for column, style in (("bias", "-"), ("loa_lo", "--"), ("loa_hi", "--")):
            if lim and not math.isnan(num(lim[column])):
                ax.axhline(num(lim[column]), color="C3", lw=1, ls=style)
        ax.axhline(0, color="k", lw=0.5)
        ax.set_xlabel(f"mean of the two engines' {label}")
        ax.set_ylabel(f"{b} - {a}, {label}")
        ax.set_title(f"{label}: {len(xy)} pairs both held")
    fig.suptitle("Bland-Altman: bias (solid) and 95% limits of agreement (dashed)")
    save(fig, d, "engines_bland_altman.png")


def plot_engines_wrench(d):
    pairs = read(d, "engines_pairs")
    a, b = engine_names(d)
    limits = {r["measure"]: r for r in read(d, "engines_wrench")}.get("wrench_force_n")
    held = [r for r in pairs if r[f"outcome_{a}"] in ("clean", "held") and r[f"outcome_{b}"] in ("clean", "held")]
    xy = [(num(r[f"wrench_force_n_{a}"]), num(r[f"wrench_force_n_{b}"])) for r in held]
    xy = [(x, y) for x, y in xy if x > 0 and y > 0]  # NaN compares false
    fig, (left, right) = plt.subplots(1, 2, figsize=WIDE)
    if not xy:
        for ax in (left, right):
            ax.axis("off")
        left.text(0.5, 0.5, "No pair both engines held has two wrench figures", ha="center", va="center")
        save(fig, d, "engines_wrench.png")
        return
    # Bland-Altman on the ratio (log axes): a few wedged grips of hundreds of newtons in one engine
    # would flatten a plot of differences.
    left.scatter([math.sqrt(x * y) for x, y in xy], [y / x for x, y in xy], s=8, alpha=0.4)
    left.set_xscale("log")
    left.set_yscale("log")
    left.axhline(1, color="k", lw=0.5)
    left.axhspan(0.8, 1.25, color="0.85", zorder=0, label="within 20%")
    text = []
    if limits:
        for column, style, label in (("median_ratio", "-", "median ratio"), ("ratio_loa_lo", "--", "limits of agreement"),
                                     ("ratio_loa_hi", "--", None)):
            if num(limits[column]) > 0:
                left.axhline(num(limits[column]), color="C3", lw=1, ls=style, label=label)
        text.append(f"median ratio {b}/{a} {num(limits['median_ratio']):.3f} "
                    f"[{num(limits['ratio_lo']):.3f}, {num(limits['ratio_hi']):.3f}]")
        text.append(f"ratio limits of agreement {num(limits['ratio_loa_lo']):.2f} to {num(limits['ratio_loa_hi']):.2f}")
        text.append(f"{100 * num(limits['within_20pct']):.0f}% of pairs within 20%")
        text.append(f"differences: bias {num(limits['bias']):+.1f} N, limits {num(limits['loa_lo']):+.0f} to "
                    f"{num(limits['loa_hi']):+.0f} N")
    left.set_xlabel("geometric mean of the two engines' wrench force (N)")
    left.set_ylabel(f"{b} / {a}, wrench force")
    left.set_title(f"wrench_force_n: {len(xy)} pairs both held", fontsize="medium")
    left.text(0.02, 0.98, "\n".join(text), transform=left.transAxes, va="top", fontsize="small",
              bbox={"facecolor": "white", "alpha": 0.85, "edgecolor": "none"})
    left.legend(loc="lower right", fontsize="small")
    lo = min(min(x, y) for x, y in xy) / 1.2
    hi = max(max(x, y) for x, y in xy) * 1.2
    right.scatter([x for x, _ in xy], [y for _, y in xy], s=8, alpha=0.4)
    right.plot([lo, hi], [lo, hi], color="k", lw=1, label="equal")
    right.plot([lo, hi], [1.25 * lo, 1.25 * hi], color="k", lw=0.7, ls=":", label="x 1.25 and / 1.25")
    right.plot([lo, hi], [lo / 1.25, hi / 1.25], color="k", lw=0.7, ls=":")
    right.set_xscale("log")
    right.set_yscale("log")
    right.set_xlim(lo, hi)
    right.set_ylim(lo, hi)
    right.set_xlabel(f"{a} wrench force (N)")
    right.set_ylabel(f"{b} wrench force (N)")
    right.set_title("the same trials, one engine against the other", fontsize="medium")
    right.legend(loc="lower right", fontsize="small")
    fig.suptitle("Two engines: the grip's wrench space (weakest in-plane force at the end of the hold)")
    save(fig, d, "engines_wrench.png")


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: report_plots.py DIR")
    d = sys.argv[1]
    plots = [plot_auc, plot_forest, plot_resistance, plot_wrench, plot_roc, plot_pr, plot_spearman, plot_selection,
             plot_reliability, plot_conditions, plot_weights, plot_measures]
    if os.path.exists(os.path.join(d, "engines_pairs.csv")):  # the writer removes a stale one
        plots += [plot_engines_auc, plot_engines_bland_altman, plot_engines_wrench]
    for plot in plots:
        plot(d)


if __name__ == "__main__":
    main()
