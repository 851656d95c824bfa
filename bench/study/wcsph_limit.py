"""The wcsph model at the machine's limit: its list rungs against its reference rung, from `make sweep-wcsph`.

    python3 -m study.wcsph_limit results/wcsph_limit.json --cores results/wcsph_limit_cores.json \
        --probe results/wcsph_limit_probe.json --csv results/wcsph_limit.csv --readme docs/wcsph_limit.md

Reads sph_bench --physics=wcsph's JSON (medians) and its core calibration (as study.limit does), and the probe
(build/bin/sph_probe: the triad bandwidth and the core's measured FMA peak). Writes one CSV row per
rung x n x threads (rate, ns per particle-step and per neighbour, phases timed apart: the equation of state, the
walls, the fluid pass; neighbours within 2h, list slots, wall particles, rebuilds and bytes per particle, the gate's
errors, % of capacity, provenance) and the table wcsph-limit with its findings, each stated against this run's numbers.
"""
import sys

from study import csvfiles
from study.limit import efficiency, rate_table, read_run, with_measures
from study.pages import splice

PHASES = ["bin", "lists", "density", "walls", "force", "integrate", "check"]
PHASE_WORDS = {"bin": "sort", "lists": "lists", "density": "equation of state", "walls": "walls",
               "force": "fluid pass", "integrate": "integrate", "check": "check"}
TARGET, STRETCH = 20e6, 30e6
PRODUCTION_NS = (21, 25)  # the production CPU code: ns per neighbour per force evaluation
# Flops per listed slot in the fused pair kernel (variants/lists/wcsph_kernels.cpp, counted by hand: an FMA is two):
# distances and r2 5, 1/sqrt estimate and Newton step 6, r and q and 1 - q/2 4, (1 - q/2)^3 and m f and the mask 4,
# v_ij . r_ij 4, the viscosity's reciprocal and Newton step 7, its term and the pressure coefficient 5, the two force
# sums 4, the diffusion term and the density sum 7.
FLOPS_PER_SLOT = 46


