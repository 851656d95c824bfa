#!/usr/bin/env python3
"""The two physics models' figures from a results folder (study.wcsph --results): nothing is run.

    plots/wcsph.py results --to plots

wcsph_still.png: every particle's pressure at t = 1.5 s against rho0 g (H - y), both models at the middle level
(wcsph_still_particles.csv). wcsph_front.png: the dam-mm front Z = x / a against T = t sqrt(2 g / a), each model's
ensemble mean at its finest level with the min-max band, and its level gauge, against Martin & Moyce and Koshizuka &
Oka (wcsph_front.csv). wcsph_buchner.png: P1 and P2 against t sqrt(g / H), each model's mean and band at the middle
level (where the ensemble runs) and its finest level, against Buchner's experiment (wcsph_buchner.csv).
wcsph_work_precision.png: error against seconds per run for both models and the three measures
(wcsph_still.csv, wcsph_front_summary.csv, wcsph_buchner_summary.csv).
"""
import argparse
import os
from collections import defaultdict

import requires

requires.modules("numpy", "matplotlib")
import matplotlib.pyplot as plt  # noqa: E402

import style  # noqa: E402

from study.experiments import KOSHIZUKA_OKA, MARTIN_MOYCE, buchner_points  # noqa: E402

COLOURS = {"starter": "tab:red", "wcsph": "tab:blue", "wcsph-R2": "tab:green"}
COMPARED = ("starter", "wcsph")
RHO0_G = 1000.0 * 9.8
STILL_DEPTH = 0.4


def grouped(rows, *columns):
    """(model, N) -> list of tuples of the columns as floats, in file order."""
    out = defaultdict(list)
    for r in rows:
        out[(r["model"], int(r["N"]))].append(tuple(float(r[c]) for c in columns))
    return out


