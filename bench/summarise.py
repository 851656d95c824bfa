#!/usr/bin/env python3
"""Turn a Google Benchmark JSON file from build/bin/sph_bench into the curated results.

    bench/summarise.py results/bench_ladder.json --csv results/serial_ladder.csv \
        --readme README.md --plots plots

Writes one CSV row per rung x n x threads x statistic (median, mean, stddev, cv) with the provenance
of the run (commit, compiler, flags, host, CPU, cores, date), rewrites the README's ladder table
between its markers, and draws the report's serial figures (2: time per step against n, 3: speedup
over Naive, 4: speedup over SingleAlloc). Skipped points (a rung refusing a size) are kept as rows
with their reason and left out of the figures, never extrapolated.
"""
import argparse
import csv
import json
import re
import sys
from collections import defaultdict

from readme_table import splice

TABLE_BEGIN = "<!-- ladder-table:begin (bench/summarise.py rewrites this table) -->"
TABLE_END = "<!-- ladder-table:end -->"
PARALLEL_BEGIN = "<!-- parallel-table:begin (bench/summarise.py rewrites this table) -->"
PARALLEL_END = "<!-- parallel-table:end -->"
PHASES = ["bin", "lists", "density", "force", "integrate", "check"]
NAME = re.compile(r"^(?P<rung>[a-z0-9_]+)/h:(?P<h>[0-9.e-]+)/threads:(?P<threads>\d+)/real_time(?:_(?P<stat>\w+))?$")


def load(path):
    with open(path) as f:
        data = json.load(f)
    ctx = data.get("context", {})
    points = defaultdict(dict)  # (rung, h, threads) -> stat -> record
    for b in data.get("benchmarks", []):
        m = NAME.match(b["name"])
        if not m:
            continue
        key = (m["rung"], float(m["h"]), int(m["threads"]))
        if b.get("error_occurred"):
            points[key]["skipped"] = b
            continue
        stat = b.get("aggregate_name") or "single"
        if b.get("run_type") == "iteration" and stat == "single":
            points[key].setdefault("runs", []).append(b)
        else:
            points[key][stat] = b
    return ctx, points


def statistic(rec, name):
    """The median aggregate if present, else the median of the repetitions."""
    if name in rec:
        return rec[name]
    runs = rec.get("runs", [])
    if not runs:
        return None
    runs = sorted(runs, key=lambda r: r["real_time"])
    return runs[len(runs) // 2]


def ms_per_step(b):
    return b["real_time"] / b["steps_per_iteration"]  # real_time is per iteration, in ms


def write_csv(path, ctx, points, order):
    cols = ["rung", "n", "h", "dt", "threads", "steps", "statistic", "ms_per_step", "ns_per_particle_step",
            "particle_steps_per_s"] + [f"{p}_ms_per_step" for p in PHASES] + [
            "density_error", "acceleration_error", "status", "git_commit", "compiler", "flags", "host", "cpu",
            "cores", "date"]
    prov = {"git_commit": ctx.get("git_commit", ""), "compiler": ctx.get("compiler", ""),
            "flags": ctx.get("flags", ""), "host": ctx.get("host_name", ""), "cpu": ctx.get("cpu_model", ""),
            "cores": ctx.get("cores", ctx.get("num_cpus", "")), "date": ctx.get("date", "")}
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=cols)
        w.writeheader()
        for key in sorted(points, key=lambda k: (order.get(k[0], 99), -k[1], k[2])):
            rung, h, threads = key
            rec = points[key]
            if "skipped" in rec:
                w.writerow(dict(prov, rung=rung, h=h, threads=threads, statistic="skipped",
                                status=rec["skipped"].get("error_message", "skipped")))
                continue
            base = statistic(rec, "median") or statistic(rec, "mean")
            steps, n = base["steps_per_iteration"], base.get("n", 0)  # stddev/cv aggregates hold 0 for these
            for stat in ["median", "mean", "stddev", "cv", "single"]:
                b = rec.get(stat)
                if b is None:
                    continue
                row = dict(prov, rung=rung, n=int(n), h=h, dt=base.get("dt", ""), threads=threads, steps=int(steps),
                           statistic=stat, status="ok")
                if stat == "cv":
                    row["ms_per_step"] = b["real_time"]  # a ratio, not a time
                else:
                    row["ms_per_step"] = b["real_time"] / steps
                    if n:
                        row["ns_per_particle_step"] = 1e6 * b["real_time"] / steps / n
                    row["particle_steps_per_s"] = b.get("particle_steps_per_s", "")
                    for p in PHASES:
                        row[f"{p}_ms_per_step"] = 1e3 * b.get(f"s_per_step_{p}", 0.0)
                if stat not in ("stddev", "cv"):
                    row["density_error"] = b.get("density_error", "")
                    row["acceleration_error"] = b.get("acceleration_error", "")
                w.writerow(row)


