#!/usr/bin/env python3
"""Cachegrind's miss rates per rung from a summary (study.cachegrind): nothing is run.

    plots/cachegrind.py results/cachegrind/summary.csv [--registry results/registry.tsv] -o plots/cachegrind.png

The latest row per rung and size, in ladder order, each rung in its own colour: left, the D1 miss rate
(% of data references); right, D1 and LL misses per particle-step (LL hatched, on the same bars; log scale).
"""
import os

import requires

requires.modules("numpy", "matplotlib")
import matplotlib.pyplot as plt  # noqa: E402

import style  # noqa: E402


def main():
    args = style.arguments(__doc__, "summary", "plots/cachegrind.png")
    latest = {}
    for row in style.read_csv(args.summary, required=("rung", "n", "d1_miss_rate", "d1_misses_per_particle_step",
                                                      "ll_misses_per_particle_step")):
        latest[(row["rung"], row["n"])] = row  # later rows replace earlier ones
    # the registry beside the results folder that holds cachegrind/summary.csv
    rungs = style.Rungs(args.registry, near=os.path.dirname(os.path.abspath(args.summary)), seen=[r for r, _ in latest])
    rows = sorted(latest.values(), key=lambda r: (rungs.order.get(r["rung"], 99), int(r["n"])))
    labels = [f"{rungs.name(r['rung'])}\nn={r['n']}" for r in rows]
    colours = [rungs.colour(r["rung"]) for r in rows]
    x = range(len(rows))
    fig, axes = plt.subplots(1, 2, figsize=(max(9, 0.75 * len(rows) + 3), 4.4))
    axes[0].bar(x, [100 * float(r["d1_miss_rate"]) for r in rows], color=colours)
    axes[0].set_ylabel("D1 miss rate (% of data references)")
    axes[1].bar(x, [float(r["d1_misses_per_particle_step"]) for r in rows], color=colours)
    axes[1].bar(x, [float(r["ll_misses_per_particle_step"]) for r in rows], color="none", edgecolor="black",
                hatch="///")
    axes[1].set_ylabel("misses per particle-step")
    if any(float(r["d1_misses_per_particle_step"]) > 0 for r in rows):
        axes[1].set_yscale("log")
    axes[1].legend(handles=[plt.Rectangle((0, 0), 1, 1, color="0.6", label="D1 (the rung's colour)"),
                            plt.Rectangle((0, 0), 1, 1, fc="none", ec="black", hatch="///", label="LL (hatched; 0 not drawn)")])
    for ax in axes:
        ax.set_xticks(list(x))
        ax.set_xticklabels(labels, fontsize=7, rotation=90)
        ax.grid(True, axis="y", alpha=0.3)
        ax.grid(False, axis="x")
    fig.suptitle("Cachegrind, the report's Table I caches (D1 32 KB 8-way, LL 4 MB 16-way), one thread", fontsize=10)
    style.save(fig, args.output)


if __name__ == "__main__":
    main()
