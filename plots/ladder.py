#!/usr/bin/env python3
"""The ladder's figures from a sweep's CSV (study.summarise --csv): nothing is run.

    plots/ladder.py results/sweep.csv [--registry results/registry.tsv] --to plots

Draws, from the median rows: fig2_serial_time.png (time per step of the serial rungs, one thread),
fig3_speedup_naive.png and fig4_speedup_singlealloc.png (speedup over Naive, over SingleAlloc),
fig5_parallel_speedup_nostate.png (parallel speedup over the serial NoState against threads),
fig6_parallel_time.png (time per step at the most threads), fig7_speedup_static.png (over Static at the
same thread count), scaling.png (ns per particle-step against n, every rung: flat = O(n)) and phases.png
(each rung's step split by phase, 100% bars at one size, the total beside each bar; the rungs whose time
grows as n^2 in their own panel). Points a rung skipped are absent, never extrapolated.
"""
import argparse
import math
import os
from collections import defaultdict

import requires

requires.modules("numpy", "matplotlib")
import matplotlib.pyplot as plt  # noqa: E402

import style  # noqa: E402

PHASES = ["bin", "lists", "density", "force", "integrate", "check"]
PHASE_COLOURS = dict(zip(PHASES + ["other"], [plt.get_cmap("Set2")(i) for i in range(6)] + ["0.8"]))


def load(path):
    """(rung, threads) -> sorted [(n, ms per step, {phase: ms})] of the median rows."""
    rows = style.read_csv(path, required=("rung", "n", "threads", "statistic", "ms_per_step"))
    med = defaultdict(list)
    seen = []
    for r in rows:
        if r["rung"] not in seen:
            seen.append(r["rung"])
        if r["statistic"] != "median" or r.get("status", "ok") != "ok":
            continue
        phases = {p: style.number(r.get(f"{p}_ms_per_step"), 0.0) for p in PHASES}
        med[(r["rung"], int(r["threads"]))].append((int(r["n"]), float(r["ms_per_step"]), phases))
    if not med:
        style.fail(f"{path}: no median rows")
    for v in med.values():
        v.sort()
    return med, seen


class Ladder:
    def __init__(self, med, rungs):
        self.med, self.rungs = med, rungs
        self.by = {key: {n: ms for n, ms, _ in v} for key, v in med.items()}
        measured = rungs.sort(r for r, _ in med)
        threaded = {r for r, t in med if t > 1}
        self.parallel = [r for r in measured if rungs.parallel(r, default=r in threaded)]
        self.serial = [r for r in measured if r not in self.parallel]
        self.all = measured
        self.threads = sorted({t for (r, t) in med if r in self.parallel}) or [1]
        self.top = max(self.threads)
        self.sizes = sorted({n for v in self.by.values() for n in v})

    def series(self, rung, threads):
        return sorted(self.by.get((rung, threads), {}).items())

    def line(self, ax, rung, xs, ys, **kw):
        if xs:
            self.rungs.plot(ax, rung, xs, ys, parallel=rung in self.parallel, **kw)


def time_and_speedup_figures(L, out):
    fig, ax = plt.subplots(figsize=(6.8, 4.4))
    for r in L.serial:
        L.line(ax, r, *zip(*L.series(r, 1)))
    style.logxy(ax, ylabel="ms per step")
    ax.set_title("Fig. 2: time per step, serial rungs (1 thread)")
    style.legend(ax, L.rungs, L.serial, ncol=2)
    style.save(fig, os.path.join(out, "fig2_serial_time.png"))

    for base, name, title in (("naive", "fig3_speedup_naive.png", "Fig. 3: speedup over Naive"),
                              ("singlealloc", "fig4_speedup_singlealloc.png", "Fig. 4: speedup over SingleAlloc")):
        ref = L.by.get((base, 1), {})
        if not ref:
            print(f"ladder: no {base} points, so no {name}")
            continue
        fig, ax = plt.subplots(figsize=(6.8, 4.4))
        for r in L.serial:
            pts = [(n, ref[n] / ms) for n, ms in L.series(r, 1) if n in ref]
            if pts:
                L.line(ax, r, *zip(*pts))
        style.logxy(ax, ylabel=f"speedup over {L.rungs.name(base)} (1 thread)")
        ax.set_title(title + " (1 thread; sizes the baseline skipped are absent)")
        style.legend(ax, L.rungs, L.serial, ncol=2)
        style.save(fig, os.path.join(out, name))