def main():
    args, ctx, points, skipped, probes, cores = read_run(__doc__)
    before, after = cores["core_rates_before"], cores["core_rates_after"]
    rates = [(a + b) / 2 for a, b in zip(before, after)]
    one_core = ctx.get("one_thread_core", "any")
    capacity = sum(rates) / max(rates)
    bandwidth = max(p["triad_GBps"] for p in probes) * 1e9
    peaks = [p["fma_peak_GFLOPs"] for p in probes if "fma_peak_GFLOPs" in p]
    if not peaks:
        sys.exit(f"{args.probe}: no fma_peak_GFLOPs (the probe of an older build: rerun build/bin/sph_probe)")
    peak = max(peaks) * 1e9  # one core's measured float FMA peak

    order = ["wcsph", "wcsphsimd", "wcsphpar"]
    rungs = sorted({r for r, _, _ in points}, key=lambda r: order.index(r) if r in order else 99)
    sizes = sorted({n for _, _, n in points})
    one_thread = {(r, n): b for (r, t, n), b in points.items() if t == 1}
    prov = {k: ctx.get(k, "") for k in ("git_commit", "compiler", "flags", "host_name", "cpu_model", "date")}

    def ns_per_neighbour(b):
        return 1e9 / b["particle_steps_per_s"] / b["neighbours_per_particle"]

    def streamed_bytes(b):
        """Bytes a step moves per particle if no neighbour record stays in cache beyond its own group's reuse: the
        equation of state reads x, y, vx, vy, rho and writes the 32-byte record and p / rho^2 (56); the fluid pass
        reads the own fields (24), the length (4) and 2 bytes a slot of list, and writes ax, ay, drho (12); integrate
        reads and writes the leapfrog's streams and the density's (about 84). The neighbours' records are the lanes'
        own, read again: left out, as in study.limit's roof."""
        return 56 + 40 + 2 * b.get("slots_per_particle", 0) + 84

    cols = (["rung", "n", "wall_particles", "threads", "ns_per_particle_step", "M_particle_steps_per_s",
             "ns_per_neighbour", "x_wcsph", "pct_of_capacity", "neighbours_per_particle", "listed_per_particle",
             "slots_per_particle", "rebuilds_per_step", "bytes_per_particle", "list_bytes_per_particle"]
            + [f"{p}_ms_per_step" for p in PHASES]
            + ["gflops", "pct_of_fma_peak", "roof_M_particle_steps_per_s", "density_error", "acceleration_error",
               "core_rate", "capacity_rate", "core_rates_before", "core_rates_after", "one_thread_core",
               "simd_target", "triad_GBps"] + list(prov))
    rows = []
    for (r, t, n), b in sorted(points.items(), key=lambda kv: (rungs.index(kv[0][0]), kv[0][2], kv[0][1])):
        rate = b["particle_steps_per_s"]
        row = dict(prov, rung=r, n=n, threads=t, ns_per_particle_step=f"{1e9 / rate:.2f}",
                   M_particle_steps_per_s=f"{rate / 1e6:.2f}", ns_per_neighbour=f"{ns_per_neighbour(b):.3f}",
                   core_rates_before=" ".join(f"{x:.4g}" for x in before),
                   core_rates_after=" ".join(f"{x:.4g}" for x in after),
                   one_thread_core=int(b["core"]) if "core" in b else one_core,
                   simd_target=ctx.get("simd_target", ""), triad_GBps=f"{bandwidth / 1e9:.4g}",
                   roof_M_particle_steps_per_s=f"{bandwidth / streamed_bytes(b) / 1e6:.4g}")
        if ("wcsph", t, n) in points:
            row["x_wcsph"] = f"{rate / points[('wcsph', t, n)]['particle_steps_per_s']:.2f}"
        if t > 1 and (r, n) in one_thread:
            row["pct_of_capacity"] = f"{100 * efficiency(b, one_thread[(r, n)], capacity):.0f}"
        if "slots_per_particle" in b:
            gflops = FLOPS_PER_SLOT * b["slots_per_particle"] * rate / 1e9
            row["gflops"] = f"{gflops:.3g}"
            row["pct_of_fma_peak"] = f"{100 * gflops * 1e9 / (peak * t):.1f}"
        rows.append(with_measures(row, b, PHASES, (
            "wall_particles", "neighbours_per_particle", "listed_per_particle", "slots_per_particle",
            "rebuilds_per_step", "bytes_per_particle", "list_bytes_per_particle", "density_error",
            "acceleration_error", "core_rate", "capacity_rate")))
    csvfiles.write(args.csv, rows, cols)
    print(f"wrote {args.csv}")

    def extra(last):
        return [f"{ns_per_neighbour(last):.2f}",
                f"{last['slots_per_particle']:.1f}" if "slots_per_particle" in last else "-",
                f"{last['rebuilds_per_step']:.3f}" if "rebuilds_per_step" in last else "-",
                f"{last['bytes_per_particle']:.0f}" if "bytes_per_particle" in last else "-"]

    lines = rate_table(points, rungs, sizes, one_thread, capacity,
                       ["ns per neighbour", "slots per particle", "rebuilds per step", "bytes per particle"], extra)
    first = points[next(iter(points))]
    walls = {n: int(b["wall_particles"]) for (r, t, n), b in points.items() if "wall_particles" in b}
    lines.append("")
    lines.append(
        f"M particle-steps/s (n counts the fluid particles; the wall particles beside them: "
        f"{', '.join(f'{walls[n]:,} at n = {n:,}' for n in sizes if n in walls)}), median of "
        f"{ctx.get('repetitions', '?')} repetitions of a {first['steps_per_iteration']:.0f}-step window; one-thread "
        f"points pinned to the core that was faster just before each (`{one_core}`), parallel points on all "
        f"{len(rates)} cores with % of the machine's capacity (as in docs/limit.md: the parallel rate over the sum of "
        "the cores' rates measured just before it, against the one-thread rate over its core's). Columns after the "
        "rates, at the largest n: ns per particle-step over the neighbours within 2h, list slots the pair kernel "
        "walks per particle (padding included), list rebuilds per timed step, the rung's bytes per particle. "
        f"`{ctx.get('cpu_model', '?').strip()}`, SIMD target {ctx.get('simd_target', '?')}, commit "
        f"`{ctx.get('git_commit', '?')}`, {ctx.get('date', '')}; workload: {ctx.get('workload', '')}.")
    lines.append("")
    lines.extend(findings(points, rungs, sizes, one_thread, capacity, bandwidth, peak, ns_per_neighbour,
                          streamed_bytes))
    if skipped:
        lines += ["", "Skipped: " + "; ".join(f"{k}: {v}" for k, v in skipped.items())]
    if args.readme:
        splice(args.readme, "wcsph-limit", "\n".join(lines), "The wcsph model at the machine's limit",
               "study.wcsph_limit")


