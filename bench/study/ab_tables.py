"""Side-by-side tables from Google Benchmark JSON: one thing against another, measured interleaved.

    python3 -m study.ab_tables physics results/physics_cost.json [--csv results/physics_cost.csv] [--readme PAGE ...]
    python3 -m study.ab_tables bbox results/bbox_dam-mm.json results/bbox_dam.json [--csv results/bbox.csv]
                                [--readme PAGE ...]
    python3 -m study.ab_tables kdtree results/kdtree_dam.json results/kdtree_dam-mm.json results/kdtree_leaf_8.json ...
                                [--csv results/kdtree.csv] [--readme PAGE ...]
    python3 -m study.ab_tables rounds BEFORE_1.json BEFORE_2.json ... --after AFTER_1.json AFTER_2.json ... --name NAME
                                [--csv FILE] [--readme PAGE ...]
    python3 -m study.ab_tables repeats RUN_1.json RUN_2.json ... --name NAME [--csv FILE] [--readme PAGE ...]

physics: the force pass with and without the viscosity term, the integration with and without walls
(bench/bench_physics.cpp). bbox: BBox against NoState per scene and size (sph_bench --scene=...). kdtree: every
rung of each file against NoState measured in the same file, per scene, leaf size (sph_bench --leaf-size) and size,
with the phase split and the rung's own candidate pairs per particle. rounds: two builds of sph_bench run in
interleaved rounds (before 1, after 1, before 2, ...): per rung, size and thread count, the median over the rounds
of each round's median rate and phase times, before against after (table NAME). repeats: one build run again and
again with --calibrate: per rung, size and parallel thread count, each run's % of the machine's capacity and their
median and range (table NAME), for how far one reading of that figure can be trusted on this machine.
Medians of the repetitions; ratios are of medians measured in the same run.
"""
import statistics
import sys

from study import cli, csvfiles, gbench
from study.limit import efficiency
from study.pages import add_pages_argument, splice
from study.provenance import of_run as provenance


def medians(path):
    """The file's context and its median aggregates by run name."""
    return gbench.median_aggregates(path, "ab_tables")


def physics(args):
    ctx, med = medians(args.json[0])
    sizes = sorted({float(name.split("h:")[1]) for name in med}, reverse=True)
    rows = []
    for h in sizes:
        def t(kind):
            b = med.get(f"{kind}/h:{h:g}")
            return (b["real_time"], b["n"]) if b else (float("nan"), 0)
        (v, n), (i, _), (w, _), (nw, _) = (t("force_pass/viscous"), t("force_pass/inviscid"), t("integrate/walls"),
                                           t("integrate/no_walls"))
        rows.append({"h": h, "n": int(n), "force_viscous_us": v, "force_inviscid_us": i, "viscous_over_inviscid": v / i,
                     "integrate_walls_us": w, "integrate_no_walls_us": nw, "walls_over_no_walls": w / nw,
                     "provenance": provenance(ctx)})
    lines = ["| h | n | force pass, viscous (us) | inviscid (us) | viscous / inviscid | integrate, walls (us) | "
             "no walls (us) | walls / no walls |", "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['h']} | {r['n']} | {r['force_viscous_us']:.0f} | {r['force_inviscid_us']:.0f} | "
                     f"{r['viscous_over_inviscid']:.2f} | {r['integrate_walls_us']:.1f} | "
                     f"{r['integrate_no_walls_us']:.1f} | {r['walls_over_no_walls']:.2f} |")
    lines.append("")
    lines.append(f"Medians of {ctx.get('repetitions', 'the')} interleaved repetitions, one thread, `make bench-physics`; "
                 f"{provenance(ctx)}.")
    finish(args, rows, lines, "physics", "What viscosity and walls cost (make bench-physics)")


