#!/usr/bin/env python3
"""Evict's time per step against its re-grid period K, one line per box margin M, beside NoState (study.evict's
CSV): nothing is run.

    plots/evict.py results/evict.csv -o plots/evict.png

One panel per size; NoState (timed in each run beside Evict) is the grey band of its medians across the runs.
Points not run (Evict already too slow at a smaller K) are absent. Log scale on both axes.
"""
import requires

requires.modules("numpy", "matplotlib")
import matplotlib.pyplot as plt  # noqa: E402

import style  # noqa: E402


def main():
    args = style.arguments(__doc__, "csv", "plots/evict.png")
    rows = [r for r in style.read_csv(args.csv, required=("h", "margin", "every", "evict_ms_per_step",
                                                           "nostate_ms_per_step", "skipped"))
            if not r["skipped"]]
    if not rows:
        style.fail(f"{args.csv}: every point was skipped")
    sizes = sorted({float(r["h"]) for r in rows}, reverse=True)
    fig, axes = plt.subplots(1, len(sizes), figsize=(5 * len(sizes), 4), squeeze=False)
    for ax, h in zip(axes[0], sizes):
        at = [r for r in rows if float(r["h"]) == h]
        base = [float(r["nostate_ms_per_step"]) for r in at]
        ax.axhspan(min(base), max(base), color="0.8", label="NoState (its medians across the runs)")
        for i, m in enumerate(sorted({float(r["margin"]) for r in at})):
            line = sorted((int(r["every"]), float(r["evict_ms_per_step"])) for r in at if float(r["margin"]) == m)
            ax.plot([k for k, _ in line], [t for _, t in line], marker=style.MARKERS[i], label=f"Evict, M = {m:g} h")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("re-grid period K (steps)")
        ax.set_ylabel("ms per step")
        ax.set_title(f"dam, h = {h:g}, n = {int(float(at[0]['n'])):,}")
        ax.legend()
    fig.suptitle("The eviction queue against re-gridding every step (one thread)", fontsize=10)
    style.save(fig, args.output)


if __name__ == "__main__":
    main()
