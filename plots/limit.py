#!/usr/bin/env python3
"""The limit study's figure from its CSV (study.limit --csv): nothing is run.

    plots/limit.py results/limit.csv [--wcsph results/wcsph_limit.csv] [--registry results/registry.tsv] \
        -o plots/limit.png

Every rung's rate (M particle-steps/s) against n, one thread (solid) and all cores (dashed), with the
targets (50 and 100 M/s per core) and the memory-bandwidth roof of the SIMD rungs' data layout (the
CSV's roof columns: the probe's triad bandwidth over the bytes a SIMD step streams per particle). With --wcsph
(study.wcsph_limit --csv), the second model's rungs too, in a panel of their own (their n counts fluid particles and
their target is 20 M/s per core: more neighbours and more arithmetic per pair).
"""
from collections import defaultdict

import requires

requires.modules("numpy", "matplotlib")
import matplotlib.pyplot as plt  # noqa: E402

import style  # noqa: E402


def draw_rates(ax, rows, registry, near):
    """Every rung's rate against n from a limit CSV's rows (one line per rung and thread count); returns the style's
    rungs, the idents drawn and the sizes."""
    series = defaultdict(list)
    for r in rows:
        series[(r["rung"], int(r["threads"]))].append((int(r["n"]), float(r["M_particle_steps_per_s"])))
    rungs = style.Rungs(registry, near=near, seen=[r["rung"] for r in rows])
    idents = rungs.sort(r for r, _ in series)
    for r in idents:
        for t in sorted(t for rr, t in series if rr == r):
            rungs.plot(ax, r, *zip(*sorted(series[(r, t)])), parallel=t > 1,
                       label=rungs.name(r) + (f" ({t} threads)" if t > 1 else ""))
    return rungs, idents, sorted({int(r["n"]) for r in rows})


def main():
    args = style.arguments(__doc__, "csv", "plots/limit.png",
                           lambda ap: ap.add_argument("--wcsph", help="the wcsph model's limit CSV (study.wcsph_limit)"))
    rows = style.read_csv(args.csv, required=("rung", "n", "threads", "M_particle_steps_per_s", "triad_GBps",
                                                    "roof_M_particle_steps_per_s", "roof_bytes_per_particle_step"))

    wcsph = style.read_csv(args.wcsph, required=("rung", "n", "threads", "M_particle_steps_per_s")) if args.wcsph else []
    if wcsph:
        fig, (ax, wax) = plt.subplots(1, 2, figsize=(13, 5.2), gridspec_kw={"width_ratios": [3, 2]})
    else:
        fig, ax = plt.subplots(figsize=(8, 5.2))
    rungs, idents, sizes = draw_rates(ax, rows, args.registry, args.csv)
    # Log axes before any limit is set: a top set on the linear axes left a bottom at or below zero, which the log
    # scale then collapsed (every point drawn at the top edge, as the figure was until this was fixed).
    style.logxy(ax, ylabel="M particle-steps / s")
    roof, per_step = style.number(rows[0]["roof_M_particle_steps_per_s"]), rows[0]["roof_bytes_per_particle_step"]
    if roof == roof:  # no SIMD rows: no roof
        ax.axhline(roof, color="black", linewidth=1.5)
        ax.set_ylim(top=roof * 1.4)
        ax.text(sizes[0], roof * 1.05, f"memory roof of the SIMD layout: {style.number(rows[0]['triad_GBps']):.0f} GB/s "
                f"/ {per_step} B per particle-step", fontsize=8)
    for level, text in ((50, "target: 50 M/s per core"), (100, "100 M/s")):
        ax.axhline(level, color="grey", linestyle=":", linewidth=1)
        ax.text(sizes[-1], level * 1.04, text, fontsize=8, ha="right", color="grey")
    ax.set_title("Dam break in motion: every rung against the targets and the memory roof\n"
                 f"(one thread on the faster core; dashed: all cores; commit {rows[0].get('git_commit', '?')})")
    if wcsph:
        draw_wcsph(wax, wcsph, args)
        style.legend(ax, rungs, idents, lines=("one thread", "all cores"), loc="lower left", fontsize=7)
    else:
        style.legend(ax, rungs, idents, lines=("one thread", "all cores"), **style.outside())
    style.save(fig, args.output)


def draw_wcsph(ax, rows, args):
    """The second model's rungs: rate against fluid particles, with its 20 and 30 M/s per core."""
    rungs, idents, sizes = draw_rates(ax, rows, args.registry, args.wcsph)
    for level, text in ((20, "target: 20 M/s per core"), (30, "stretch: 30 M/s")):
        ax.axhline(level, color="grey", linestyle=":", linewidth=1)
        ax.text(sizes[-1], level * 1.04, text, fontsize=8, ha="right", color="grey")
    style.logxy(ax, ylabel="M particle-steps / s")
    ax.set_xlabel("fluid particles n")
    ax.set_title(f"The wcsph model (--physics wcsph)\n(commit {rows[0].get('git_commit', '?')})")
    style.legend(ax, rungs, idents, lines=("one thread", "all cores"), loc="lower left", fontsize=7)


if __name__ == "__main__":
    main()
