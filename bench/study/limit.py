"""The limit study: the neighbour-list family against NoState and ParBin, from `make sweep SWEEP=large`.

    python3 -m study.limit results/limit.json --probe results/limit_probe.json --cores results/limit_cores.json \
        --csv results/limit.csv --readme build/results/README.md

Reads sph_bench's JSON (medians), the bandwidth probe (build/bin/sph_probe, one JSON object per line, one
line per core) and the core calibration (sph_bench --calibrate's sidecar: each core's one-thread rate before
and after the timings). Writes one CSV row per rung x n x threads with rate, phases, list statistics,
errors, speedup over NoState, % of the machine's capacity, the probe's triad bandwidth and the provenance
of the run, and the limit table (marker limit-table) into the --readme pages. plots/limit.py draws the
figure from the CSV: every rung's rate against n with the targets (50 and 100 M particle-steps/s per core)
and the memory-bandwidth roof of the SIMD rungs' data layout.
"""
import json
import sys

from study import cli, csvfiles, gbench
from study.pages import add_pages_argument, splice

PHASES = ["bin", "lists", "density", "force", "integrate", "check"]
TARGET = 50e6


def load(path):
    """(context, {(rung, threads, n): the median entry}, {name: why skipped}); a run of one repetition has no
    median, its one entry stands for it."""
    data = gbench.read(path, "limit")
    points, skipped = {}, {}
    for b in data.get("benchmarks", []):
        if b.get("error_occurred"):
            skipped[b["name"]] = b.get("error_message", "")
            continue
        m = gbench.POINT.match(b["name"])
        if m and m["stat"] in (None, "median"):
            points[(m["rung"], int(m["threads"]), int(b["n"]))] = b
    return data.get("context", {}), points, skipped


def efficiency(par, one, capacity):
    """Parallel efficiency against the machine's capacity: the parallel rate over the capacity measured next to
    it (capacity_rate, the sum of the cores' calibrated rates), against the one-thread rate over the rate of the
    core it ran on (core_rate), both measured next to their own timings. Without those counters, the run's
    overall capacity ratio. 1.0 = the cores' whole capacity used."""
    if "capacity_rate" in par and "core_rate" in one:
        return (par["particle_steps_per_s"] / par["capacity_rate"]) / (one["particle_steps_per_s"] / one["core_rate"])
    return par["particle_steps_per_s"] / one["particle_steps_per_s"] / capacity


def bytes_per_particle_step(slots, wide=0.0):
    """Memory a SIMD-rung step streams per particle if nothing stays in cache (neighbours' records excepted: they
    are the lanes' own records, read again): density reads the lanes' 16-byte records, the list column (2 P: the
    16-bit offsets of a narrow group; a wide group's 4 bytes a slot count through `wide`) and its length and writes rho
    (24 + 2 P); force reads the records, rho, the length and the list and writes ax, ay (32 + 2 P); integrate-and-check
    reads nine streams and the build positions and writes six and the next step's records (84). The records'
    refresh after a rebuild is left out. P: list slots per particle, padding included; wide: the fraction of them
    in 32-bit columns (4 bytes a slot instead of 2)."""
    return 24 + 32 + 84 + 4 * slots * (1 + wide)


def list_slots(b):
    """Slots per particle the pair kernels walk: the measured count where the benchmark reports it, else the
    listed entries with sliced ELLPACK's padding estimated at 15%."""
    return b.get("slots_per_particle", 1.15 * b.get("listed_per_particle", 0))