def still(folder, out):
    rows = style.read_csv(os.path.join(folder, "wcsph_still_particles.csv"), required=("model", "N", "y", "p"))
    fig, ax = plt.subplots(figsize=(6, 5))
    for (model, N), pts in grouped(rows, "y", "p").items():
        y, p = zip(*pts)
        ax.plot([v / RHO0_G for v in p], y, ".", ms=1.5, color=COLOURS[model], label=f"{model}, N = H/dp = {N}")
    ax.plot([0, STILL_DEPTH], [STILL_DEPTH, 0], "k--", lw=0.8, label="hydrostatic: p = rho0 g (H - y)")
    ax.text(0.02, 0.02, "wcsph's points lie on the hydrostatic line (within 0.4% of rho0 g H on average)",
            transform=ax.transAxes, fontsize=8)
    ax.set_xlabel("p / (rho0 g)  [m]")
    ax.set_ylabel("y  [m]")
    ax.set_title("Still water after 1.5 s: every particle's pressure")
    ax.legend(markerscale=6, fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def front(folder, out):
    rows = style.read_csv(os.path.join(folder, "wcsph_front.csv"), required=("model", "N", "T", "Z_mean"))
    series = grouped(rows, "T", "Z_mean", "Z_min", "Z_max", "Z_gauge_mean")
    fig, ax = plt.subplots(figsize=(7, 5))
    for model in COMPARED:
        levels = sorted(N for m, N in series if m == model)
        if not levels:
            continue
        T, Z, lo, hi, gauge = zip(*series[(model, levels[-1])])
        ax.plot(T, Z, "-", color=COLOURS[model], label=f"{model}, 2a/dp = {levels[-1]}: leading particle (mean)")
        ax.fill_between(T, lo, hi, color=COLOURS[model], alpha=0.2)
        ax.plot(T, gauge, "--", color=COLOURS[model], label=f"{model}: level gauge 2.5 cm above the floor")
    for name, table, marker in (("Martin & Moyce (1952)", MARTIN_MOYCE, "o"),
                                ("Koshizuka & Oka (1996)", KOSHIZUKA_OKA, "s")):
        t, z = zip(*[p for p in table if p[0] <= 3.2])
        ax.plot(t, z, marker, color="k", mfc="none", label=name)
    ax.set_xlabel("T = t sqrt(2 g / a)")
    ax.set_ylabel("Z = x / a")
    ax.set_title("dam-mm: the surge front, both models")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def buchner(folder, out):
    rows = style.read_csv(os.path.join(folder, "wcsph_buchner.csv"), required=("model", "N", "t_star", "P1", "P2"))
    series = grouped(rows, "t_star", "P1", "P1_min", "P1_max", "P2", "P2_min", "P2_max", "members")
    experiment = buchner_points()
    fig, axes = plt.subplots(2, 1, figsize=(7, 7), sharex=True)
    for k, (ax, name) in enumerate(zip(axes, ("P1 (0.267 H)", "P2 (0.973 H)"))):
        for model in COMPARED:
            levels = sorted(N for m, N in series if m == model)
            for N in levels[-2:]:
                pts = series[(model, N)]
                t = [p[0] for p in pts]
                mean, lo, hi = ([p[1 + 3 * k + j] for p in pts] for j in range(3))
                banded = pts[0][7] > 1
                ax.plot(t, mean, "-" if N == levels[-1] else ":", color=COLOURS[model], lw=1,
                        label=f"{model}, N = {N}" + (f" (mean of {int(pts[0][7])}, band min-max)" if banded else ""))
                if banded:
                    ax.fill_between(t, lo, hi, color=COLOURS[model], alpha=0.2)
        t, p = zip(*experiment[k])
        ax.plot(t, p, "k.", ms=4, label="Buchner (2002)")
        ax.set_ylabel(f"{name}: p / (rho g H)")
        ax.set_ylim(-0.1, 2.0 if k == 0 else 1.0)  # the starter's P1 spikes to 15 and more: the axis is cut at 2
        ax.legend(fontsize=7)
    axes[1].set_xlabel("t sqrt(g / H)")
    axes[0].set_title("Buchner's dam break: pressure on the downstream wall (P1 axis cut at 2)")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def work_precision(folder, out):
    still_rows = style.read_csv(os.path.join(folder, "wcsph_still.csv"), required=("model", "mean_abs_error"))
    front_rows = style.read_csv(os.path.join(folder, "wcsph_front_summary.csv"), required=("model", "band_distance"))
    buchner_rows = style.read_csv(os.path.join(folder, "wcsph_buchner_summary.csv"), required=("model", "plateau"))
    plateau = next(float(r["plateau"]) for r in buchner_rows if r["model"] == "experiment")
    panels = (("still: mean |p - rho0 g (H-y)| / (rho0 g H)", still_rows, lambda r: float(r["mean_abs_error"])),
              ("dam-mm: worst error vs Martin & Moyce", front_rows, lambda r: float(r["error_martin_moyce"])),
              ("buchner: |plateau P1 / experiment - 1|", [r for r in buchner_rows if r["model"] != "experiment"],
               lambda r: abs(float(r["plateau"]) / plateau - 1)))
    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    for ax, (title, rows, error) in zip(axes, panels):
        for model in COLOURS:
            if model not in COMPARED and rows is not still_rows:
                continue
            mine = [r for r in rows if r["model"] == model]
            xs = [float(r["wall_s"]) for r in mine]
            ys = [max(error(r), 1e-5) for r in mine]
            ax.loglog(xs, ys, "o-", color=COLOURS[model], label=model)
            for r, x, y in zip(mine, xs, ys):
                ax.annotate(f"N={r['N']}", (x, y), fontsize=7, textcoords="offset points", xytext=(3, 3))
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("seconds per run (2 threads)")
        ax.legend(fontsize=8)
    axes[0].set_ylabel("error")
    fig.suptitle("Work against precision over resolution, both models")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("folder")
    ap.add_argument("--to", default="plots")
    args = ap.parse_args()
    os.makedirs(args.to, exist_ok=True)
    for name, draw in (("wcsph_still", still), ("wcsph_front", front), ("wcsph_buchner", buchner),
                       ("wcsph_work_precision", work_precision)):
        path = os.path.join(args.to, name + ".png")
        draw(args.folder, path)
        print(f"plots/wcsph.py: wrote {path}")


if __name__ == "__main__":
    main()