def bbox(args):
    rows = []
    ctx = {}
    for path in args.json:
        ctx, med = medians(path)
        scene = ctx.get("scene", path)
        sizes = sorted({name.split("/")[1] for name in med if name.startswith("nostate/")},
                       key=lambda s: -float(s.split(":")[1]))
        for size in sizes:
            a, b = med.get(f"nostate/{size}/threads:1"), med.get(f"bbox/{size}/threads:1")
            if not a or not b:
                continue
            row = {"scene": scene, "h": float(size.split(":")[1]), "n": int(a["n"]),
                   "nostate_ms_per_step": gbench.ms_per_step(a), "bbox_ms_per_step": gbench.ms_per_step(b),
                   "speedup": a["real_time"] / b["real_time"], "provenance": provenance(ctx)}
            for phase in ("bin", "density", "force"):
                row[f"nostate_{phase}_us"] = a[f"s_per_step_{phase}"] * 1e6
                row[f"bbox_{phase}_us"] = b[f"s_per_step_{phase}"] * 1e6
            rows.append(row)
    lines = ["| scene | h | n | NoState ms/step | BBox ms/step | speedup | bin (us) NoState / BBox | "
             "density (us) | force (us) |", "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['scene']} | {r['h']} | {r['n']} | {r['nostate_ms_per_step']:.3f} | "
                     f"{r['bbox_ms_per_step']:.3f} | {r['speedup']:.2f}x | {r['nostate_bin_us']:.0f} / "
                     f"{r['bbox_bin_us']:.0f} | {r['nostate_density_us']:.0f} / {r['bbox_density_us']:.0f} | "
                     f"{r['nostate_force_us']:.0f} / {r['bbox_force_us']:.0f} |")
    lines.append("")
    lines.append(f"Medians of {ctx.get('repetitions', 'the')} interleaved repetitions of a 10-step window after 0.1 s "
                 f"of fall, one thread, `make bench-bbox`; {provenance(ctx)}.")
    finish(args, rows, lines, "bbox", "BBox against NoState (make bench-bbox)")


def against_baseline(args, baseline="nostate"):
    """Every rung of each JSON against `baseline` at the same size in the same file: one row per rung."""
    rows = []
    ctx = {}
    for path in args.json:
        ctx, med = medians(path)
        scene, leaf = ctx.get("scene", path), ctx.get("leaf_size", "")
        sizes = sorted({name.split("/")[1] for name in med if name.startswith(f"{baseline}/")},
                       key=lambda s: -float(s.split(":")[1]))
        rungs = [baseline] + sorted({name.split("/")[0] for name in med} - {baseline})  # the baseline first
        for size in sizes:
            base = med.get(f"{baseline}/{size}/threads:1")
            for rung in rungs:
                b = med.get(f"{rung}/{size}/threads:1")
                if not base or not b:
                    continue
                row = {"scene": scene, "leaf_size": leaf, "h": float(size.split(":")[1]), "n": int(b["n"]),
                       "rung": rung, "ms_per_step": gbench.ms_per_step(b),
                       "speedup_over_" + baseline: base["real_time"] / b["real_time"]}
                for phase in ("bin", "density", "force"):
                    row[f"{phase}_us"] = b[f"s_per_step_{phase}"] * 1e6
                row["candidates_per_particle"] = b.get("candidates_per_particle", float("nan"))
                row["neighbours_per_particle"] = b.get("neighbours_per_particle", float("nan"))
                row["provenance"] = provenance(ctx)
                rows.append(row)
    return rows, ctx