def medians(points):
    """(rung, threads) -> sorted [(n, ms_per_step, record)] of the median statistic."""
    out = defaultdict(list)
    for (rung, h, threads), rec in points.items():
        b = statistic(rec, "median")
        if b is not None and "skipped" not in rec:
            out[(rung, threads)].append((int(b["n"]), ms_per_step(b), b))
    for v in out.values():
        v.sort()
    return out


def table(ctx, points, order):
    med = medians(points)
    sizes = sorted({n for v in med.values() for n, _, _ in v})
    skipped = {(r, t): rec["skipped"].get("error_message", "") for (r, h, t), rec in points.items() if "skipped" in rec}
    naive = {n: ms for n, ms, _ in med.get(("naive", 1), [])}
    lines = ["| rung | " + " | ".join(f"n = {n}: ms/step (x Naive)" for n in sizes) + " | max density / accel. error |",
             "|---" * (len(sizes) + 2) + "|"]
    for rung in sorted({r for r, _ in med} | {r for r, _ in skipped}, key=lambda r: order.get(r, 99)):
        cells = []
        by_n = {n: (ms, b) for n, ms, b in med.get((rung, 1), [])}
        worst_rho = worst_acc = 0.0
        for n in sizes:
            if n in by_n:
                ms, b = by_n[n]
                speed = f" (x{naive[n] / ms:.3g})" if n in naive else ""
                cells.append(f"{ms:.3g}{speed}")
                worst_rho = max(worst_rho, b.get("density_error", 0))
                worst_acc = max(worst_acc, b.get("acceleration_error", 0))
            else:
                cells.append("skipped")
        lines.append(f"| `{rung}` | " + " | ".join(cells) + f" | {worst_rho:.2g} / {worst_acc:.2g} |")
    lines.append("")
    lines.append(f"Median of {ctx.get('repetitions', 'the')} repetitions, one thread, "
                 f"`{ctx.get('cpu_model', '?').strip()}` ({ctx.get('cores', '?')} cores), commit "
                 f"`{ctx.get('git_commit', '?')}`, {ctx.get('date', '')}; workload: {ctx.get('workload', '')}. "
                 "Errors: each rung's gate on the timed state (naive: against Naive's own bits, tolerances 1e-6 and "
                 "1e-5; f64, the SIMD rungs: against the double-precision reference, common/validate.hpp)."
                 + (f" One-thread points pinned to core `{ctx.get('one_thread_core')}` (fastest: the faster just "
                    "before each point)." if ctx.get("one_thread_core", "any") != "any" else ""))
    return "\n".join(lines)


def parallel_table(ctx, points, order, parallel):
    """ms/step at the highest thread count measured, with speedups over NoState (1 thread) and over
    the rung itself at 1 thread, per n."""
    med = medians(points)
    top = max((t for (r, t) in med if r in parallel), default=1)
    sizes = sorted({n for (r, t), v in med.items() if r in parallel for n, _, _ in v})
    nostate = {n: ms for n, ms, _ in med.get(("nostate", 1), [])}
    capacity = capacity_ratio(ctx)
    head = " | ".join(f"n = {n}: ms/step (x NoState, x own 1 thread" + (", % of capacity)" if capacity else ")")
                      for n in sizes)
    lines = [f"| rung ({top} threads) | {head} |", "|---" * (len(sizes) + 1) + "|"]
    for rung in sorted(parallel, key=lambda r: order.get(r, 99)):
        one = {n: ms for n, ms, _ in med.get((rung, 1), [])}
        cells = []
        for n, ms, _ in med.get((rung, top), []):
            vs_nostate = f"x{nostate[n] / ms:.2f}" if n in nostate else "-"
            vs_own = f"x{one[n] / ms:.2f}" if n in one else "-"
            eff = ""
            if n in one:
                par_b = next((b for nn, _, b in med.get((rung, top), []) if nn == n), {})
                one_b = next((b for nn, _, b in med.get((rung, 1), []) if nn == n), {})
                if "capacity_rate" in par_b and "core_rate" in one_b:
                    eff = f", {100 * (one[n] / ms) * one_b['core_rate'] / par_b['capacity_rate']:.0f}%"
                elif capacity:
                    eff = f", {100 * one[n] / ms / capacity:.0f}%"
            cells.append(f"{ms:.3g} ({vs_nostate}, {vs_own}{eff})")
        if cells:
            lines.append(f"| `{rung}` | " + " | ".join(cells) + " |")
    lines.append("")
    lines.append(f"Median of {ctx.get('repetitions', 'the')} repetitions on `{ctx.get('cpu_model', '?').strip()}` "
                 f"({ctx.get('cores', '?')} cores, so {top} threads is the most that is not oversubscribed), commit "
                 f"`{ctx.get('git_commit', '?')}`, {ctx.get('date', '')}. Every point was validated (its gate) "
                 "before it was timed; every parallel rung computes the same bits at every thread count."
                 + (" % of capacity: the speedup over the rung's own one-thread time, divided by the ratio of the "
                    "machine's capacity (the sum of the cores' one-thread NoState rates, measured just before the "
                    "parallel timing) to the rate of the core the one-thread timing ran on (measured just before "
                    f"it); cores at the start: {ctx.get('core_rates_before')} particle-steps/s."
                    if ctx.get("core_rates_before") else ""))
    return "\n".join(lines)


