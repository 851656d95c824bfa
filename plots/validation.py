#!/usr/bin/env python3
"""The validation figures from a results folder (study.validation --results): nothing is run.

    plots/validation.py results --to plots
    plots/validation.py results/validation_simdpar --to plots/validation_simdpar

validation_dam_mm.png: the dam-mm surge front Z = x_max / a against T = t sqrt(2 g / a), the ensemble mean
per h with its min-max band (validation_dam_mm_front.csv), against Martin & Moyce (1952) and Koshizuka &
Oka (1996). validation_still.png: the still tank's kinetic energy against t (validation_still_series.csv)
and every particle's pressure at the end against rho0 g (H - y) (validation_still_particles.csv), with the
layer means (validation_still.csv). A folder from before those series files were written has only the
tables' CSVs: the figures then show the tabulated points and layer means, and say so.
"""
import argparse
import os
from collections import defaultdict

import requires

requires.modules("numpy", "matplotlib")
import matplotlib.pyplot as plt  # noqa: E402

import style  # noqa: E402

from study.experiments import KOSHIZUKA_OKA, MARTIN_MOYCE  # noqa: E402

RHO0_G = 1000.0 * 9.8


def by_h(rows, *columns):
    """h -> list of tuples of the columns (as floats), in file order."""
    out = defaultdict(list)
    for r in rows:
        out[float(r["h"])].append(tuple(float(r[c]) for c in columns))
    return out


def optional(folder, name):
    path = os.path.join(folder, name)
    return style.read_csv(path) if os.path.exists(path) else None


def dam_mm(folder, out):
    table = style.read_csv(os.path.join(folder, "validation_dam_mm.csv"), required=("h", "T", "Z_simulated_mean"))
    front = optional(folder, "validation_dam_mm_front.csv")
    fig, ax = plt.subplots(figsize=(7, 5))
    if front:
        for h, pts in sorted(by_h(front, "T", "Z_mean", "Z_min", "Z_max").items(), reverse=True):
            T, Z, lo, hi = zip(*pts)
            line, = ax.plot(T, Z, "-", label=f"SPH, h = {h:g} (ensemble mean, band: min-max)")
            ax.fill_between(T, lo, hi, color=line.get_color(), alpha=0.2, lw=0)
        note = ""
    else:
        for h, pts in sorted(by_h(table, "T", "Z_simulated_mean").items(), reverse=True):
            ax.plot(*zip(*sorted(set(pts))), "o-", ms=3, label=f"SPH, h = {h:g} (ensemble mean at the tabulated T)")
        note = "\n(this results folder has no front series: the mean at the tabulated T only)"
    ax.plot(*zip(*MARTIN_MOYCE), "ks", mfc="white", label="Martin & Moyce 1952")
    ax.plot(*zip(*KOSHIZUKA_OKA), "k^", label="Koshizuka & Oka 1996")
    ax.axvspan(0.8, 2.6, color="0.92", zorder=0, label="asserted range (+-10%)")
    ax.axhline(4.0, color="0.5", ls=":", lw=1)
    ax.text(0.1, 4.05, "right wall (x = 1)", fontsize=8, color="0.4")
    ax.set_xlim(0, 4.2)
    ax.set_ylim(0.9, 4.4)
    ax.set_xlabel("T = t sqrt(2 g / a)")
    ax.set_ylabel("front Z = x_max / a")
    ax.set_title(f"dam-mm ({table[0].get('rung', '?')}): surge front against experiment (a = 0.25){note}")
    ax.legend(fontsize=8)
    style.save(fig, os.path.join(out, "validation_dam_mm.png"))


def still(folder, out):
    layers = style.read_csv(os.path.join(folder, "validation_still.csv"),
                            required=("h", "y_lo", "y_hi", "p_mean", "slope_over_rho0_g"))
    series = optional(folder, "validation_still_series.csv")
    particles = optional(folder, "validation_still_particles.csv")
    full = bool(series and particles)
    fig, axes = plt.subplots(1, 2 if full else 1, figsize=(12 if full else 6.5, 5), squeeze=False)
    right = axes[0, -1]
    colours = {}
    if full:
        left = axes[0, 0]
        n = {float(r["h"]): r["n"] for r in series}
        for h, pts in sorted(by_h(series, "t", "kinetic_energy").items(), reverse=True):
            line, = left.semilogy(*zip(*pts[1:]), label=f"h = {h:g} (n = {n[h]})")  # frame 0: KE = 0, no log
            colours[h] = line.get_color()
        left.set_xlabel("t (s)")
        left.set_ylabel("kinetic energy (J per m of tank)")
        left.set_title("still: the settling decays")
        left.legend(fontsize=8)
        left.grid(alpha=0.3, which="both")
        for h, pts in sorted(by_h(particles, "y", "p").items(), reverse=True):
            ys, ps = zip(*pts)
            right.plot([p / 1000 for p in ps], ys, ".", ms=1.5, alpha=0.35, color=colours.get(h))
        depth = max(float(r["depth"]) for r in series)
    else:
        depth = max(float(r["y_hi"]) for r in layers)
    slope = {float(r["h"]): float(r["slope_over_rho0_g"]) for r in layers}
    for h, pts in sorted(by_h(layers, "y_lo", "y_hi", "p_mean").items(), reverse=True):
        right.plot([p / 1000 for _, _, p in pts], [(lo + hi) / 2 for lo, hi, _ in pts], "o-", color=colours.get(h),
                   label=f"h = {h:g}: layer means; slope {slope[h]:.2f} rho0 g")
    right.plot([RHO0_G * depth / 1000, 0], [0, depth], "k--", lw=2, label="rho0 g (H - y)")
    right.set_xlabel("pressure k (rho - rho0) (kPa), at the end")
    right.set_ylabel("y (m)")
    right.set_title("still: pressure profile against hydrostatics"
                    + ("" if full else "\n(this results folder has no series: layer means only)"))
    right.legend(fontsize=8)
    style.save(fig, os.path.join(out, "validation_still.png"))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("results", help="folder with validation_dam_mm.csv and validation_still.csv (and the series)")
    ap.add_argument("--to", default="plots", help="folder for the figures (default plots)")
    args = ap.parse_args()
    dam_mm(args.results, args.to)
    still(args.results, args.to)


if __name__ == "__main__":
    main()