def findings(points, rungs, sizes, one_thread, capacity, bandwidth, record_ns=None):
    """The targets of the limit study, each stated against this run's numbers (generated with the table, so
    a rerun cannot leave a sentence contradicting it)."""
    out = ["Against the targets, in this run:"]
    serial = [r for r in rungs if (r, 1, sizes[0]) in points]
    best = {}
    for n in sizes:
        cands = [(points[(r, 1, n)]["particle_steps_per_s"], r) for r in serial if (r, 1, n) in points]
        if cands:
            best[n] = max(cands)
    cells = ", ".join(f"{r} {rate / 1e6:.1f} M/s ({1e9 / rate:.1f} ns) at n = {n:,}" for n, (rate, r) in best.items())
    met = [n for n, (rate, _) in best.items() if rate >= TARGET]
    out.append(f"- One thread, >= 50 M particle-steps/s (<= 20 ns) on the faster core: fastest rung {cells}; "
               + (f"met at n = {', '.join(f'{n:,}' for n in met)}." if met else "not met at any size.")
               + f" {100 * max(r for r, _ in best.values()) / 100e6:.0f}% of 100 M/s at best.")
    ratios = [f"{best[n][0] / points[('nostate', 1, n)]['particle_steps_per_s']:.1f}x at n = {n:,}"
              for n in sizes if ("nostate", 1, n) in points and n in best]
    if ratios:
        out.append("- Over NoState (the report's best serial code), one thread: " + ", ".join(ratios) + ".")
    ladder = [("nostate", "verlet"), ("verlet", "soa"), ("soa", "gather"), ("gather", "simd"), ("simdpar", "rows")]
    for n in sizes:
        steps = []
        for parent, child in ladder:
            if (parent, 1, n) in points and (child, 1, n) in points:
                a, b = points[(parent, 1, n)], points[(child, 1, n)]
                # integrate and check are one group: the list family checks inside its integrate pass
                groups = {"rebuild": ("bin", "lists"), "density": ("density",), "force": ("force",),
                          "integrate and check": ("integrate", "check")}
                ms = {g: (1e3 * sum(a.get("s_per_step_" + p, 0) for p in ps),
                          1e3 * sum(b.get("s_per_step_" + p, 0) for p in ps)) for g, ps in groups.items()}
                phase = max(ms, key=lambda g: abs(ms[g][0] - ms[g][1]))
                steps.append(f"{child} x{b['particle_steps_per_s'] / a['particle_steps_per_s']:.2f} over {parent} "
                             f"(most in {phase}: {ms[phase][0]:.3g} to {ms[phase][1]:.3g} ms/step)")
        if steps and n in (sizes[1] if len(sizes) > 1 else sizes[0], sizes[-1]):
            out.append(f"- What each step bought at n = {n:,} (one thread): " + "; ".join(steps) + ".")
    par = [r for r in rungs if any(t > 1 for rr, t, _ in points if rr == r)]
    for r in par:
        top = max(t for rr, t, _ in points if rr == r)
        effs = []
        for n in sizes:
            if (r, top, n) in points and (r, n) in one_thread:
                par, one = points[(r, top, n)], one_thread[(r, n)]
                speedup = par["particle_steps_per_s"] / one["particle_steps_per_s"]
                ratio = par.get("capacity_rate", 0) / one["core_rate"] if "core_rate" in one else capacity
                effs.append((n, speedup, ratio, 100 * efficiency(par, one, capacity)))
        if effs:
            cells = ", ".join(f"x{sp:.2f} of a possible x{ratio:.2f} = {e:.0f}% at n = {n:,}" for n, sp, ratio, e in effs)
            big = [e for n, _, _, e in effs if n >= 67600]
            verdict = ("met" if big and min(big) >= 95 else "not met") + " (>= 95% at n >= 67,600)"
            out.append(f"- `{r}` on {top} threads, speedup over its own one-thread rate against the capacity measured "
                       f"next to each timing: {cells}; {verdict}.")
    for r in ("simd", "rows"):
        gated = [(n, points[(r, 1, n)]) for n in sizes if (r, 1, n) in points]
        gated = [(n, b) for n, b in gated if "naive_f64_acceleration_error" in b]
        if gated:
            cells = ", ".join(f"{b['acceleration_error']:.2g} against float Naive's "
                              f"{b['naive_f64_acceleration_error']:.2g} at n = {n:,}" for n, b in gated)
            out.append("- Accuracy on the timed state (f64 gate: error against the double-precision reference, "
                       f"acceleration relative to the pair-force scale): `{r}` {cells}; densities within "
                       f"{max(b['density_error'] for _, b in gated):.2g}.")
    for r in ("simd", "rows"):
        if (r, 1, sizes[-1]) not in points:
            continue
        b = points[(r, 1, sizes[-1])]
        total = sum(b.get("s_per_step_" + p, 0) for p in PHASES)
        split = ", ".join(f"{p} {100 * b.get('s_per_step_' + p, 0) / total:.0f}%" for p in PHASES
                          if b.get("s_per_step_" + p, 0) > 1e-3 * total)
        slots = list_slots(b)
        wide = b.get("wide_slot_fraction", 0.0)
        roof = bandwidth / bytes_per_particle_step(slots, wide)
        pct = 100 * b["particle_steps_per_s"] / roof
        pair_ns = 1e9 * (b.get("s_per_step_density", 0) + b.get("s_per_step_force", 0)) / b["n"] / slots
        fetch = (f", against {2 * record_ns:.2f} ns for the slot's two record loads alone (sph_probe)"
                 if record_ns else "")
        bound = (f"far below it, so memory bandwidth is not what bounds it: the pair kernels' instructions are "
                 f"({pair_ns:.2f} ns per list slot in density and force together{fetch})" if pct < 50 else
                 "close to it: memory bandwidth bounds it")
        out.append(f"- `{r}` at n = {sizes[-1]:,}, one thread: phase split {split} (the check runs inside integrate); "
                   f"{pct:.0f}% of the memory roof ({roof / 1e6:.0f} M/s = {bandwidth / 1e9:.1f} GB/s over "
                   f"{bytes_per_particle_step(slots, wide):.0f} B per particle-step at {slots:.1f} slots"
                   + (f", {100 * wide:.1f}% of them in 32-bit groups" if "wide_slot_fraction" in b else "")
                   + f"), {bound}.")
        if "bytes_per_particle" in b and r == "simd":
            lists = b.get("list_bytes_per_particle", 0)
            out.append(f"- Memory at n = {sizes[-1]:,}: {b['bytes_per_particle'] - lists:.0f} bytes per particle "
                       f"plus {lists:.0f} for the lists and their build buffers (target: <= 100 plus the lists).")
    return out


