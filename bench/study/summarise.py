"""Turn a Google Benchmark JSON file from build/bin/sph_bench into a CSV and the ladder tables.

    python3 -m study.summarise build/results/sweep.json --csv build/results/sweep.csv \
        --readme build/results/README.md --registry build/results/registry.tsv

Writes one CSV row per rung x n x threads x statistic (median, mean, stddev, cv) with the provenance
of the run (commit, compiler, flags, host, CPU, cores, date), and the ladder and parallel tables
(markers ladder-table and parallel-table) into the --readme pages (study.pages). Skipped
points (a rung refusing a size) are kept as rows with their reason, never extrapolated. The figures
are drawn from the CSV by plots/ladder.py.
"""
import csv
import sys

from study import cli, gbench, registry
from study.gbench import statistic
from study.pages import add_pages_argument, splice

PHASES = ["bin", "lists", "density", "force", "integrate", "check"]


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
            for stat in ["median", "mean", "stddev", "cv"]:
                # with one repetition there are no aggregates: the one run is the median
                b = base if stat == "median" else rec.get(stat)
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


def table(ctx, points, order):
    med = gbench.medians_by_size(points)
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
    med = gbench.medians_by_size(points)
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


def main():
    ap = cli.parser(__doc__)
    ap.add_argument("json", help="Google Benchmark JSON output of sph_bench")
    ap.add_argument("--csv", required=True, help="CSV to write")
    add_pages_argument(ap)
    ap.add_argument("--registry", default=None, help="output of `sph-naive --list` (ladder order and kinds)")
    args = ap.parse_args()

    rungs = registry.read(args.registry) if args.registry else []
    order = {r["ident"]: i for i, r in enumerate(rungs)}
    serial = {r["ident"] for r in rungs if r["kind"] == "serial"}
    ctx, points = gbench.points(args.json, "summarise")
    if not points:
        sys.exit(f"{args.json}: no sph_bench results in it")
    serial = serial or {r for r, _, _ in points}
    write_csv(args.csv, ctx, points, order)
    print(f"wrote {args.csv}")
    if args.readme:
        by = "study.summarise"
        splice(args.readme, "ladder", table(ctx, {k: v for k, v in points.items() if k[0] in serial}, order),
               "Serial ladder: ms per step (make sweep)", by)
        parallel = {r for r, _, _ in points} - serial
        if parallel:
            splice(args.readme, "parallel", parallel_table(ctx, points, order, parallel),
                   "Parallel rungs: ms per step at the most threads", by)


if __name__ == "__main__":
    main()
