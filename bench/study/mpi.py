"""Strong and weak scaling of the MPI rung, and a cost model for a cluster: `make sweep-mpi`.

    python3 -m study.mpi BUILD [--sizes 0.0025,0.00125,0.000625] [--ranks 1,2,3,4] [--weak-h 0.0025]
                               [--particle-steps 2e7] [--reps 3] [--csv build/results/mpi.csv] [--readme PAGE ...]
    python3 -m study.mpi BUILD --from-csv results/mpi.csv --readme PAGE ...   # the tables again, no runs

Every point runs `mpirun -np R sph-mpi` with one OpenMP thread per rank (pure MPI), on the dam break from
its initial lattice, dt = 1e-4 min(1, h / 0.01) (the ladder's scaling of the step), for about
--particle-steps particle-steps, writing its first and last frame (so rank 0's gather and write are in the
output phase). Beside each size, the single-process twin IdOrder on 1 and 2 threads and sph-mpi on one
rank with 2 threads (hybrid) run the same workload. Rank 0's --json gives the step split: compute (bin,
lists, density, force, integrate, check), halo (the ghosts' exchange every step, including the wait for the
slower rank), migrate (at list rebuilds) and output; and the decomposition: ghosts, bytes sent.

- strong scaling: each --sizes h at every --ranks count;
- weak scaling: particles per rank fixed at --weak-h's count (h / sqrt(R) at R ranks);
- the model (written out in the page): per rank and step, compute c n / P, plus the halo exchanges, with
  this machine's measured c and ghost count per slab edge, and an assumed cluster network.

This VM has 2 cores: beyond 2 ranks the ranks share cores (oversubscribed); those rows say so.
Medians of --reps runs, interleaved (every configuration once, then again).
"""
import math
import os
import platform
import shutil
import statistics
import subprocess
import tempfile

from study import cli, csvfiles, provenance, runner
from study.pages import add_pages_argument, splice

COMPUTE = ["bin", "lists", "density", "force", "integrate", "check"]
GHOST_BYTES_PER_STEP = 20  # a ghost's x, y, vx, vy before the density pass and rho before the force pass
# The cluster the model assumes (a typical InfiniBand HDR / 100 GbE fabric): per message, and per byte.
LATENCY_S = 1.5e-6
BANDWIDTH_B_PER_S = 12.5e9
MODEL_RANKS = [8, 16, 32, 64, 128, 256, 1024, 4096]
MODEL_N_PER_RANK = [1e4, 1e5, 1e6]
log = cli.logger("mpi")
die = cli.failer("mpi", 2)


def floats(text, what):
    try:
        values = [float(s) for s in text.split(",") if s]
    except ValueError:
        die(f"{what} takes comma-separated numbers, got '{text}'")
    if not values:
        die(f"{what} is empty")
    return values


def dt_for(h):
    return 1e-4 * min(1.0, h / 0.01)


def estimated_n(h):
    """About the dam break's count at size h (a lattice h / 1.3 apart over 0.5 x 0.5), to size the runs."""
    return (0.5 * 1.3 / h) ** 2


def run(cmd, env):
    r = subprocess.run(cmd, capture_output=True, text=True, env=env)
    if r.returncode != 0:
        err = r.stderr.strip()
        die(f"{' '.join(cmd)} failed (exit {r.returncode}): " + (err if len(err) < 1500 else err[:900] + " ... "
                                                                   + err[-500:]))
    try:
        return runner.summary(r.stdout)
    except (ValueError, IndexError):
        die(f"{' '.join(cmd)} printed no JSON summary: {r.stdout[-300:]}")


def point(build, kind, ranks, threads, h, steps, out, mpirun):
    """One run; returns its JSON summary. kind: mpi (sph-mpi under mpirun), twin (sph-idorder) or simdpar (what
    the twin's identity order costs: the same arithmetic, lists in memory order)."""
    args = ["-s", f"{h:g}", "-t", f"{dt_for(h):g}", "-F", str(steps), "-f", "2", "-o", out, "--json"]
    env = dict(os.environ, OMP_NUM_THREADS=str(threads), OMP_WAIT_POLICY="passive")
    if kind in ("twin", "simdpar"):
        return run([runner.exe(build, "sph-idorder" if kind == "twin" else "sph-simdpar")] + args, env)
    cmd = mpirun + ["-np", str(ranks), "-x", f"OMP_NUM_THREADS={threads}", "-x", "OMP_WAIT_POLICY=passive"]
    if ranks * threads > (os.cpu_count() or 1):
        cmd += ["--oversubscribe", "--bind-to", "none", "--mca", "mpi_yield_when_idle", "1"]
    elif threads > 1:
        cmd += ["--bind-to", "none"]  # a rank's threads need more than the one core Open MPI would bind it to
    return run(cmd + [runner.exe(build, "sph-mpi")] + args, env)


