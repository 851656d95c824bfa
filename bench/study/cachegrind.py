"""One rung under Cachegrind with the report's cache geometry (Table I), per-step numbers.

    python3 -m study.cachegrind BUILD_DIR RUNG H STEPS [--out build/results/cachegrind]
    python3 -m study.cachegrind --table build/results/cachegrind/summary.csv --readme PAGE ...

Runs build/bin/sph-RUNG twice on one thread with output off (the plain executable, a fixed step count,
never the benchmark binary): frames 2 and 3 of STEPS steps each, i.e. 1 + STEPS and 1 + 2 STEPS steps.
The difference between the two runs is exactly STEPS steps of the timed loop, with set-up (placement,
mass normalisation, allocation, the start step) subtracted. Keeps the raw Cachegrind file and the
cg_annotate report of the longer run under --out, and appends a summary row to --out/summary.csv.
--table writes the cachegrind table (marker cachegrind-table: the latest row per rung and size) into the
--readme pages; plots/cachegrind.py draws the figure from the same summary.
"""
import csv
import datetime
import os
import subprocess
import sys

from study import cli, csvfiles, registry, runner
from study.pages import add_pages_argument, splice
from study.provenance import commit

GEOMETRY = ["--I1=32768,4,64", "--D1=32768,8,64", "--LL=4194304,16,64"]  # report Table I, 64-byte lines


def totals(path):
    events, summary = None, None
    with open(path) as f:
        for line in f:
            if line.startswith("events:"):
                events = line.split()[1:]
            elif line.startswith("summary:"):
                summary = [int(x) for x in line.split()[1:]]
    if not events or not summary:
        sys.exit(f"{path}: no events/summary lines; is this a Cachegrind output file?")
    return dict(zip(events, summary))


def run(exe, h, dt, frames, steps, out_file):
    cmd = ["valgrind", "--tool=cachegrind", "--cache-sim=yes", *GEOMETRY, f"--cachegrind-out-file={out_file}", exe,
           "--no-output", "--json", "--threads", "1", "-s", h, "-t", dt, "-F", str(frames), "-f", str(steps)]
    env = dict(os.environ, OMP_NUM_THREADS="1")
    p = subprocess.run(cmd, capture_output=True, text=True, env=env)
    if p.returncode != 0:
        sys.exit(f"cachegrind run failed ({p.returncode}): {' '.join(cmd)}\n{p.stderr[-2000:]}")
    return runner.summary(p.stdout)


def latest_rows(summary):
    """The latest row per rung and size of a summary.csv (later rows replace earlier ones)."""
    latest = {(row["rung"], row["n"]): row for row in csvfiles.read(summary)}
    if not latest:
        sys.exit(f"{summary}: no rows")
    return list(latest.values())


def table(summary, pages):
    rows = latest_rows(summary)
    lines = ["| rung | n | instructions / particle-step | D1 miss rate | LL miss rate | D1 misses / particle-step |"
             " LL misses / particle-step |", "|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| `{r['rung']}` | {r['n']} | {float(r['instructions_per_particle_step']):.0f} | "
                     f"{100 * float(r['d1_miss_rate']):.2f}% | {100 * float(r['ll_miss_rate']):.3f}% | "
                     f"{float(r['d1_misses_per_particle_step']):.2f} | {float(r['ll_misses_per_particle_step']):.3f} |")
    r0 = rows[0]
    lines.append("")
    lines.append(f"`make cachegrind-all` at h = {r0['h']}, {r0['steps']} steps (set-up subtracted), commit "
                 f"`{r0['git_commit']}`, {r0['date']}; caches {r0['cache_geometry']}.")
    splice(pages, "cachegrind", "\n".join(lines), "Cachegrind, the report's caches (make cachegrind-all)",
           "study.cachegrind")


def main():
    ap = cli.parser(__doc__)
    ap.add_argument("run", nargs="*", metavar="BUILD_DIR RUNG H STEPS")
    ap.add_argument("--out", default="build/results/cachegrind", help="folder for the .cg files and summary.csv")
    ap.add_argument("--table", metavar="SUMMARY_CSV", help="write the table from a summary.csv, running nothing")
    add_pages_argument(ap)
    args = ap.parse_args()
    if args.table:
        if not args.readme:
            sys.exit("cachegrind: --table needs --readme PAGE ...")
        table(args.table, args.readme)
        return
    if len(args.run) != 4:
        ap.error("need BUILD_DIR RUNG H STEPS (or --table SUMMARY_CSV --readme PAGE ...)")
    build, rung, h = args.run[:3]
    try:
        steps = int(args.run[3])
    except ValueError:
        sys.exit(f"STEPS must be a whole number, got {args.run[3]!r}")
    out_dir = args.out
    exe = runner.exe(build, f"sph-{rung}")
    if runner.missing(build, [f"sph-{rung}"]):
        names = [r["ident"] for r in registry.read(build=build)]
        sys.exit(f"no executable {exe}; VARIANT must be one of: {' '.join(names)}")
    if steps < 1:
        sys.exit("STEPS must be >= 1")
    dt = f"{1e-4 * min(1.0, float(h) / 1e-2):.9g}"  # the sweep's rule (bench/workload.hpp)
    os.makedirs(out_dir, exist_ok=True)
    stem = f"{out_dir}/{rung}-h{h}"
    print(f"cachegrind: {rung} at h = {h}, {steps} steps (two runs under valgrind)", file=sys.stderr)
    short = run(exe, h, dt, 2, steps, f"{stem}.short.cg")
    run(exe, h, dt, 3, steps, f"{stem}.long.cg")
    a, b = totals(f"{stem}.short.cg"), totals(f"{stem}.long.cg")
    d = {k: b[k] - a[k] for k in b}
    os.remove(f"{stem}.short.cg")  # only its totals are needed: the set-up baseline
    with open(f"{stem}.annotate.txt", "w") as f:
        subprocess.run(["cg_annotate", f"{stem}.long.cg"], stdout=f, check=True)

    n = short["n"]
    refs = d["Dr"] + d["Dw"]
    d1 = d["D1mr"] + d["D1mw"]
    ll = d["DLmr"] + d["DLmw"]
    row = {
        "rung": rung, "n": n, "h": h, "dt": dt, "steps": steps,
        "instructions_per_step": d["Ir"] / steps,
        "data_refs_per_step": refs / steps,
        "d1_miss_rate": d1 / refs if refs else 0.0,
        "ll_miss_rate": ll / refs if refs else 0.0,
        "d1_misses_per_particle_step": d1 / steps / n,
        "ll_misses_per_particle_step": ll / steps / n,
        "instructions_per_particle_step": d["Ir"] / steps / n,
        "cache_geometry": " ".join(GEOMETRY),
        "date": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        "git_commit": commit(),
    }
    summary = f"{out_dir}/summary.csv"
    new = not os.path.exists(summary)
    with open(summary, "a", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(row))
        if new:
            w.writeheader()
        w.writerow(row)
    print(f"{rung}: n = {n}, {row['instructions_per_particle_step']:.0f} instructions per particle-step, "
          f"D1 miss rate {100 * row['d1_miss_rate']:.2f}%, LL miss rate {100 * row['ll_miss_rate']:.3f}%, "
          f"{row['d1_misses_per_particle_step']:.2f} D1 misses per particle-step; appended to {summary}")


if __name__ == "__main__":
    main()
