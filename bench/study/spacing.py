"""The kernel-to-spacing ratio study: `make spacing`.

    python3 -m study.spacing BUILD [--ratios 1.3,2,3] [--rung simdpar] [--mm-sizes 0.02,0.01]
                             [--still-sizes 0.02,0.01] [--members 4] [--still-seconds 2] [--bench-h 0.01]
                             [--bench-rungs nostate,simdpar] [--csv build/results/spacing.csv] [--readme PAGE ...]
    python3 -m study.spacing BUILD --from-csv results/spacing.csv --readme PAGE ...   # the table again, no runs

The starter places its particles h / 1.3 apart: about four neighbours within h, few for SPH, whose
discrete operators converge only as the neighbour count grows. For each ratio R (--spacing-ratio R on
every run) this measures what a user gets and pays:

- the still-water pressure profile against hydrostatics (fitted slope over rho0 g, 1 is hydrostatic, and
  the mean |p - rho0 g (H - y)| / (rho0 g H)), at each --still-sizes h;
- the dam-mm front against Martin & Moyce and Koshizuka & Oka (the largest |Z/Z_exp - 1| of the ensemble
  mean over T = 0.8-2.6, the worse of the two tables), at each --mm-sizes h;
- the cost: ms per step and ns per particle-step of the dam break at --bench-h, from sph_bench (Google
  Benchmark, 3 interleaved repetitions, validated first) for each --bench-rungs rung, timed from the initial
  lattice (at R >= 2 the dam blows up before the ladder's 0.1 s warm-up ends), and the neighbours within h
  per particle it counts.

The physics runs reuse study.validation's dam_mm and still; nothing is tuned.
"""
import os
import re
import sys
import tempfile

from study import cli, csvfiles, gbench, provenance, runner, validation
from study.pages import add_pages_argument, splice_or_print

log = cli.logger("spacing")


def floats(text, what):
    try:
        return [float(s) for s in text.split(",") if s]
    except ValueError:
        sys.exit(f"spacing: error: {what} takes comma-separated numbers, got '{text}'")


def attempt(study, *args):
    """(result, "") or (None, why): a run whose state check fails is a finding of the study, not an error of it."""
    try:
        result = study(*args)
    except runner.RunFailed as e:
        return None, e.first_line(300)
    return (result[1] if isinstance(result, tuple) else result), ""


def bench(build, rungs, h, ratio, tmp):
    """{rung: (ms per step, ns per particle-step, neighbours per particle, n, threads)} from sph_bench at one size."""
    out = os.path.join(tmp, f"bench-{ratio}.json")
    # Timed on the initial lattice (no warm-up fall): at R >= 2 the dam itself blows up within the 0.1 s the
    # ladder's workload falls, and the cost of a step depends on n and the neighbours, which the lattice has.
    flags = [f"--sizes={h}", f"--rungs={rungs}", f"--spacing-ratio={ratio}", "--warm-seconds=0",
             "--benchmark_repetitions=3", "--benchmark_report_aggregates_only=true", "--benchmark_min_time=0.1",
             "--benchmark_enable_random_interleaving=true"]
    log(f"timing {rungs} at h = {h}, R = {ratio}")
    ctx, points = gbench.points(runner.bench(build, flags, out, "spacing"), "spacing")
    found = {}  # serial rungs at one thread, parallel rungs at their most threads
    for (rung, threads), at_sizes in gbench.medians_by_size(points).items():
        n, ms, b = at_sizes[0]  # one size
        if rung not in found or threads > found[rung][4]:
            found[rung] = (ms, 1e6 * ms / n, b["neighbours_per_particle"], n, threads)
    return found, ctx