def median_run(runs):
    """The median run's split (by wall time) and its decomposition."""
    runs = sorted(runs, key=lambda s: s["wall_s"])
    m = runs[len(runs) // 2]
    steps = m["steps"]
    ph = m["phases_s"]
    row = {"n": m["n"], "steps": steps, "wall_s": statistics.median(s["wall_s"] for s in runs),
           "ms_per_step": 1e3 * statistics.median(s["wall_s"] for s in runs) / steps,
           "compute_ms": 1e3 * sum(ph.get(p, 0) for p in COMPUTE) / steps,
           "halo_ms": 1e3 * ph.get("halo", 0) / steps, "migrate_ms": 1e3 * ph.get("migrate", 0) / steps,
           "output_ms": 1e3 * ph.get("output", 0) / steps, "reps": len(runs)}
    row["M_particle_steps_per_s"] = m["n"] * steps / row["wall_s"] / 1e6
    d = m.get("counters", {})  # the MPI rung's (Simulation::counters): its decomposition and traffic
    if "ghosts" in d:
        row.update({"ghosts": d["ghosts"],
                    "bytes_per_step": (d["halo_bytes_total"] + d["migrate_bytes_total"]) / steps,
                    "rebuilds": d["rebuilds_total"], "imbalance": d["imbalance"]})
    return row


def model(rows, h_model):
    """Step time and efficiency at MODEL_RANKS for MODEL_N_PER_RANK, from the measured compute rate (one rank)
    and ghosts per slab edge (two ranks) at h_model's size. Returns (rows, assumptions)."""
    # The MPI rung's own rows (kind "mpi"): the first one-rank row of the size would be SimdPar's, whose compute rate
    # is not the rung the model projects (41.7 against sph-mpi's 47.2 ns at 270,400 in results/mpi.csv).
    def mpi_row(ranks):
        return next(r for r in rows if r["study"] == "strong" and r["kind"] == "mpi" and r["h"] == h_model
                    and r["ranks"] == ranks and r["threads"] == 1)
    one, two = mpi_row(1), mpi_row(2)
    c = one["compute_ms"] * 1e-3 / one["n"]  # seconds per particle-step on one core
    # Two ranks have one edge, each side holding its neighbour's band: ghosts = 2 bands. A band is one column of
    # the list grid, the full water height: it grows as sqrt(n) (the column is R wide, R ~ h ~ 1 / sqrt(n)).
    band_per_sqrt_n = two["ghosts"] / 2 / math.sqrt(two["n"])
    out = []
    for n_rank in MODEL_N_PER_RANK:
        for p in MODEL_RANKS:
            n = n_rank * p
            band = band_per_sqrt_n * math.sqrt(n)
            compute = c * n_rank
            # Two halo exchanges per step, each rank sending one band to each of its two neighbours and
            # receiving two; plus the check's and the skin rule's allreduce (log2 P latencies).
            wire = 2 * 2 * band * (GHOST_BYTES_PER_STEP / 2) / BANDWIDTH_B_PER_S
            allreduce = math.log2(p) * LATENCY_S
            as_built = compute + 2 * (2 * (p - 1) * LATENCY_S) + wire + allreduce  # all-to-all counts + data
            neighbours = compute + 2 * (2 * 2 * LATENCY_S) + wire + allreduce      # two neighbours only
            # A slab is whole columns, at least one: the water spans n / band columns, so past that many ranks slabs
            # cannot be cut at all, and close to it every rank's two ghost bands rival its own particles.
            out.append({"n_per_rank": n_rank, "ranks": p, "n": n, "ghosts_per_rank": 2 * band,
                        "compute_us": 1e6 * compute, "as_built_us": 1e6 * as_built, "neighbour_us": 1e6 * neighbours,
                        "efficiency_as_built": compute / as_built, "efficiency_neighbour": compute / neighbours,
                        "columns_per_rank": n / band / p})
    return out, {"c_ns": 1e9 * c, "band_per_sqrt_n": band_per_sqrt_n, "h": h_model, "n": one["n"]}


def smallest_n_per_rank(c, band_per_sqrt_n, p, efficiency):
    """The fewest particles per rank at which neighbour-only exchanges keep `efficiency` at p ranks (bisection on
    log n; the model's efficiency rises with n per rank)."""
    def eff(n_rank):
        band = band_per_sqrt_n * math.sqrt(n_rank * p)
        wire = 2 * 2 * band * (GHOST_BYTES_PER_STEP / 2) / BANDWIDTH_B_PER_S
        compute = c * n_rank
        return compute / (compute + 2 * (2 * 2 * LATENCY_S) + wire + math.log2(p) * LATENCY_S)
    lo, hi = 1.0, 1e9
    for _ in range(100):
        mid = math.sqrt(lo * hi)
        if eff(mid) >= efficiency:
            hi = mid
        else:
            lo = mid
    return hi


def crossover(c, band_per_sqrt_n, p, neighbour_only):
    """n per rank where the halo (latency and wire) equals the compute at p ranks (bisection on log n)."""
    def halo(n_rank):
        band = band_per_sqrt_n * math.sqrt(n_rank * p)
        latency = 2 * (2 * 2 if neighbour_only else 2 * (p - 1)) * LATENCY_S + math.log2(p) * LATENCY_S
        return latency + 2 * 2 * band * (GHOST_BYTES_PER_STEP / 2) / BANDWIDTH_B_PER_S
    lo, hi = 1.0, 1e9
    for _ in range(100):
        mid = math.sqrt(lo * hi)
        if c * mid > halo(mid):
            hi = mid
        else:
            lo = mid
    return hi


def findings(rows, cores):
    """The sentences the page's analysis rests on, from this run's rows (so a rerun cannot contradict them)."""
    def find(study, kind, ranks, threads, n=None, h=None):
        return next((r for r in rows if r["study"] == study and r["kind"] == kind and r["ranks"] == ranks
                     and r["threads"] == threads and (h is None or r["h"] == h)), None)
    out = []
    for h in dict.fromkeys(r["h"] for r in rows if r["study"] == "strong"):
        one, two = find("strong", "mpi", 1, 1, h=h), find("strong", "mpi", 2, 1, h=h)
        twin1, twin2 = find("strong", "twin", 1, 1, h=h), find("strong", "twin", 1, 2, h=h)
        if not (one and two and twin1 and twin2):
            continue
        out.append(f"- n = {one['n']:,}: 2 ranks run {one['ms_per_step'] / two['ms_per_step']:.2f}x one rank's rate and "
                   f"{twin2['ms_per_step'] / two['ms_per_step']:.2f}x the twin IdOrder's on 2 threads; the halo is "
                   f"{100 * two['halo_ms'] / two['ms_per_step']:.1f}% of the 2-rank step "
                   f"({two['bytes_per_step'] / 1e3:.0f} KB sent per step); one rank is "
                   f"{one['ms_per_step'] / twin1['ms_per_step']:.2f}x slower than IdOrder on 1 thread (output "
                   f"{one['output_ms']:.2g} against {twin1['output_ms']:.2g} ms/step, compute {one['compute_ms']:.3g} "
                   f"against {twin1['compute_ms']:.3g}).")
    weak = {r["ranks"]: r for r in rows if r["study"] == "weak"}
    if 1 in weak and 2 in weak:
        out.append(f"- Weak scaling: at 2 ranks, {weak[2]['n']:,} particles, {weak[1]['ms_per_step'] / weak[2]['ms_per_step']:.2f} "
                   f"of one rank's step time ({weak[1]['n']:,} particles): efficiency on the machine's {cores} cores.")
    over = [r for r in rows if r["kind"] == "mpi" and r["ranks"] > cores and r["study"] == "strong"]
    if over:
        worst = max(over, key=lambda r: r["halo_ms"] / r["ms_per_step"])
        out.append(f"- Beyond {cores} ranks the ranks share the cores: the halo, which includes waiting for a "
                   f"descheduled rank, grows to {100 * worst['halo_ms'] / worst['ms_per_step']:.0f}% of the step "
                   f"({worst['ranks']} ranks, n = {worst['n']:,}).")
    return out


def tables(rows, model_rows, assumptions, stamp, machine, cores):
    def label(r):
        what = {"mpi": f"{r['ranks']} rank{'s' if r['ranks'] > 1 else ''} x {r['threads']} thread{'s' if r['threads'] > 1 else ''}",
                "twin": f"IdOrder, {r['threads']} thread{'s' if r['threads'] > 1 else ''}",
                "simdpar": f"SimdPar, {r['threads']} thread{'s' if r['threads'] > 1 else ''}"}[r["kind"]]
        return what + (" (oversubscribed)" if r["ranks"] * r["threads"] > cores else "")

    lines = []
    for study, title in (("strong", "Strong scaling"), ("weak", "Weak scaling")):
        lines += [f"**{title}** " + ("(fixed n)" if study == "strong" else "(particles per rank fixed)") + ":", "",
                  "| n | run | ms/step | M particle-steps/s | x 1 rank | compute | halo | migrate | output (ms/step) "
                  "| ghosts | KB sent/step |",
                  "|---|---|---|---|---|---|---|---|---|---|---|"]
        for r in [r for r in rows if r["study"] == study]:
            base = next((b for b in rows if b["study"] == study and b["kind"] == "mpi" and b["ranks"] == 1
                         and b["threads"] == 1 and (b["h"] == r["h"] if study == "strong" else True)), None)
            if study == "strong":
                speedup = f"{base['ms_per_step'] / r['ms_per_step']:.2f}x" if base else ""
            else:  # weak: efficiency = time at 1 rank / time at R ranks
                speedup = f"{base['ms_per_step'] / r['ms_per_step']:.2f} (efficiency)" if base else ""
            lines.append(
                f"| {r['n']:,} | {label(r)} | {r['ms_per_step']:.3g} | {r['M_particle_steps_per_s']:.1f} | {speedup} | "
                f"{r['compute_ms']:.3g} | {r['halo_ms']:.3g} | {r['migrate_ms']:.3g} | {r['output_ms']:.3g} | "
                f"{r.get('ghosts', '') if r['kind'] == 'mpi' else ''} | "
                f"{(r['bytes_per_step'] / 1e3):.1f} |" if r["kind"] == "mpi" else
                f"| {r['n']:,} | {label(r)} | {r['ms_per_step']:.3g} | {r['M_particle_steps_per_s']:.1f} | {speedup} | "
                f"{r['compute_ms']:.3g} | | | {r['output_ms']:.3g} | | |")
        lines.append("")
    lines.append(f"Rank 0's phases, medians of {rows[0]['reps']} runs; the halo column includes the wait for the slower "
                 f"rank. {machine} ({cores} cores), {stamp}. Every row is in the CSV.")
    lines += ["", "In this run:"] + findings(rows, cores)
    scaling = "\n".join(lines)

    c, band = assumptions["c_ns"] * 1e-9, assumptions["band_per_sqrt_n"]
    head = "| n per rank | " + " | ".join(f"{p} ranks" for p in MODEL_RANKS) + " |"
    m = [f"Projected parallel efficiency (compute / step time) on a cluster, with all-to-all exchanges (the rung "
         f"before 2026-12-24) / neighbour-only ones (as built now):", "", head, "|---|" + "---|" * len(MODEL_RANKS)]
    for n_rank in MODEL_N_PER_RANK:
        cells = []
        for p in MODEL_RANKS:
            r = next(x for x in model_rows if x["n_per_rank"] == n_rank and x["ranks"] == p)
            if r["columns_per_rank"] < 1:
                cells.append("no slab")
            else:
                cells.append(f"{100 * r['efficiency_as_built']:.0f}% / {100 * r['efficiency_neighbour']:.0f}%")
        lines_ = f"| {n_rank:,.0f} | " + " | ".join(cells) + " |"
        m.append(lines_)
    m.append("")
    cross = ", ".join(f"{p} ranks: {crossover(c, band, p, False):,.0f} / {crossover(c, band, p, True):,.0f}"
                      for p in (8, 64, 256))
    m.append(f"The halo exchange takes as long as the compute below these particles per rank (all-to-all / "
             f"neighbour-only): {cross}.")
    m.append("")
    def cell(n_rank, p):
        return next(x for x in model_rows if x["n_per_rank"] == n_rank and x["ranks"] == p)
    def slab(n_rank, p):
        r = cell(n_rank, p)
        return f"{r['columns_per_rank']:.1f} columns a slab, {r['ghosts_per_rank'] / n_rank:.2f} ghosts per own particle"
    # A slab of whole columns needs columns / P = sqrt(n_rank) / (band sqrt(P)) >= 1: P <= n_rank / band^2.
    last = ", ".join(f"{n_rank / band ** 2:,.0f} ranks at {n_rank:,.0f} per rank" for n_rank in (1e4, 1e5))
    least = ", ".join(f"{p:,} ranks: {smallest_n_per_rank(c, band, p, 0.9):,.0f}" for p in (256, 1024, 4096))
    m.append(f"What limits slabs is their width, not the exchanges. At 4,096 ranks: {slab(1e5, 4096)} at 100,000 "
             f"particles per rank, {slab(1e4, 4096)} at 10,000. Slabs run out (fewer columns of water than ranks; "
             f"\"no slab\" in the table) past {last}. The fewest particles per rank that keep 90% with neighbour-only "
             f"exchanges: {least}. So slabs suffice up to {1e4 / band ** 2:,.0f} ranks at 10,000 particles per rank, and "
             f"past that need a 2-D cut (blocks of columns and rows), whose ghosts per rank fall as the square root of "
             f"its particles.")
    m.append("")
    m.append(f"Measured here (h = {assumptions['h']:g}, n = {assumptions['n']:,}): compute c = "
             f"{assumptions['c_ns']:.1f} ns per particle-step on one core (one rank); a slab edge's band holds "
             f"{band:.3f} sqrt(n) particles (ghosts at 2 ranks / 2). Assumed network: latency "
             f"{1e6 * LATENCY_S:g} us per message, {BANDWIDTH_B_PER_S / 1e9:g} GB/s per link; "
             f"{GHOST_BYTES_PER_STEP} bytes per ghost per step. {stamp}.")
    return scaling, "\n".join(m)


def retable(args):
    """--from-csv: the tables of a recorded sweep, with its own provenance."""
    def read(path):
        try:
            return csvfiles.read(path)
        except OSError as e:
            die(f"{path}: {e.strerror}")
    rows = read(args.from_csv)
    if not rows:
        die(f"{args.from_csv}: no rows")
    for r in rows:
        for k in ("ranks", "threads", "n", "steps", "reps"):
            r[k] = int(r[k])
        for k in ("h", "ms_per_step", "compute_ms", "halo_ms", "migrate_ms", "output_ms", "M_particle_steps_per_s"):
            r[k] = float(r[k])
        r["bytes_per_step"] = float(r["bytes_per_step"]) if r["bytes_per_step"] else 0.0
        r["ghosts"] = int(r["ghosts"]) if r["ghosts"] else ""
    # The model again from the measured rows, as the sweep computes it (its _model.csv is the same numbers).
    sizes = sorted({r["h"] for r in rows if r["study"] == "strong"}, reverse=True)
    model_rows, assumptions = model(rows, sizes[len(sizes) // 2])
    scaling, projection = tables(rows, model_rows, assumptions, rows[0]["provenance"], rows[0]["cpu"],
                                 int(rows[0]["cores"]))
    if args.readme:
        splice(args.readme, "mpi", scaling, "MPI: strong and weak scaling (make sweep-mpi)", "study.mpi")
        splice(args.readme, "mpi-model", projection, "MPI: the cost model's projection", "study.mpi")


def main():
    ap = cli.parser(__doc__)
    ap.add_argument("build")
    ap.add_argument("--sizes", default="0.0025,0.00125,0.000625", help="h of the strong-scaling sizes")
    ap.add_argument("--ranks", default="1,2,3,4")
    ap.add_argument("--weak-h", type=float, default=0.0025, help="h at one rank of the weak-scaling series")
    ap.add_argument("--particle-steps", type=float, default=2e7, help="about this many per run")
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--csv", default="build/results/mpi.csv")
    ap.add_argument("--model-csv", default=None, help="default: the CSV's name with _model")
    ap.add_argument("--from-csv", metavar="CSV", help="rebuild the tables from a sweep's CSV (and its _model.csv), "
                                                      "running nothing")
    add_pages_argument(ap)
    args = ap.parse_args()
    if args.from_csv:
        return retable(args)
    sizes = floats(args.sizes, "--sizes")
    try:
        ranks = [int(r) for r in args.ranks.split(",") if r]
    except ValueError:
        die(f"--ranks takes comma-separated integers, got '{args.ranks}'")
    if not ranks or min(ranks) < 1 or 1 not in ranks or 2 not in ranks:
        die("--ranks must include 1 and 2 (the speedups and the model are measured against them)")
    if any(not 0 < h <= 0.1 for h in sizes + [args.weak_h]):
        die("sizes must be in (0, 0.1]")
    if args.reps < 1:
        die("--reps must be at least 1")
    absent = runner.missing(args.build, ["sph-mpi", "sph-idorder", "sph-simdpar"])
    if absent:
        die(f"{absent} not found (build first)")
    if not shutil.which("mpirun"):
        die("mpirun not found (scripts/deps.sh installs openmpi-bin)")
    mpirun = ["mpirun"] + (["--allow-run-as-root"] if os.geteuid() == 0 else [])
    cores = os.cpu_count() or 1
    stamp = provenance.stamp()
    machine = provenance.cpu_model(default=platform.processor())

    configs = []  # (study, kind, ranks, threads, h)
    for h in sizes:
        configs += [("strong", "simdpar", 1, 1, h), ("strong", "simdpar", 1, 2, h)]
        configs += [("strong", "twin", 1, 1, h), ("strong", "twin", 1, 2, h), ("strong", "mpi", 1, 2, h)]
        configs += [("strong", "mpi", r, 1, h) for r in ranks]
    configs += [("weak", "mpi", r, 1, args.weak_h / math.sqrt(r)) for r in ranks]
    configs = list(dict.fromkeys(configs))
    results = {c: [] for c in configs}
    with tempfile.TemporaryDirectory(prefix="sph-mpi-") as tmp:
        for rep in range(args.reps):
            for i, c in enumerate(configs):
                study, kind, r, t, h = c
                steps = max(10, int(args.particle_steps / estimated_n(h)))
                log(f"rep {rep + 1}/{args.reps}, run {i + 1}/{len(configs)}: {study} {kind} {r} rank(s) x {t} "
                    f"thread(s), h = {h:.4g}, {steps} steps")
                results[c].append(point(args.build, kind, r, t, h, steps, os.path.join(tmp, "run.out"), mpirun))
    rows = []
    for (study, kind, r, t, h), runs in results.items():
        rows.append({"study": study, "kind": kind, "ranks": r, "threads": t, "h": h, **median_run(runs)})
    model_rows, assumptions = model(rows, sizes[len(sizes) // 2] if len(sizes) > 1 else sizes[0])

    stamped = {"provenance": stamp, "cpu": machine, "cores": cores,
               "mpi": subprocess.run(["mpirun", "--version"], capture_output=True, text=True).stdout.splitlines()[0]}
    fields = ["study", "kind", "ranks", "threads", "h", "n", "steps", "reps", "wall_s", "ms_per_step",
              "M_particle_steps_per_s", "compute_ms", "halo_ms", "migrate_ms", "output_ms", "ghosts",
              "bytes_per_step", "rebuilds", "imbalance", "oversubscribed"] + list(stamped)
    csvfiles.write(args.csv, [{**row, "oversubscribed": int(row["ranks"] * row["threads"] > cores), **stamped}
                              for row in rows], fields, extrasaction="ignore")
    model_csv = args.model_csv or args.csv.replace(".csv", "_model.csv")
    csvfiles.write(model_csv, [{**row, "c_ns": assumptions["c_ns"], "band_per_sqrt_n": assumptions["band_per_sqrt_n"],
                                "latency_s": LATENCY_S, "bandwidth_B_per_s": BANDWIDTH_B_PER_S, "provenance": stamp}
                               for row in model_rows])
    log(f"wrote {args.csv} and {model_csv}")
    if args.readme:
        scaling, projection = tables(rows, model_rows, assumptions, stamp, machine, cores)
        splice(args.readme, "mpi", scaling, "MPI: strong and weak scaling (make sweep-mpi)", "study.mpi")
        splice(args.readme, "mpi-model", projection, "MPI: the cost model's projection", "study.mpi")


if __name__ == "__main__":
    main()