def parallel_figures(L, out):
    if not L.parallel:
        print("ladder: no parallel rungs, so no Figs. 5 to 7")
        return
    n_report = min(L.sizes, key=lambda n: abs(n - 4225))  # the report's Figs. 5 and 7 are at h = 1e-2
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.4), sharey=True)
    for ax, n in zip(axes, sorted({n_report, max(L.sizes)})):
        base = L.by.get(("nostate", 1), {}).get(n)
        for r in L.parallel:
            pts = [(t, base / L.by[(r, t)][n]) for t in L.threads if base and n in L.by.get((r, t), {})]
            if pts:
                L.line(ax, r, *zip(*pts))
        ax.plot(L.threads, L.threads, "k:", label="ideal")
        ax.set_title(f"n = {n}")
        ax.set_xlabel("threads")
        ax.set_xticks(L.threads)
    axes[0].set_ylabel("speedup over NoState (1 thread)")
    style.legend(axes[0], L.rungs, L.parallel)
    fig.suptitle("Fig. 5: parallel speedup over the serial NoState", fontsize=10)
    style.save(fig, os.path.join(out, "fig5_parallel_speedup_nostate.png"))

    fig, ax = plt.subplots(figsize=(6.8, 4.4))
    shown = [r for r in ["nostate"] + L.parallel if L.series(r, 1 if r == "nostate" else L.top)]
    for r in shown:
        t = 1 if r == "nostate" else L.top
        L.line(ax, r, *zip(*L.series(r, t)), label=f"{L.rungs.name(r)} ({t} thread{'s' if t > 1 else ''})")
    style.logxy(ax, ylabel="ms per step")
    ax.set_title(f"Fig. 6: time per step, parallel rungs at {L.top} threads")
    style.legend(ax, L.rungs, shown)
    style.save(fig, os.path.join(out, "fig6_parallel_time.png"))

    if ("static", L.top) not in L.med:
        print("ladder: no static points, so no fig7_speedup_static.png")
        return
    fig, ax = plt.subplots(figsize=(6.8, 4.4))
    others = [r for r in L.parallel if r != "static"]
    for r in others:
        pts = [(t, L.by[("static", t)][n_report] / L.by[(r, t)][n_report]) for t in L.threads
               if n_report in L.by.get((r, t), {}) and n_report in L.by.get(("static", t), {})]
        if pts:
            L.line(ax, r, *zip(*pts))
    ax.axhline(1.0, color="k", linestyle=":", label="Static")
    ax.set_xlabel("threads")
    ax.set_xticks(L.threads)
    ax.set_ylabel("speedup over Static at the same thread count")
    ax.set_title(f"Fig. 7: speedup over Static, n = {n_report}")
    style.legend(ax, L.rungs, others)
    style.save(fig, os.path.join(out, "fig7_speedup_static.png"))


def scaling_figure(L, out):
    fig, ax = plt.subplots(figsize=(8, 5))
    for r in L.all:
        t = L.top if r in L.parallel else 1
        pts = [(n, 1e6 * ms / n) for n, ms in L.series(r, t)]
        if pts:
            L.line(ax, r, *zip(*pts), label=L.rungs.name(r) + (f" ({t} threads)" if r in L.parallel else ""))
    style.logxy(ax, ylabel="ns per particle-step")
    ax.set_title("Scaling: cost per particle-step (flat = O(n); serial at 1 thread, parallel at the most)")
    style.legend(ax, L.rungs, L.all, ncol=3, fontsize=7)
    style.save(fig, os.path.join(out, "scaling.png"))