def findings(points, rungs, sizes, one_thread, capacity, bandwidth, peak, ns_per_neighbour, streamed_bytes):
    out = ["Against the targets, in this run:"]
    serial = {n: max((points[(r, 1, n)]["particle_steps_per_s"], r) for r in rungs
                     if (r, 1, n) in points and r != "wcsph") for n in sizes
              if any((r, 1, n) in points and r != "wcsph" for r in rungs)}
    cells = ", ".join(f"`{r}` {rate / 1e6:.1f} M/s ({1e9 / rate:.1f} ns, "
                      f"{ns_per_neighbour(points[(r, 1, n)]):.2f} ns per neighbour) at n = {n:,}"
                      for n, (rate, r) in serial.items())
    met = [n for n, (rate, _) in serial.items() if rate >= TARGET]
    stretch = [n for n, (rate, _) in serial.items() if rate >= STRETCH]
    out.append(f"- One thread, >= 20 M particle-steps/s (<= 50 ns) on the faster core, the dam in motion: {cells}; "
               + (f"met at n = {', '.join(f'{n:,}' for n in met)}" if met else "not met at any size")
               + (f"; the 30 M/s stretch met at n = {', '.join(f'{n:,}' for n in stretch)}." if stretch else
                  "; the 30 M/s stretch not met.")
               + f" Per neighbour that is {PRODUCTION_NS[0] / max(ns_per_neighbour(points[(r, 1, n)]) for n, (_, r) in serial.items()):.0f}"
               f"-{PRODUCTION_NS[1] / min(ns_per_neighbour(points[(r, 1, n)]) for n, (_, r) in serial.items()):.0f}x "
               f"less time than the production code's {PRODUCTION_NS[0]}-{PRODUCTION_NS[1]} ns.")
    ratios = [f"{rate / points[('wcsph', 1, n)]['particle_steps_per_s']:.1f}x at n = {n:,}"
              for n, (rate, _) in serial.items() if ("wcsph", 1, n) in points]
    if ratios:
        out.append("- Over the model's reference rung `wcsph` (a cell grid of 2h rebuilt every step, scalar), one "
                   "thread: " + ", ".join(ratios) + ".")
    for r in rungs:
        top = max(t for rr, t, _ in points if rr == r)
        if top == 1 or r == "wcsph":
            continue
        effs = [(n, 100 * efficiency(points[(r, top, n)], one_thread[(r, n)], capacity)) for n in sizes
                if (r, top, n) in points and (r, n) in one_thread]
        if effs:
            big = [e for n, e in effs if n >= 67600]
            out.append(f"- `{r}` on {top} threads, % of the capacity measured next to each timing: "
                       + ", ".join(f"{e:.0f}% at n = {n:,}" for n, e in effs) + "; "
                       + ("met" if big and min(big) >= 95 else "not met") + " (>= 95% at n >= 67,600).")
    for n, (rate, r) in serial.items():
        b = points[(r, 1, n)]
        total = sum(b.get("s_per_step_" + p, 0) for p in PHASES)
        split = ", ".join(f"{PHASE_WORDS[p]} {100 * b.get('s_per_step_' + p, 0) / total:.0f}%" for p in PHASES
                          if b.get("s_per_step_" + p, 0) > 5e-3 * total)
        gflops = FLOPS_PER_SLOT * b.get("slots_per_particle", 0) * rate
        roof = bandwidth / streamed_bytes(b)
        out.append(f"- `{r}` at n = {n:,}, one thread: phase split {split}; "
                   f"{b['neighbours_per_particle']:.1f} neighbours within 2h and "
                   f"{b.get('slots_per_particle', 0):.1f} list slots per particle, "
                   f"{b.get('rebuilds_per_step', 0):.3f} rebuilds per step, {b.get('bytes_per_particle', 0):.0f} "
                   f"bytes per particle; {gflops / 1e9:.1f} GFLOP/s at {FLOPS_PER_SLOT} flops a slot, "
                   f"{100 * gflops / peak:.0f}% of the core's FMA peak ({peak / 1e9:.0f} GFLOP/s), and "
                   f"{100 * rate / roof:.0f}% of the memory roof ({roof / 1e6:.0f} M/s = {bandwidth / 1e9:.1f} GB/s "
                   f"over {streamed_bytes(b):.0f} B per particle-step).")
    gated = [(n, r, points[(r, 1, n)]) for n, (_, r) in serial.items()]
    if gated:
        out.append("- Accuracy on the timed state (wcsph gate: the accelerations and density rates against the "
                   "double reference, relative to each particle's pair-term scale; tolerance 1e-4): "
                   + ", ".join(f"`{r}` {b['acceleration_error']:.2g} and {b['density_error']:.2g} at n = {n:,}"
                               for n, r, b in gated)
                   + (f"; the reference's own float build `wcsph` "
                      f"{max(points[('wcsph', 1, n)]['acceleration_error'] for n in sizes if ('wcsph', 1, n) in points):.2g}"
                      if any(("wcsph", 1, n) in points for n in sizes) else "") + ".")
    return out


if __name__ == "__main__":
    main()
