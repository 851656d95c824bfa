#!/usr/bin/env python3
"""The box-size figure from study.boxsize's CSV: nothing is run.

    plots/boxsize.py results/boxsize.csv [--registry results/registry.tsv] -o plots/boxsize.png

One panel per particle count: time per step against the box side s (units of the rung's search radius),
relative to s = 1, one line per rung; below 1 a larger box is faster.
"""
import argparse

import requires

requires.modules("numpy", "matplotlib")
import matplotlib.pyplot as plt  # noqa: E402

import style  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv")
    ap.add_argument("--registry")
    ap.add_argument("-o", "--output", default="plots/boxsize.png")
    args = ap.parse_args()
    rows = style.read_csv(args.csv, required=("rung", "n", "box_scale", "ms_per_step", "over_scale_1", "provenance"))
    for r in rows:
        r["n"], r["box_scale"], r["over_scale_1"] = int(r["n"]), float(r["box_scale"]), float(r["over_scale_1"])
    sizes = sorted({r["n"] for r in rows})
    rungs = style.Rungs(args.registry, near=args.csv, seen=[r["rung"] for r in rows])
    idents = rungs.sort(r["rung"] for r in rows)
    fig, axes = plt.subplots(1, len(sizes), figsize=(4.6 * len(sizes), 3.8), sharey=True, squeeze=False)
    for ax, n in zip(axes[0], sizes):
        for ident in idents:
            pts = sorted((r["box_scale"], r["over_scale_1"]) for r in rows if r["rung"] == ident and r["n"] == n)
            if pts:
                rungs.plot(ax, ident, [p[0] for p in pts], [p[1] for p in pts])
        ax.axhline(1, color="0.6", lw=0.8)
        ax.set_title(f"n = {n:,}", fontsize=10)
        ax.set_xlabel("box side s (x search radius)")
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("time per step / time at s = 1")
    style.legend(axes[0][-1], rungs, idents, lines=None)
    fig.suptitle("Box size (report section IX): " + rows[0]["provenance"].split(", commit")[0], fontsize=8)
    style.save(fig, args.output)


if __name__ == "__main__":
    main()