def main():
    ap = cli.parser(__doc__)
    ap.add_argument("build")
    ap.add_argument("--ratios", default="1.3,2,3")
    ap.add_argument("--rung", default="simdpar", help="the rung that runs the physics (default: the fastest)")
    ap.add_argument("--mm-sizes", default="0.02,0.01")
    ap.add_argument("--still-sizes", default="0.02,0.01")
    ap.add_argument("--members", type=int, default=4)
    ap.add_argument("--still-seconds", type=float, default=2.0)
    ap.add_argument("--bench-h", type=float, default=0.01)
    ap.add_argument("--bench-rungs", default="nostate,simdpar")
    ap.add_argument("--csv", default="build/results/spacing.csv")
    ap.add_argument("--from-csv", metavar="CSV", help="write the table again from an earlier --csv, running nothing")
    add_pages_argument(ap)
    args = ap.parse_args()
    if args.from_csv:
        return retable(args)
    ratios = floats(args.ratios, "--ratios")
    if not ratios or any(not 1 <= r <= 4 for r in ratios):
        sys.exit("spacing: error: --ratios must be in [1, 4] (the simulator's --spacing-ratio range)")
    mm_sizes, still_sizes = floats(args.mm_sizes, "--mm-sizes"), floats(args.still_sizes, "--still-sizes")
    absent = runner.missing(args.build, [f"sph-{args.rung}", "sph_bench"])
    if absent:
        sys.exit(f"spacing: error: {absent} not found (build first)")
    stamp = provenance.stamp()

    rows = []
    context = {}
    with tempfile.TemporaryDirectory(prefix="sph-spacing-") as tmp:
        for ratio in ratios:
            for h in sorted(set(mm_sizes) | set(still_sizes), reverse=True):
                row = {"spacing_ratio": ratio, "h": h}
                if h in mm_sizes:
                    mm_rows, failure = attempt(validation.dam_mm, args.build, args.rung, [h], max(1, args.members),
                                               tmp, ratio)
                    errs = [abs(r["relative_error"]) for r in mm_rows or []]
                    row["front_max_error"] = round(max(errs), 4) if errs else ""
                    row["front_failure"] = failure
                if h in still_sizes:
                    still_runs, failure = attempt(validation.still, args.build, args.rung, [h], args.still_seconds,
                                                  tmp, ratio)
                    st = (still_runs or {}).get(h)
                    if st:
                        row.update({"still_n": st["n"], "still_slope_over_rho0_g": round(st["slope_ratio"], 3),
                                    "still_mean_abs_error": round(st["mean_abs_error"], 3),
                                    "still_ke_peak_J": round(st["peak"][1], 3), "still_ke_end_J": round(st["ke_end"], 4)})
                    row["still_failure"] = failure
                rows.append(row)
            timed, context = bench(args.build, args.bench_rungs, args.bench_h, ratio, tmp)
            for rung, (ms, ns, nb, n, threads) in sorted(timed.items()):
                rows.append({"spacing_ratio": ratio, "h": args.bench_h, "bench_rung": rung, "bench_threads": threads,
                             "bench_n": n, "neighbours_per_particle": round(nb, 2), "ms_per_step": round(ms, 4),
                             "ns_per_particle_step": round(ns, 1)})
    fields = ["spacing_ratio", "h", "front_max_error", "front_failure", "still_n", "still_slope_over_rho0_g",
              "still_mean_abs_error", "still_ke_peak_J", "still_ke_end_J", "still_failure",
              "bench_rung", "bench_threads", "bench_n", "neighbours_per_particle", "ms_per_step",
              "ns_per_particle_step", "rung", "provenance", "cpu", "cores", "members", "still_seconds"]
    csvfiles.write(args.csv, [{**row, "rung": args.rung, "provenance": stamp, "cpu": context.get("cpu_model", ""),
                               "cores": context.get("cores", ""), "members": args.members,
                               "still_seconds": args.still_seconds} for row in rows], fields)
    log(f"wrote {args.csv}")
    if args.readme:
        write_table(args.readme, rows, ratios, mm_sizes, still_sizes, args, stamp, context)


NUMBERS = {"spacing_ratio": float, "h": float, "front_max_error": float, "still_n": int,
           "still_slope_over_rho0_g": float, "still_mean_abs_error": float, "still_ke_peak_J": float,
           "still_ke_end_J": float, "bench_threads": int, "bench_n": int, "neighbours_per_particle": float,
           "ms_per_step": float, "ns_per_particle_step": float}  # the columns of a row as the run holds them
TEXT = ("front_failure", "still_failure", "bench_rung")