def with_measures(row, b, phases, counters):
    """A CSV row given a point's phases (ms per step) and those of its counters it has (4 significant digits)."""
    for p in phases:
        row[f"{p}_ms_per_step"] = f"{1e3 * b.get('s_per_step_' + p, 0):.4f}"
    for k in counters:
        if k in b:
            row[k] = f"{b[k]:.4g}"
    return row


def rate_table(points, rungs, sizes, one_thread, capacity, tail, extra):
    """The limit tables' rows: M particle-steps/s per rung (and thread count) and n, parallel points with % of
    capacity, then the columns `tail` filled by extra(the rung's point at its largest n)."""
    head = " | ".join(f"n = {n:,}" for n in sizes)
    lines = [f"| rung | {head} | " + " | ".join(tail) + " |", "|---" * (len(sizes) + 1 + len(tail)) + "|"]
    for r in rungs:
        for t in sorted({t for rr, t, _ in points if rr == r}):
            cells, last = [], None
            for n in sizes:
                b = points.get((r, t, n))
                if not b:
                    cells.append("-")
                    continue
                last = b
                cell = f"{b['particle_steps_per_s'] / 1e6:.1f}"
                if t > 1 and (r, n) in one_thread:
                    cell += f" ({100 * efficiency(b, one_thread[(r, n)], capacity):.0f}%)"
                cells.append(cell)
            label = f"`{r}`" + (f", {t} threads" if t > 1 else "")
            lines.append(f"| {label} | " + " | ".join(cells) + " | " + " | ".join(extra(last) if last else
                                                                                ["-"] * len(tail)) + " |")
    return lines