def growth(points):
    """The exponent of time per step against n between the smallest and largest n measured (2 for O(n^2))."""
    if len(points) < 2 or points[0][0] == points[-1][0]:
        return 1.0
    (n0, t0, _), (n1, t1, _) = points[0], points[-1]
    return math.log(t1 / t0) / math.log(n1 / n0)


def phases_figure(L, out):
    """100% bars: each rung's one-thread step split by phase at one size per group, its total beside."""
    one = {r: L.med[(r, 1)] for r in L.all if (r, 1) in L.med}
    quadratic = [r for r in one if growth(one[r]) > 1.5]
    groups = [(g, rs) for g, rs in (("time grows as n\u00b2", quadratic),
                                     ("time grows as n", [r for r in one if r not in quadratic])) if rs]
    heights = [len(rs) + 1.5 for _, rs in groups]
    fig, axes = plt.subplots(len(groups), 1, figsize=(9, 0.32 * sum(heights) + 1.4), squeeze=False,
                             gridspec_kw={"height_ratios": heights})
    for ax, (what, rs) in zip(axes[:, 0], groups):
        # the largest n that at least half the group reached (a rung that skipped it says so)
        reached = sorted((n for r in rs for n, _, _ in one[r]), reverse=True)
        n = next(n for n in reached if 2 * sum(any(p[0] == n for p in one[r]) for r in rs) >= len(rs))
        for y, r in enumerate(rs):
            point = next((p for p in one[r] if p[0] == n), None)
            if point is None:
                ax.text(1, y, "skipped at this n (see the CSV)", va="center", fontsize=7)
                continue
            _, total, phases = point
            shares = dict(phases, other=max(0.0, total - sum(phases.values())))
            left = 0.0
            for phase, ms in shares.items():
                width = 100 * ms / total
                if width > 0:
                    ax.barh(y, width, left=left, color=PHASE_COLOURS[phase], edgecolor="white", linewidth=0.5)
                    if width >= 7:
                        ax.text(left + width / 2, y, f"{width:.0f}", ha="center", va="center", fontsize=6.5)
                left += width
            ax.text(101, y, f"{total:.3g} ms/step", va="center", fontsize=7.5, clip_on=False)
        ax.set_yticks(range(len(rs)))
        ax.set_yticklabels([L.rungs.name(r) for r in rs], fontsize=8)
        for label, r in zip(ax.get_yticklabels(), rs):
            label.set_color(L.rungs.colour(r))
        ax.set_ylim(len(rs) - 0.5, -0.5)
        ax.set_xlim(0, 100)
        ax.grid(True, axis="x", alpha=0.3)
        ax.grid(False, axis="y")
        ax.set_title(f"{what}: n = {n}, one thread", fontsize=9, loc="left")
    axes[-1, 0].set_xlabel("share of the step (%; the number in a segment is its percent)")
    handles = [plt.Rectangle((0, 0), 1, 1, color=c, label=p if p != "other" else "other (untimed)")
               for p, c in PHASE_COLOURS.items()]
    fig.legend(handles=handles, loc="lower center", ncol=len(handles), fontsize=7.5, frameon=False)
    fig.suptitle("Phases: where each rung's step goes (total time per step beside each bar)", fontsize=10)
    fig.tight_layout(rect=(0, 0.05, 0.88, 0.97))
    style.save(fig, os.path.join(out, "phases.png"), tight=False)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv", help="a sweep's CSV (study.summarise --csv)")
    ap.add_argument("--registry", help="the rung registry TSV (default: registry.tsv beside the CSV)")
    ap.add_argument("--to", default="plots", help="folder for the figures (default plots)")
    args = ap.parse_args()
    med, seen = load(args.csv)
    L = Ladder(med, style.Rungs(args.registry, near=args.csv, seen=seen))
    os.makedirs(args.to, exist_ok=True)
    time_and_speedup_figures(L, args.to)
    parallel_figures(L, args.to)
    scaling_figure(L, args.to)
    phases_figure(L, args.to)


if __name__ == "__main__":
    main()
