#!/usr/bin/env python3
"""The seeded stability study's figure from its CSV (study.stability --seeds --csv): nothing is run.

    plots/stability_seeds.py results/stability_seeds.csv [--registry results/registry.tsv] -o plots/stability_seeds.png

One column per scene: the fraction of the perturbed seeds (seed >= 1) that failed the state check against
c0 dt / h, one line per rung, with the one-half level the table's boundary is read at; the whole grid above,
the boundary below, where the rungs' half-fail values are marked. Above the last value a
rung tried every run had failed twice in a row (the study stops there), so its line is carried on at 1 to the
panel's edge, dotted, rather than ending where the others go on. The unperturbed run (seed 0) is not in the
fraction: its failures are the crosses in the strip under 0, so that the one-trial reading can be seen against the
distribution it is one draw from (or not: the unperturbed lattice is symmetric, the perturbed ones are not).
"""
from collections import defaultdict

import requires

requires.modules("numpy", "matplotlib")
import matplotlib.pyplot as plt  # noqa: E402

import style  # noqa: E402
from study import stability  # noqa: E402  (the table's reading of the half-fail value)


def panel(ax, scene, idents, rungs, failed, tried, plain_fail, top, halves=None):
    """One scene's failing fractions, one line per rung; the unperturbed failures as crosses in a strip below 0,
    one row per rung; halves {rung: the half-fail value}, when given, marked on the one-half line."""
    for i, rung in enumerate(idents):
        xs = sorted(c for s, r, c in tried if s == scene and r == rung)
        if not xs:
            continue
        ys = [failed[(scene, rung, c)] / tried[(scene, rung, c)] for c in xs]
        line, = rungs.plot(ax, rung, xs, ys, ms=3.5, linewidth=1.2)
        if xs[-1] < top:
            ax.plot([xs[-1], top], [1, 1], color=line.get_color(), linestyle=":", linewidth=1)
        fails = plain_fail.get((scene, rung), [])
        ax.plot(fails, [-0.05 - 0.018 * i] * len(fails), "x", color=line.get_color(), ms=4, mew=1)
        if halves and rung in halves:
            ax.plot([halves[rung]], [0.5], "|", color=line.get_color(), ms=14, mew=2)
    ax.axhline(0.5, color="grey", linestyle="--", linewidth=1)
    ax.axhline(-0.025, color="0.6", linewidth=0.6)
    ax.set_ylim(-0.06 - 0.018 * len(idents), 1.04)
    ax.set_yticks([0, 0.25, 0.5, 0.75, 1])
    ax.set_xlabel("c0 dt / h")


def main():
    args = style.arguments(__doc__, "csv", "plots/stability_seeds.png")
    rows = style.read_csv(args.csv, required=("scene", "rung", "h", "courant", "seed", "perturb", "outcome", "commit"))
    failed, tried, plain_fail = defaultdict(int), defaultdict(int), defaultdict(list)
    for r in rows:
        key = (r["scene"], r["rung"], float(r["courant"]))
        if int(r["seed"]) == 0:
            if r["outcome"] != "stable":
                plain_fail[key[:2]].append(key[2])
            continue
        tried[key] += 1
        failed[key] += r["outcome"] != "stable"
    # the half-fail values as the table reads them (the study's own reading, not a second one here)
    halves = {(scene, rung): m["half"][1] for (_, scene, rung), at in stability.seeded_trials(rows).items()
              if not (m := stability.seeded_summary(at))["half"][0]}
    scenes = list(dict.fromkeys(r["scene"] for r in rows))
    rungs = style.Rungs(args.registry, near=args.csv, seen=[r["rung"] for r in rows])
    idents = rungs.sort(r["rung"] for r in rows)
    top = max(c for _, _, c in tried)
    low = min(c for _, _, c in tried)
    # the second row zooms in on the boundary: from a little below the lowest half-fail value to the grid's end
    near = min(halves.values(), default=low) - 0.1
    fig, axes = plt.subplots(2, len(scenes), figsize=(4.6 * len(scenes), 8.2), sharey=True, squeeze=False)
    for col, scene in enumerate(scenes):
        whole, zoom = axes[0][col], axes[1][col]
        panel(whole, scene, idents, rungs, failed, tried, plain_fail, top)
        whole.set_xlim(low - 0.01, top + 0.01)
        whole.axvspan(max(near, low), top + 0.01, color="0.92", zorder=0)
        whole.set_title(f"{scene}, h = {rows[0]['h']}: the whole grid (shaded: zoomed below)")
        panel(zoom, scene, idents, rungs, failed, tried, plain_fail, top,
              {rung: v for (s, rung), v in halves.items() if s == scene})
        zoom.set_xlim(max(near, low) - 0.005, top + 0.005)
        zoom.set_title(f"{scene}: near the boundary (|: where half fail)")
    seeds = max(int(r["seed"]) for r in rows)
    for row in axes:
        row[0].set_ylabel(f"fraction of {seeds} perturbed seeds that failed")
    style.legend(axes[0][-1], rungs, idents, **style.outside())
    perturb = max(float(r["perturb"]) for r in rows)
    fig.suptitle(f"Stability as a distribution: each cell {seeds} runs, initial coordinates moved by +-{perturb:g} "
                 f"lattice spacings; x below 0: the unperturbed run failed (commit {rows[0]['commit']})", fontsize=10)
    style.save(fig, args.output)


if __name__ == "__main__":
    main()