def capacity_ratio(ctx):
    """The machine's capacity in units of the core the one-thread points were pinned to: the sum of the
    cores' calibrated one-thread rates over that core's rate (2.0 on two equal cores); None if not measured."""
    rates = ctx.get("core_rates_before")
    core = ctx.get("one_thread_core", "any")
    if not rates or core == "any":
        return None
    r = [float(x) for x in rates.split(",")]
    return sum(r) / (max(r) if core == "fastest" else r[int(core)])


def plots(points, order, outdir, serial):
    serial_plots(points, order, outdir, serial)
    parallel_plots(points, order, outdir, serial)
    scaling_and_phase_plots(points, order, outdir, serial)


def scaling_and_phase_plots(points, order, outdir, serial):
    """scaling: ns per particle-step against n, every rung (serial at 1 thread, parallel at the most
    threads measured): flat means O(n). phases: where each rung's step goes, at the largest n that every
    rung that ran reached."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    med = medians(points)
    rungs = sorted({r for r, _ in med}, key=lambda r: order.get(r, 99))
    top = max(t for _, t in med)
    fig, ax = plt.subplots(figsize=(7.5, 4.5))
    for r in rungs:
        t = 1 if r in serial else top
        pts = [(n, 1e6 * ms / n) for n, ms, _ in med.get((r, t), [])]
        if pts:
            ax.plot(*zip(*pts), marker="o", linestyle="-" if r in serial else "--",
                    label=f"{r}" + ("" if r in serial else f" ({t} threads)"))
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("particles n")
    ax.set_ylabel("ns per particle-step")
    ax.set_title("Scaling: cost per particle-step (flat = O(n))", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(f"{outdir}/scaling.png", dpi=110)
    plt.close(fig)
    print(f"wrote {outdir}/scaling.png")

    common = None
    for r in rungs:
        ns = {n for n, _, _ in med.get((r, 1), [])}
        common = ns if common is None else common & ns
    n_phase = max(common) if common else max(n for v in med.values() for n, _, _ in v)
    fig, ax = plt.subplots(figsize=(max(7, 0.6 * len(rungs) + 2), 4.5))
    bottoms = [0.0] * len(rungs)
    for phase in PHASES:
        heights = []
        for r in rungs:
            b = next((b for n, _, b in med.get((r, 1), []) if n == n_phase), None)
            heights.append(1e3 * b.get(f"s_per_step_{phase}", 0.0) if b else 0.0)
        ax.bar(rungs, heights, bottom=bottoms, label=phase)
        bottoms = [x + y for x, y in zip(bottoms, heights)]
    ax.set_yscale("log")
    ax.set_ylim(bottom=max(1e-4, min(b for b in bottoms if b > 0) / 20))
    ax.set_ylabel("ms per step (stacked by phase, log scale)")
    ax.set_title(f"Phases: where a step goes, n = {n_phase}, one thread", fontsize=10)
    ax.tick_params(axis="x", rotation=60, labelsize=8)
    ax.legend(fontsize=8)
    ax.grid(True, axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(f"{outdir}/phases.png", dpi=110)
    plt.close(fig)
    print(f"wrote {outdir}/phases.png")


def parallel_plots(points, order, outdir, serial):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    med = medians(points)
    parallel = sorted({r for r, _ in med if r not in serial}, key=lambda r: order.get(r, 99))
    if not parallel:
        return
    by = {(r, t): {n: ms for n, ms, _ in v} for (r, t), v in med.items()}
    sizes = sorted({n for (r, t), v in by.items() for n in v})
    n_report = min(sizes, key=lambda n: abs(n - 4225))  # the report's Figs. 5 and 7 are at h = 1e-2
    threads = sorted({t for (r, t) in by if r in parallel})

    def save(fig, name):
        fig.tight_layout()
        fig.savefig(f"{outdir}/{name}", dpi=110)
        plt.close(fig)
        print(f"wrote {outdir}/{name}")

    fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
    for ax, n in zip(axes, [n_report, max(sizes)]):
        base = by.get(("nostate", 1), {}).get(n)
        for r in parallel:
            pts = [(t, base / by[(r, t)][n]) for t in threads if base and n in by.get((r, t), {})]
            if pts:
                ax.plot(*zip(*pts), marker="o", label=r)
        ax.plot(threads, threads, "k:", label="ideal")
        ax.set_title(f"n = {n}", fontsize=10)
        ax.set_xlabel("threads")
        ax.set_xticks(threads)
        ax.grid(True, alpha=0.3)
    axes[0].set_ylabel("speedup over NoState (1 thread)")
    axes[0].legend(fontsize=8)
    fig.suptitle("Fig. 5: parallel speedup over the serial NoState", fontsize=10)
    save(fig, "fig5_parallel_speedup_nostate.png")

    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    top = max(threads)
    for r in ["nostate"] + parallel:
        t = 1 if r == "nostate" else top
        pts = sorted(by.get((r, t), {}).items())
        if pts:
            ax.plot(*zip(*pts), marker="o", label=f"{r} ({t} thread{'s' if t > 1 else ''})")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("particles n")
    ax.set_ylabel("ms per step")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(f"Fig. 6: time per step, parallel rungs at {top} threads", fontsize=10)
    save(fig, "fig6_parallel_time.png")

    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for r in parallel:
        if r == "static":
            continue
        pts = [(t, by[("static", t)][n_report] / by[(r, t)][n_report]) for t in threads
               if n_report in by.get((r, t), {}) and n_report in by.get(("static", t), {})]
        if pts:
            ax.plot(*zip(*pts), marker="o", label=r)
    ax.axhline(1.0, color="k", linestyle=":")
    ax.set_xlabel("threads")
    ax.set_xticks(threads)
    ax.set_ylabel("speedup over Static at the same thread count")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(f"Fig. 7: speedup over Static, n = {n_report}", fontsize=10)
    save(fig, "fig7_speedup_static.png")


def serial_plots(points, order, outdir, serial):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    med = medians(points)
    rungs = [r for r in sorted({r for r, t in med if t == 1}, key=lambda r: order.get(r, 99)) if r in serial]

    def figure(name, title, ylabel, series, logy=True):
        fig, ax = plt.subplots(figsize=(6.4, 4.2))
        for rung, xs, ys in series:
            ax.plot(xs, ys, marker="o", label=rung)
        ax.set_xscale("log")
        if logy:
            ax.set_yscale("log")
        ax.set_xlabel("particles n")
        ax.set_ylabel(ylabel)
        ax.set_title(title, fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(f"{outdir}/{name}", dpi=110)
        plt.close(fig)
        print(f"wrote {outdir}/{name}")

    figure("fig2_serial_time.png", "Fig. 2: time per step, serial rungs (1 thread)", "ms per step",
           [(r, [n for n, _, _ in med[(r, 1)]], [ms for _, ms, _ in med[(r, 1)]]) for r in rungs])
    for base, fname, label in [("naive", "fig3_speedup_naive.png", "Fig. 3: speedup over Naive"),
                               ("singlealloc", "fig4_speedup_singlealloc.png", "Fig. 4: speedup over SingleAlloc")]:
        ref = {n: ms for n, ms, _ in med.get((base, 1), [])}
        series = []
        for r in rungs:
            pts = [(n, ref[n] / ms) for n, ms, _ in med[(r, 1)] if n in ref]
            if pts:
                series.append((r, [p[0] for p in pts], [p[1] for p in pts]))
        if series:
            figure(fname, label + " (1 thread; points the baseline skipped are absent)", "speedup", series)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("json", help="Google Benchmark JSON output of sph_bench")
    ap.add_argument("--csv", required=True, help="CSV to write")
    ap.add_argument("--readme", help="README whose ladder table to rewrite")
    ap.add_argument("--plots", help="folder for the figures")
    ap.add_argument("--registry", default=None, help="output of `sph-naive --list` (ladder order and kinds)")
    args = ap.parse_args()

    order, serial = {}, set()
    if args.registry:
        with open(args.registry) as f:
            for i, line in enumerate(l for l in f if not l.startswith("#")):
                fields = line.rstrip("\n").split("\t")
                order[fields[0]] = i
                if fields[2] == "serial":
                    serial.add(fields[0])
    ctx, points = load(args.json)
    if not points:
        sys.exit(f"{args.json}: no sph_bench results in it")
    serial = serial or {r for r, _, _ in points}
    write_csv(args.csv, ctx, points, order)
    print(f"wrote {args.csv}")
    if args.readme:
        splice(args.readme, TABLE_BEGIN, TABLE_END, table(ctx, {k: v for k, v in points.items() if k[0] in serial}, order))
        parallel = {r for r, _, _ in points} - serial
        if parallel:
            splice(args.readme, PARALLEL_BEGIN, PARALLEL_END, parallel_table(ctx, points, order, parallel))
        print(f"rewrote the ladder tables in {args.readme}")
    if args.plots:
        plots(points, order, args.plots, serial)


if __name__ == "__main__":
    main()
