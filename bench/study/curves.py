"""The curves table: NoState, Morton and Hilbert at sizes past the caches, times beside Cachegrind counts.

    python3 -m study.curves OUT/curves.json [--cachegrind OUT/curves_cachegrind/summary.csv] [--csv OUT/curves.csv]
                            [--readme PAGE ...]

curves.json is `make bench-curves` (sph_bench, one thread, medians of interleaved repetitions on the dam
warmed by SimdPar); the Cachegrind summary is `make cachegrind-curves` (study.cachegrind with the
report's Table I caches, set-up subtracted; the run starts from the dam at rest). Rows are matched by
rung and particle count; a size with no Cachegrind row shows "-" there. Writes the `curves` table and a
generated "In this run" paragraph: each curve against NoState at each size, in time and in LL misses.
"""
import os
import sys

from study import cli, csvfiles, gbench
from study.ab_tables import finish
from study.pages import add_pages_argument
from study.provenance import of_run as provenance

BYTES_PER_PARTICLE = 36  # the grid rungs' particle_t (variants/grids/particle.hpp): NoState keeps two grids of them
die = cli.failer("curves")


def cachegrind_rows(path):
    """(rung, n) -> the latest summary row; {} when there is no file."""
    if not path or not os.path.exists(path):
        return {}
    return {(row["rung"], int(row["n"])): row for row in csvfiles.read(path)}


def collect(json_path, cg_path):
    ctx, med = gbench.median_aggregates(json_path, "curves")
    cg = cachegrind_rows(cg_path)
    rows = []
    for name, b in med.items():
        rung, size, threads = name.split("/")
        if threads != "threads:1":
            continue
        n = int(b["n"])
        row = {"rung": rung, "h": float(size.split(":")[1]), "n": n,
               "particle_mb": 2 * n * BYTES_PER_PARTICLE / 1e6,
               "ms_per_step": gbench.ms_per_step(b),
               "bin_ms": 1e3 * b.get("s_per_step_bin", float("nan")),
               "density_ms": 1e3 * b.get("s_per_step_density", float("nan")),
               "force_ms": 1e3 * b.get("s_per_step_force", float("nan")),
               "core": int(b.get("core", -1))}
        c = cg.get((rung, n))
        for key in ("instructions_per_particle_step", "d1_misses_per_particle_step", "ll_misses_per_particle_step",
                    "d1_miss_rate", "ll_miss_rate"):
            row[key] = float(c[key]) if c else float("nan")
        row["cachegrind_commit"] = c["git_commit"] if c else ""
        row["provenance"] = provenance(ctx)
        rows.append(row)
    if not rows:
        die(f"{json_path} has no one-thread points")
    for row in rows:
        base = next((r for r in rows if r["rung"] == "nostate" and r["n"] == row["n"]), None)
        row["speedup_over_nostate"] = base["ms_per_step"] / row["ms_per_step"] if base else float("nan")
        row["ll_misses_over_nostate"] = (row["ll_misses_per_particle_step"] / base["ll_misses_per_particle_step"]
                                         if base and base["ll_misses_per_particle_step"] else float("nan"))
    order = {"nostate": 0, "morton": 1, "hilbert": 2, "hilbertwalk": 3}
    rows.sort(key=lambda r: (r["n"], order.get(r["rung"], 9), r["rung"]))
    return ctx, rows, cg


def fmt(value, spec):
    return "-" if value != value else format(value, spec)  # NaN: not measured


def lines_for(ctx, rows, cg, cg_path):
    out = ["| n | particles (MB, two grids) | rung | ms/step | x NoState | bin / density / force (ms) | "
           "instructions / particle-step | D1 misses / particle-step | LL misses / particle-step | LL misses x NoState |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        out.append(f"| {r['n']:,} | {r['particle_mb']:.1f} | `{r['rung']}` | {r['ms_per_step']:.2f} | "
                   f"{r['speedup_over_nostate']:.2f}x | {r['bin_ms']:.2f} / {r['density_ms']:.2f} / {r['force_ms']:.2f} | "
                   f"{fmt(r['instructions_per_particle_step'], '.0f')} | {fmt(r['d1_misses_per_particle_step'], '.2f')} | "
                   f"{fmt(r['ll_misses_per_particle_step'], '.3f')} | {fmt(r['ll_misses_over_nostate'], '.2f')} |")
    reps = ctx.get("repetitions", "the")
    cg_note = ""
    if cg:
        any_row = next(iter(cg.values()))
        cg_note = (f" Cachegrind: `make cachegrind-curves`, {any_row['steps']} steps from the dam at rest (set-up "
                   f"subtracted), caches {any_row['cache_geometry']}, commit `{any_row['git_commit']}`.")
    out.append("")
    out.append(f"Times: medians of {reps} interleaved repetitions of a {ctx.get('workload', '')}; one thread, pinned "
               f"to the faster core; `make bench-curves`; {provenance(ctx)}.{cg_note}")
    out.append("")
    out.append("In this run:")
    for n in sorted({r["n"] for r in rows}):
        parts = []
        for r in rows:
            if r["n"] != n or r["rung"] == "nostate":
                continue
            miss = ("" if r["ll_misses_over_nostate"] != r["ll_misses_over_nostate"]
                    else f", {r['ll_misses_over_nostate']:.2f}x NoState's LL misses")
            parts.append(f"`{r['rung']}` {r['speedup_over_nostate']:.2f}x NoState's speed{miss}")
        if parts:
            mb = next(r["particle_mb"] for r in rows if r["n"] == n)
            out.append(f"- n = {n:,} ({mb:.1f} MB of particles): " + "; ".join(parts) + ".")
    return out


def main():
    ap = cli.parser(__doc__)
    ap.add_argument("json", help="sph_bench JSON of make bench-curves")
    ap.add_argument("--cachegrind", help="summary.csv of make cachegrind-curves (optional)")
    ap.add_argument("--csv")
    add_pages_argument(ap)
    args = ap.parse_args()
    if not os.path.exists(args.json):
        die(f"{args.json} does not exist (make bench-curves writes it)")
    ctx, rows, cg = collect(args.json, args.cachegrind)
    if args.cachegrind and not cg:
        print(f"curves: no Cachegrind rows in {args.cachegrind} (run make cachegrind-curves); the table shows '-'",
              file=sys.stderr)
    finish(args, rows, lines_for(ctx, rows, cg, args.cachegrind), "curves", "Curves past the caches (make bench-curves)",
           "study.curves")


if __name__ == "__main__":
    main()
