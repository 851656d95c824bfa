"""The eviction-queue study (`make bench-evict`): Evict's re-grid period K and box margin M against NoState.

    python3 -m study.evict BUILD --sizes 0.005,0.0025 --every 1,2,5,10,20,50 --margins 0.1,0.3,0.5 [--reps 5]
                           [--window 100] [--slowest 4] [--warm-seconds 0.1] --out OUT --csv OUT/evict.csv
                           [--readme PAGE ...]
    python3 -m study.evict --table OUT/evict_K*_M*.json --csv OUT/evict.csv [--readme PAGE ...]   (tables only)

For every margin, K in increasing order, one sph_bench run (--rungs=nostate,evict, the dam warmed as sph_bench
warms it, interleaved repetitions) writes OUT/evict_K<k>_M<m>.json; NoState is timed in the same run, so each
speedup is a ratio of medians measured side by side. The window is --window steps, a multiple of every K, so
a window holds window / K re-grids as a long run would, the first of them untimed: each repetition loads the warm
state, which builds the grid outside the timing (NoState's window likewise holds window binnings, the first
untimed; the re-grids per step column counts only the timed ones). The report's design has every box check every evicted
particle, O(list x n) per pair pass, so a long list makes a step very slow: once Evict is more than --slowest
times slower than NoState at a size and margin, the larger K at that size and margin are not run (a row says so).

The table (marker evict-table): per point ms/step of both, speedup, the binning phase (NoState's reshuffle;
Evict's eviction check and its re-grids) against the pair passes (density + force), the eviction list's mean
length per step and the fraction of particles it holds, and re-grids per step.
"""
import os
import re
import sys

from study import cli, csvfiles, gbench, runner
from study.pages import add_pages_argument, splice

NAME = re.compile(r"^(?P<rung>[a-z0-9_]+)/h:(?P<h>[0-9.e-]+)/threads:1(?:/real_time)?$")  # a run name
log = cli.logger("evict")


def points(path):
    """{(rung, h): benchmark entry} from one sph_bench JSON: the medians, or the single repetition."""
    data = gbench.read(path, "evict")
    medians, singles = {}, {}
    for b in data.get("benchmarks", []):
        m = NAME.match(b.get("run_name", b["name"]))
        if not m or b.get("error_occurred"):
            continue
        key = (m["rung"], float(m["h"]))
        if b.get("aggregate_name") == "median":
            medians[key] = b
        elif b.get("run_type", "iteration") == "iteration":
            singles.setdefault(key, b)
    return data.get("context", {}), medians or singles


def rows_of(path):
    ctx, pts = points(path)
    every, margin = int(ctx["evict_every"]), float(ctx["evict_margin"])
    out = []
    for (rung, h), e in sorted(pts.items()):
        a = pts.get(("nostate", h))
        if rung != "evict" or not a:
            continue
        n = int(e["n"])
        listed = e.get("evicted_per_step", 0.0)
        out.append({"h": h, "n": n, "margin": margin, "every": every, "nostate_ms_per_step": gbench.ms_per_step(a),
                    "evict_ms_per_step": gbench.ms_per_step(e), "speedup": gbench.ms_per_step(a) / gbench.ms_per_step(e),
                    "nostate_bin_us": 1e6 * a["s_per_step_bin"], "evict_bin_us": 1e6 * e["s_per_step_bin"],
                    "nostate_pairs_us": 1e6 * (a["s_per_step_density"] + a["s_per_step_force"]),
                    "evict_pairs_us": 1e6 * (e["s_per_step_density"] + e["s_per_step_force"]),
                    "mean_list": listed, "evicted_fraction": listed / n,
                    "evictions_per_step": e.get("evictions_per_step", 0.0),
                    "regrids_per_step": e.get("regrids_per_step", 0.0),
                    "repetitions": ctx.get("repetitions", "1"), "git_commit": ctx.get("git_commit", ""),
                    "cpu": ctx.get("cpu_model", "").strip(), "date": ctx.get("date", ""), "skipped": ""})
    return out


def run(args):
    sizes = [float(s) for s in args.sizes.split(",")]
    every = sorted(int(k) for k in args.every.split(","))
    margins = [float(m) for m in args.margins.split(",")]
    os.makedirs(args.out, exist_ok=True)
    rows = []
    for m in margins:
        stopped = {}  # h -> why larger K are not run
        for k in every:
            run_sizes = [h for h in sizes if h not in stopped]
            for h in sizes:
                if h in stopped:
                    rows.append({"h": h, "margin": m, "every": k, "skipped": stopped[h]})
            if not run_sizes:
                continue
            path = os.path.join(args.out, f"evict_K{k}_M{m:g}.json")
            flags = ["--rungs=nostate,evict", "--sizes=" + ",".join(f"{h:g}" for h in run_sizes),
                     f"--evict-every={k}", f"--evict-margin={m:g}", f"--window={args.window}",
                     f"--warm-seconds={args.warm_seconds:g}", f"--benchmark_repetitions={args.reps}",
                     "--benchmark_report_aggregates_only=true", "--benchmark_min_time=0.2",
                     "--benchmark_enable_random_interleaving=true", f"--benchmark_context=repetitions={args.reps}"]
            log(f"K = {k}, M = {m:g}, h = {','.join(f'{h:g}' for h in run_sizes)}")
            runner.bench(args.build, flags, path, "evict")
            for r in rows_of(path):
                rows.append(r)
                if r["speedup"] < 1 / args.slowest:
                    stopped[r["h"]] = (f"not run: at K = {k} Evict was already {1 / r['speedup']:.1f}x slower than "
                                       f"NoState (over the --slowest limit of {args.slowest:g}x)")
    return rows