def read_run(doc):
    """A limit study's command line (JSON --probe --cores --csv --readme) and what it names: (args, context,
    points, skipped, probes, cores)."""
    ap = cli.parser(doc)
    ap.add_argument("json")
    ap.add_argument("--probe", required=True)
    ap.add_argument("--cores", required=True)
    ap.add_argument("--csv", required=True)
    add_pages_argument(ap)
    args = ap.parse_args()
    ctx, points, skipped = load(args.json)
    if not points:
        sys.exit(f"{args.json}: no median results in it")
    with open(args.probe) as f:
        probes = [json.loads(line) for line in f if line.strip()]
    with open(args.cores) as f:
        cores = json.load(f)
    return args, ctx, points, skipped, probes, cores


def main():
    args, ctx, points, skipped, probes, cores = read_run(__doc__)
    before, after = cores["core_rates_before"], cores["core_rates_after"]
    rates = [(a + b) / 2 for a, b in zip(before, after)]
    one_core = ctx.get("one_thread_core", "any")
    capacity = sum(rates) / max(rates) if one_core in ("fastest", "any") else sum(rates) / rates[int(one_core)]
    bandwidth = max(p["triad_GBps"] for p in probes) * 1e9
    # the figure's roof: the SIMD layout's most bytes per particle-step over the sizes (longest padded lists)
    roof_bytes = max((bytes_per_particle_step(list_slots(b), b.get("wide_slot_fraction", 0.0))
                      for (r, t, n), b in points.items() if r == "simd" and "listed_per_particle" in b), default=None)
    record_ns = min((p["load_ns_per_record"] for p in probes if "load_ns_per_record" in p), default=None)

    rungs = []
    for r, _, _ in points:
        if r not in rungs:
            rungs.append(r)
    order = ["nostate", "parbin", "verlet", "soa", "gather", "simd", "simdpar", "rows"]
    rungs.sort(key=lambda r: order.index(r) if r in order else 99)
    sizes = sorted({n for _, _, n in points})
    nostate = {n: b for (r, t, n), b in points.items() if r == "nostate" and t == 1}
    one_thread = {(r, n): b for (r, t, n), b in points.items() if t == 1}

    prov = {k: ctx.get(k, "") for k in ("git_commit", "compiler", "flags", "host_name", "cpu_model", "date")}
    cols = ["rung", "n", "threads", "ns_per_particle_step", "M_particle_steps_per_s", "x_nostate",
            "pct_of_capacity", "neighbours_per_particle", "grid_candidates_per_particle"] + [f"{p}_ms_per_step" for p in PHASES] + [
            "listed_per_particle", "slots_per_particle", "wide_slot_fraction", "rebuilds_per_step", "bytes_per_particle", "list_bytes_per_particle", "density_error",
            "acceleration_error", "naive_f64_acceleration_error", "core_rate", "capacity_rate", "core_rates_before", "core_rates_after", "one_thread_core", "simd_target", "triad_GBps", "roof_bytes_per_particle_step",
            "roof_M_particle_steps_per_s"] + list(prov)
    rows = []
    for (r, t, n), b in sorted(points.items(), key=lambda kv: (rungs.index(kv[0][0]), kv[0][2], kv[0][1])):
        rate = b["particle_steps_per_s"]
        row = dict(prov, rung=r, n=n, threads=t, ns_per_particle_step=f"{1e9 / rate:.2f}",
                   M_particle_steps_per_s=f"{rate / 1e6:.2f}",
                   core_rates_before=" ".join(f"{x:.4g}" for x in before),
                   core_rates_after=" ".join(f"{x:.4g}" for x in after),
                   one_thread_core=int(b["core"]) if "core" in b else one_core,
                   simd_target=ctx.get("simd_target", ""), triad_GBps=f"{bandwidth / 1e9:.4g}",
                   roof_bytes_per_particle_step=f"{roof_bytes:.0f}" if roof_bytes else "",
                   roof_M_particle_steps_per_s=f"{bandwidth / roof_bytes / 1e6:.4g}" if roof_bytes else "")
        if n in nostate:
            row["x_nostate"] = f"{rate / nostate[n]['particle_steps_per_s']:.2f}"
        if t > 1 and (r, n) in one_thread:
            row["pct_of_capacity"] = f"{100 * efficiency(b, one_thread[(r, n)], capacity):.0f}"
        rows.append(with_measures(row, b, PHASES, (
            "listed_per_particle", "slots_per_particle", "wide_slot_fraction", "rebuilds_per_step", "bytes_per_particle",
            "list_bytes_per_particle", "density_error", "acceleration_error", "naive_f64_acceleration_error",
            "neighbours_per_particle", "grid_candidates_per_particle", "core_rate", "capacity_rate")))
    csvfiles.write(args.csv, rows, cols)
    print(f"wrote {args.csv}")

    # The table: M particle-steps/s per rung and n (one thread on the faster core; parallel rungs also on
    # every core, with % of capacity).
    def extra(last):
        candidates = last.get("listed_per_particle", last.get("grid_candidates_per_particle", 0))
        per_pair = 1e9 / last["particle_steps_per_s"] / max(last.get("neighbours_per_particle", 1), 1e-9)
        return [f"{candidates:.1f}", f"{per_pair:.1f}",
                f"{last['rebuilds_per_step']:.3f}" if "rebuilds_per_step" in last else "-",
                f"{last['bytes_per_particle']:.0f}" if "bytes_per_particle" in last else "-"]

    lines = rate_table(points, rungs, sizes, one_thread, capacity,
                       ["candidates per particle", "ns per pair", "rebuilds per step", "bytes per particle"], extra)
    best = max(((b["particle_steps_per_s"], r, n) for (r, t, n), b in points.items() if t == 1))
    lines.append("")
    lines.append(
        f"M particle-steps/s, median of {ctx.get('repetitions', '?')} repetitions of a "
        f"{points[next(iter(points))]['steps_per_iteration']:.0f}-step window; one-thread points pinned to the core "
        f"that was faster just before each (`{one_core}`), parallel points on all {len(rates)} cores with % of the "
        "machine's capacity: the parallel rate over the sum of the cores' one-thread rates measured just before it, "
        "against the one-thread rate over its core's rate measured just before it (NoState, h = 0.01, pinned). "
        f"Cores at the start and end of the run: {', '.join(f'{x / 1e6:.1f}' for x in before)} and "
        f"{', '.join(f'{x / 1e6:.1f}' for x in after)} M/s. "
        f"Columns after the rates at the largest n: candidates per particle (list entries for the list rungs, "
        f"the half-shell's tested pairs for NoState and ParBin; each pair counted for both particles) against "
        f"{min(points.items(), key=lambda kv: kv[0][2])[1].get('neighbours_per_particle', 0):.1f} neighbours within h per "
        f"particle at n = {sizes[0]:,}; ns per pair is ns per particle-step over neighbours within h. Best one-thread rate: `{best[1]}` {best[0] / 1e6:.1f} M/s at n = {best[2]:,}. "
        f"Triad bandwidth {bandwidth / 1e9:.1f} GB/s. `{ctx.get('cpu_model', '?').strip()}`, SIMD target "
        f"{ctx.get('simd_target', '?')}, commit `{ctx.get('git_commit', '?')}`, {ctx.get('date', '')}; "
        f"workload: {ctx.get('workload', '')}.")
    lines.append("")
    lines.extend(findings(points, rungs, sizes, one_thread, capacity, bandwidth, record_ns))
    if skipped:
        lines.append("")
        lines.append("Skipped: " + "; ".join(f"{k}: {v}" for k, v in skipped.items()))
    if args.readme:
        splice(args.readme, "limit", "\n".join(lines), "The limit study (make sweep SWEEP=large)", "study.limit")


if __name__ == "__main__":
    main()