def kdtree(args):
    rows, ctx = against_baseline(args)
    lines = ["| scene | leaf size | h | n | rung | ms/step | speedup over NoState | bin (us) | density (us) | "
             "force (us) | candidates per particle (within h) |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        leaf = r["leaf_size"] if r["rung"] == "kdtree" else ""
        lines.append(f"| {r['scene']} | {leaf} | {r['h']} | {r['n']} | `{r['rung']}` | {r['ms_per_step']:.3f} | "
                     f"{r['speedup_over_nostate']:.2f}x | {r['bin_us']:.0f} | {r['density_us']:.0f} | "
                     f"{r['force_us']:.0f} | {r['candidates_per_particle']:.1f} ({r['neighbours_per_particle']:.1f}) |")
    lines.append("")
    lines.append(f"Medians of {ctx.get('repetitions', 'the')} interleaved repetitions of a 10-step window after 0.1 s "
                 "of fall, one thread, `make bench-kdtree`; candidates: the pairs the rung's traversal tests, counted for "
                 f"both particles, on the window's first state (within h: the pairs that interact); {provenance(ctx)}.")
    finish(args, rows, lines, "kdtree", "KdTree against NoState and BBox (make bench-kdtree)")


def point_key(b):
    return b["run_name"].split("/")[0], int(b["n"]), int(b["threads"])


def capacity_pct(b, points):
    """A parallel point's % of the machine's capacity (study.limit's reading): its rate over the capacity
    measured next to it, against its rung's one-thread rate over that point's core rate, from the same file (points:
    the file's medians by point_key); NaN for one-thread points and files without --calibrate."""
    rung, n, threads = point_key(b)
    one = points.get((rung, n, 1))
    if threads == 1 or one is None or "capacity_rate" not in b or "core_rate" not in one:
        return float("nan")
    return 100 * efficiency(b, one, capacity=None)  # with both counters present it never uses the run's ratio


def repeats(args):
    if not args.name:
        sys.exit("study.ab_tables repeats: error: give --name (the table's markers in the page)")
    runs = {}  # point -> [(% of capacity, one-thread M/s, parallel M/s)] in the order of the files
    ctx = None
    for path in args.json:
        ctx, med = medians(path)
        points = {point_key(b): b for b in med.values()}
        for key, b in points.items():
            pct = capacity_pct(b, points)
            if pct == pct:
                one = points[(key[0], key[1], 1)]
                runs.setdefault(key, []).append((pct, one["particle_steps_per_s"] / 1e6, b["particle_steps_per_s"] / 1e6))
    if not runs:
        sys.exit("study.ab_tables repeats: error: no parallel point with its one-thread point and a calibration "
                 "(run sph_bench with --calibrate and both thread counts)")
    rows = []
    lines = ["| n, rung, threads | runs | % of capacity, each run | median | range | M/s, 1 thread / parallel (median) |",
             "|---|---|---|---|---|---|"]
    for key in sorted(runs, key=lambda k: (k[2], k[0], k[1])):
        rung, n, threads = key
        pcts = [r[0] for r in runs[key]]
        one, par = statistics.median(r[1] for r in runs[key]), statistics.median(r[2] for r in runs[key])
        rows.append({"rung": rung, "n": n, "threads": threads, "runs": len(pcts),
                     "pct_of_capacity_each": " ".join(f"{p:.1f}" for p in pcts),
                     "pct_of_capacity_median": statistics.median(pcts), "pct_of_capacity_min": min(pcts),
                     "pct_of_capacity_max": max(pcts), "one_thread_M_per_s_median": one,
                     "parallel_M_per_s_median": par})
        lines.append(f"| {n:,}, {rung}, {threads} | {len(pcts)} | {' / '.join(f'{p:.0f}' for p in pcts)} | "
                     f"{statistics.median(pcts):.0f}% | {min(pcts):.0f}-{max(pcts):.0f}% | {one:.1f} / {par:.1f} |")
    lines.append("")
    lines.append(f"Each run's % of capacity as study.limit reads it (the parallel rate over the capacity measured "
                 f"next to it, against the one-thread rate over its core's rate), from {len(args.json)} runs of the "
                 f"same build in the order they ran; {provenance(ctx)} (the last file's context).")
    finish(args, rows, lines, args.name, f"repeated runs ({args.name})")


def rounds(args):
    if not args.after or not args.name:
        sys.exit("study.ab_tables rounds: error: give the before files, then --after with the after files, and --name")
    phases = ["lists", "density", "force", "integrate", "bin"]

    def collect(paths):
        per_point = {}
        ctx = None
        for path in paths:
            ctx, med = medians(path)
            points = {point_key(b): b for b in med.values()}
            for key, b in points.items():
                per_point.setdefault(key, []).append([b["particle_steps_per_s"] / 1e6] + [
                    b.get(f"s_per_step_{p}", 0.0) * 1e6 for p in phases] + [capacity_pct(b, points)])
        return ctx, {k: [statistics.median(col) for col in zip(*v)] + [len(v)] for k, v in per_point.items()}

    _, before = collect(args.json)
    ctx, after = collect(args.after)
    keys = sorted(set(before) & set(after), key=lambda k: (k[2], k[0], k[1]))
    if not keys:
        sys.exit("study.ab_tables rounds: error: the before and after files share no rung, size and thread count")
    rows = []
    pct = len(phases) + 1  # the column of the % of capacity
    with_capacity = any(v[pct] == v[pct] for v in list(before.values()) + list(after.values()))
    lines = ["| n, rung, threads | M/s before | M/s after | ratio | " + ("% of capacity | " if with_capacity else "") +
             " | ".join(phases) + " |", "|---|---|---|---|" + ("---|" if with_capacity else "") + "---|" * len(phases)]
    for key in keys:
        b, a = before[key], after[key]
        rung, n, threads = key
        row = {"rung": rung, "n": n, "threads": threads, "rounds": min(b[-1], a[-1]), "M_per_s_before": b[0],
               "M_per_s_after": a[0], "ratio": a[0] / b[0]}
        for i, p in enumerate(phases, start=1):
            row[f"{p}_us_before"], row[f"{p}_us_after"] = b[i], a[i]
        row["pct_of_capacity_before"], row["pct_of_capacity_after"] = b[pct], a[pct]
        rows.append(row)
        capacity = ""
        if with_capacity:
            capacity = (f"{b[pct]:.0f} -> {a[pct]:.0f} | " if b[pct] == b[pct] and a[pct] == a[pct] else "| ")
        lines.append(f"| {n:,}, {rung}, {threads} | {b[0]:.1f} | {a[0]:.1f} | x{a[0] / b[0]:.2f} | {capacity}" +
                     " | ".join(f"{b[i]:.0f} -> {a[i]:.0f}" for i in range(1, len(phases) + 1)) + " |")
    lines.append("")
    lines.append(f"Medians over {rows[0]['rounds']} interleaved rounds of each round's median, microseconds per step "
                 f"for the phases" + (", % of capacity as study.limit reads it (each round's parallel rate over "
                                      "the capacity measured next to it, against the one-thread rate over its core's "
                                      "rate)" if with_capacity else "") +
                 f"; {provenance(ctx)} (the after files' context; the commit is the checkout's at run "
                 "time, not the binary's).")
    finish(args, rows, lines, args.name, f"before against after ({args.name})")


def finish(args, rows, lines, name, heading, by=None):
    """rows to args.csv (if given), the table `lines` into args.readme's pages (else to stdout); by: the script
    named in the splice's messages (default this one)."""
    by = by or f"study.ab_tables {name}"
    if not rows:
        sys.exit(f"{by}: error: nothing to tabulate")
    if args.csv:
        csvfiles.write(args.csv, rows)
        print(f"wrote {args.csv}")
    text = "\n".join(lines)
    if args.readme:
        splice(args.readme, name, text, heading, by)
    else:
        print(text)


def main():
    ap = cli.parser(__doc__)
    ap.add_argument("what", choices=["physics", "bbox", "kdtree", "rounds", "repeats"])
    ap.add_argument("json", nargs="+")
    ap.add_argument("--after", nargs="+", help="rounds: the after files, in the order they ran")
    ap.add_argument("--name", help="rounds, repeats: the table's name (its markers in the page)")
    ap.add_argument("--csv")
    add_pages_argument(ap)
    args = ap.parse_args()
    {"physics": physics, "bbox": bbox, "kdtree": kdtree, "rounds": rounds, "repeats": repeats}[args.what](args)


if __name__ == "__main__":
    main()