def table(rows):
    done = [r for r in rows if not r["skipped"]]
    if not done:
        sys.exit("evict: error: nothing to tabulate")
    lines = ["| h | n | M (x h) | K | NoState ms/step | Evict ms/step | speedup | bin (us) NoState / Evict | "
             "density + force (us) NoState / Evict | mean list | evicted | re-grids per step |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    n_of = {r["h"]: r["n"] for r in done}
    for r in sorted(rows, key=lambda r: (-r["h"], r["margin"], r["every"])):
        if r["skipped"]:
            lines.append(f"| {r['h']:g} | {n_of.get(r['h'], '')} | {r['margin']:g} | {r['every']} | "
                         f"{r['skipped']} | | | | | | | |")
            continue
        lines.append(f"| {r['h']:g} | {r['n']} | {r['margin']:g} | {r['every']} | {r['nostate_ms_per_step']:.3f} | "
                     f"{r['evict_ms_per_step']:.3f} | {r['speedup']:.2f}x | {r['nostate_bin_us']:.0f} / "
                     f"{r['evict_bin_us']:.0f} | {r['nostate_pairs_us']:.0f} / {r['evict_pairs_us']:.0f} | "
                     f"{r['mean_list']:.1f} | {100 * r['evicted_fraction']:.2f}% | {r['regrids_per_step']:.3f} |")
    best = max(done, key=lambda r: r["speedup"])
    first = done[0]
    lines.append("")
    lines.append(f"Best point in this run: h = {best['h']:g}, M = {best['margin']:g}, K = {best['every']}, "
                 f"{best['speedup']:.2f}x NoState. Medians of {first['repetitions']} interleaved repetitions of a "
                 f"window of steps (a multiple of every K) on the dam warmed as sph_bench warms it, one thread, "
                 f"`make bench-evict`; mean list: evicted particles per step, averaged over the window; {first['cpu']}, "
                 f"commit `{first['git_commit']}`, {first['date']}.")
    return "\n".join(lines)


def main():
    ap = cli.parser(__doc__)
    ap.add_argument("build", nargs="?", help="the build directory (its bin/sph_bench runs the points)")
    ap.add_argument("--sizes", default="0.005,0.0025")
    ap.add_argument("--every", default="1,2,5,10,20,50")
    ap.add_argument("--margins", default="0.1,0.3,0.5")
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument("--window", type=int, default=100)
    ap.add_argument("--warm-seconds", type=float, default=0.1)
    ap.add_argument("--slowest", type=float, default=4.0)
    ap.add_argument("--out", help="where the JSON of each run goes")
    ap.add_argument("--table", nargs="+", metavar="JSON", help="tabulate these runs instead of running")
    ap.add_argument("--csv", required=True)
    add_pages_argument(ap)
    args = ap.parse_args()
    if not args.table:  # refuse a bad study before any run (exit 2)
        try:
            every = [int(k) for k in args.every.split(",")]
            margins = [float(m) for m in args.margins.split(",")]
            sizes = [float(h) for h in args.sizes.split(",")]
        except ValueError as e:
            ap.error(f"--every, --margins and --sizes take comma-separated numbers ({e})")
        if args.reps < 1 or args.window < 1 or not args.slowest > 0 or not sizes:
            ap.error("--reps and --window must be >= 1, --slowest > 0")
        for k in every:
            if not 1 <= k <= args.window or args.window % k:
                ap.error(f"--every got {k}: each K must be >= 1 and divide --window {args.window}")
        for m in margins:
            if not 0 <= m <= 2:
                ap.error(f"--margins got {m:g}: accepted 0 <= M <= 2 (fractions of h)")
    if args.table:
        rows = [r for path in sorted(args.table) for r in rows_of(path)]
    elif args.build and args.out:
        rows = run(args)
    else:
        ap.error("give BUILD and --out to run the study, or --table JSON ... to tabulate")
    fields = list(next(r for r in rows if not r["skipped"]).keys()) if any(not r["skipped"] for r in rows) else []
    if not fields:
        sys.exit("evict: error: nothing to tabulate")
    csvfiles.write(args.csv, rows, fields, restval="")
    print(f"wrote {args.csv}")
    text = table(rows)
    if args.readme:
        splice(args.readme, "evict", text, "Eviction queue against re-gridding every step (make bench-evict)",
               "study.evict")
    else:
        print(text)


if __name__ == "__main__":
    main()
