"""The box-size table (report section IX: "sweep over ... to find the ideal box size"): time per step against the
box side s (in units of the rung's search radius: h for the grid rungs, R = (1 + skin) h for the list build).

    python3 -m study.boxsize OUT/boxsize_1.json OUT/boxsize_1.5.json ... [--csv OUT/boxsize.csv] [--readme PAGE ...]

Each JSON is one `sph_bench --box-scale=S` run (make bench-boxsize): the same warmed state at every S (the
warm-up runs at S = 1). Writes one row per rung, size and S (ms/step, its phases, the half-shell's candidates
per particle for the grid rungs) and the `boxsize` table: ms/step at each S relative to S = 1, the best S per
rung and size, and a generated "In this run" line.
"""
from study import cli, gbench
from study.ab_tables import finish
from study.pages import add_pages_argument
from study.provenance import of_run as provenance

NOISE = 1.03  # a gain below 3% is inside this shared machine's spread between runs (docs/ladder.md)
die = cli.failer("boxsize")


def collect(paths):
    rows, ctx = [], {}
    for path in paths:
        ctx, med = gbench.median_aggregates(path, "boxsize")
        if "box_scale" not in ctx:
            die(f"{path} has no box_scale in its context (was it written by sph_bench --box-scale?)")
        scale = float(ctx["box_scale"])
        for name, b in med.items():
            rung, size, threads = name.split("/")
            if threads != "threads:1":
                continue
            rows.append({"rung": rung, "h": float(size.split(":")[1]), "n": int(b["n"]), "box_scale": scale,
                         "ms_per_step": gbench.ms_per_step(b),
                         "bin_ms": 1e3 * b.get("s_per_step_bin", 0.0),
                         "lists_ms": 1e3 * b.get("s_per_step_lists", 0.0),
                         "density_ms": 1e3 * b.get("s_per_step_density", 0.0),
                         "force_ms": 1e3 * b.get("s_per_step_force", 0.0),
                         "grid_candidates_per_particle": b.get("grid_candidates_per_particle", float("nan")),
                         "rebuilds_per_step": b.get("rebuilds_per_step", 0.0),
                         "listed_per_particle": b.get("listed_per_particle", 0.0),
                         "core": int(b.get("core", -1)), "provenance": provenance(ctx)})
    if not rows:
        die("no one-thread points in " + ", ".join(paths))
    scales = sorted({r["box_scale"] for r in rows})
    if 1.0 not in scales:
        die("the runs need one at --box-scale=1 (the baseline every ratio is against)")
    for r in rows:
        base = next((b for b in rows if b["rung"] == r["rung"] and b["n"] == r["n"] and b["box_scale"] == 1.0), None)
        r["over_scale_1"] = r["ms_per_step"] / base["ms_per_step"] if base else float("nan")
    first = ["nostate", "morton", "hilbert"]  # the grid rungs first, in ladder order; then the rest by name
    rows.sort(key=lambda r: (first.index(r["rung"]) if r["rung"] in first else len(first), r["rung"], r["n"],
                             r["box_scale"]))
    return ctx, rows, scales


def table(ctx, rows, scales):
    out = ["| rung | n | ms/step at s = 1 | " + " | ".join(f"s = {s:g}" for s in scales) + " | best s | what grows (s = 1 -> "
           f"{scales[-1]:g}) |", "|---|---|---|" + "---|" * len(scales) + "---|---|"]
    best_lines = []
    for key in dict.fromkeys((r["rung"], r["n"]) for r in rows):
        these = {r["box_scale"]: r for r in rows if (r["rung"], r["n"]) == key}
        best = min(these.values(), key=lambda r: r["ms_per_step"])
        cells = []
        for s in scales:
            r = these.get(s)
            cell = "-" if r is None else f"{r['over_scale_1']:.2f}"
            cells.append(f"**{cell}**" if r is best else cell)
        lo, hi = these.get(scales[0]), these.get(scales[-1])
        if lo and hi:
            if lo["listed_per_particle"] > 0:  # a list rung: the box side only changes its list build
                grows = f"list build {lo['lists_ms']:.3f} -> {hi['lists_ms']:.3f} ms/step"
            else:
                grows = (f"candidates {lo['grid_candidates_per_particle']:.1f} -> "
                         f"{hi['grid_candidates_per_particle']:.1f} per particle; density + force "
                         f"{lo['density_ms'] + lo['force_ms']:.2f} -> {hi['density_ms'] + hi['force_ms']:.2f} ms")
        else:
            grows = "-"
        base = these.get(1.0)
        out.append(f"| `{key[0]}` | {key[1]:,} | {base['ms_per_step']:.3f} | " + " | ".join(cells) +
                   f" | {best['box_scale']:g} | {grows} |")
        gain = base["ms_per_step"] / best["ms_per_step"]
        near = gain < NOISE  # the best by less than this machine's run-to-run spread: no better than s = 1
        best_lines.append(f"`{key[0]}` at n = {key[1]:,}: s = {best['box_scale']:g}"
                          + ("" if best is base else f" ({gain:.3f}x over s = 1{', within the noise' if near else ''})"))
    out.append("")
    out.append(f"ms/step at each box side s (in units of the search radius) over ms/step at s = 1, the best in bold; "
               f"medians of {ctx.get('repetitions', 'the')} interleaved repetitions, one thread pinned to the faster "
               f"core, the same warmed state at every s ({ctx.get('workload', '')}); `make bench-boxsize`; "
               f"{provenance(ctx)}.")
    out.append("")
    out.append("Best box side in this run: " + "; ".join(best_lines) + ".")
    return out


def main():
    ap = cli.parser(__doc__)
    ap.add_argument("json", nargs="+", help="sph_bench JSON, one per --box-scale")
    ap.add_argument("--csv")
    add_pages_argument(ap)
    args = ap.parse_args()
    ctx, rows, scales = collect(args.json)
    finish(args, rows, table(ctx, rows, scales), "boxsize", "Box size (make bench-boxsize)", "study.boxsize")


if __name__ == "__main__":
    main()