def retable(args):
    """--from-csv: the table of a recorded run, running nothing. The rows as the run held them (a value it did not
    measure is an empty cell of the CSV, a key the run's row did not have); the ratios and sizes in the order of its
    rows (the sizes largest first, as the run does them); the physics rung, the ensemble size and the still water's
    seconds from the CSV's columns (--members' and --still-seconds' where a CSV written before those columns lacks
    them), the timed size from the bench rows."""
    recorded = csvfiles.recorded("spacing", args.from_csv)
    first = recorded[0]
    for key, option in (("members", "--members"), ("still_seconds", "--still-seconds")):
        if first.get(key, "") == "":
            log(f"{args.from_csv} does not record {option}; the table says {getattr(args, key):g} ({option})")
    args.rung = first["rung"]
    args.members = int(first.get("members") or args.members)
    args.still_seconds = float(first.get("still_seconds") or args.still_seconds)
    rows = [{k: NUMBERS[k](v) if k in NUMBERS else v for k, v in r.items() if v != "" and (k in NUMBERS or k in TEXT)}
            for r in recorded]
    physics = [r for r in rows if "bench_rung" not in r]
    bench_h = {r["h"] for r in rows if "bench_rung" in r}
    if bench_h:
        args.bench_h = bench_h.pop()
    ratios = list(dict.fromkeys(r["spacing_ratio"] for r in rows))
    mm_sizes = list(dict.fromkeys(r["h"] for r in physics if "front_max_error" in r or "front_failure" in r))
    still_sizes = list(dict.fromkeys(r["h"] for r in physics if "still_n" in r or "still_failure" in r))
    stamp, context = first["provenance"], {"cpu_model": first["cpu"], "cores": first["cores"]}
    write_table(args.readme, rows, ratios, mm_sizes, still_sizes, args, stamp, context)


def write_table(pages, *table_args):
    splice_or_print(pages, "spacing", table(*table_args), "The kernel-to-spacing ratio (make spacing)",
                    "study.spacing")


def table(rows, ratios, mm_sizes, still_sizes, args, stamp, context):
    bench_rungs = sorted({r["bench_rung"] for r in rows if "bench_rung" in r})
    head = ["R = h / spacing"]
    head += [f"dam-mm front, max error, h = {h:g}" for h in mm_sizes]
    head += [f"still: slope / (rho0 g), h = {h:g}" for h in still_sizes]
    head += [f"still: mean error / (rho0 g H), h = {h:g}" for h in still_sizes]
    head += [f"still: kinetic energy peak / end (J), h = {h:g}" for h in still_sizes]
    head += ["neighbours within h"] + [f"`{r}` ms/step (ns per particle-step), h = {args.bench_h:g}" for r in bench_rungs]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for ratio in ratios:
        phys = {r["h"]: r for r in rows if r["spacing_ratio"] == ratio and "bench_rung" not in r}
        timed = {r["bench_rung"]: r for r in rows if r["spacing_ratio"] == ratio and "bench_rung" in r}
        cells = [f"{ratio:g}"]
        def failed(row, what):  # "state check failed at step S (t = T): particle P, F = V (reason)..." in brief
            m = re.search(r"\(t = ([^)]*)\).*?\(([^)]*)\)", row.get(what, ""))
            return (f"check failed at t = {float(m.group(1)):.3g} s ({m.group(2)})" if m else
                    "failed" if row.get(what) else "")
        cells += [f"{100 * phys[h]['front_max_error']:.1f}%" if phys[h].get("front_max_error", "") != ""
                  else failed(phys[h], "front_failure") for h in mm_sizes]
        for key, fmt in (("still_slope_over_rho0_g", "{:.2f}"), ("still_mean_abs_error", "{:.2f}")):
            cells += [fmt.format(phys[h][key]) if key in phys[h] else failed(phys[h], "still_failure")
                      for h in still_sizes]
        cells += [f"{phys[h]['still_ke_peak_J']:.3g} / {phys[h]['still_ke_end_J']:.3g}" if "still_ke_end_J" in phys[h]
                  else failed(phys[h], "still_failure") for h in still_sizes]
        nb = next(iter(timed.values()))["neighbours_per_particle"] if timed else ""
        cells += [f"{nb:.1f}" if nb != "" else ""]
        cells += [f"{timed[r]['ms_per_step']:.3g} ({timed[r]['ns_per_particle_step']:.0f})" if r in timed else ""
                  for r in bench_rungs]
        lines.append("| " + " | ".join(cells) + " |")
    threads = {r["bench_rung"]: r["bench_threads"] for r in rows if "bench_rung" in r}
    lines.append("")
    lines.append(
        f"Physics by `{args.rung}` (dam-mm: ensembles of {args.members}, error of the mean over T = 0.8-2.6, the worse of "
        f"Martin & Moyce and Koshizuka & Oka; still: {args.still_seconds:g} s, fitted between 2h and H - 2h); cost by "
        f"sph_bench on the dam break from its initial lattice, median of 3, "
        + ", ".join(f"`{r}` on {t} thread{'s' if t > 1 else ''}" for r, t in sorted(threads.items()))
        + f"; {context.get('cpu_model', '').strip()} ({context.get('cores', '?')} cores), {stamp}. Every row is in the CSV.")
    return "\n".join(lines)


if __name__ == "__main__":
    main()
