"""The largest stable time step per scene and rung: `make stability`.

    python3 -m study.stability BUILD [--sizes 0.05,0.02] [--fine-rungs nostate,parbin] [--seconds 1.0]
                                     [--grid 0.1:1.6:0.05] [--rungs all] [--scenes all]
                                     [--csv build/results/stability.csv] [--readme PAGE ...] [--registry TSV]
    python3 -m study.stability BUILD --from-csv results/stability.csv --readme PAGE ...   # the table again, no runs

For each scene and rung, runs c0 dt / h = 0.10, 0.15, ... (c0 = sqrt(k)) for --seconds of simulated time
(blob: 0.2 s, since it leaves the wall-less box by itself near t = 0.4) and records the outcome: stable
(exit 0) or the state check's failure (exit 3, with its step). "Largest stable" is the largest value
below which every value tried was stable; values above it that happened to pass again are noted as
such (chaos makes the boundary ragged). A run is one executable invocation with --no-output. Every
rung runs at the first size; --fine-rungs also at the others. Each failure is classified by what the
check saw: a blow-up (a particle moving more than h in a step, or NaN/Inf) or a wall escape (a particle
outside the box beyond the allowance for the starter's corner defect, which grows with the step).
"""
import math
import os
import re
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

from study import cli, csvfiles, registry, runner
from study.pages import add_pages_argument, splice_or_print
from study.provenance import commit_and_date

SCENE_SECONDS = {"blob": 0.2}
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # the checkout
log = cli.logger("stability")


def scenes_of(build):
    r = subprocess.run([runner.exe(build, "sph-naive"), "--help"], capture_output=True, text=True)
    return re.findall(r"^\s{20,}([a-z-]+): ", r.stdout, re.M)


def failure_kind(detail):
    return "blow-up" if ("moved more than h" in detail or "NaN" in detail or "Inf" in detail) else "wall"


def trial(build, rung, scene, h, courant, seconds):
    dt = courant * h / math.sqrt(1e3)
    steps = max(2, math.ceil(seconds / dt))
    cmd = [runner.exe(build, f"sph-{rung}"), "--scene", scene, "-s", repr(h), "-t", repr(dt), "-F", "2",
           "-f", str(steps - 1), "--no-output", "--threads", "1"]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode == 0:
        return {"outcome": "stable", "failed_step": "", "of_steps": steps, "detail": ""}
    if r.returncode == 3:
        m = re.search(r"state check failed at step (\d+) \(t = ([0-9.e+-]+)\): (.*)", r.stderr)
        return {"outcome": "unstable", "failed_step": m.group(1) if m else "", "of_steps": steps,
                "detail": m.group(3) if m else r.stderr.strip()[:200]}
    sys.exit(f"stability: error: {' '.join(cmd)} exited {r.returncode}: {r.stderr.strip()}")


def largest_stable(results):
    """Of one scene and rung's trials [(c0 dt / h, trial)] in grid order: the largest value below which every one
    was stable, the first failure (value, trial) or None, and the larger values that passed again."""
    stable_prefix = 0.0
    for courant, r in results:
        if r["outcome"] != "stable":
            break
        stable_prefix = courant
    first_fail = next(((c, r) for c, r in results if r["outcome"] != "stable"), None)
    passes_above = [c for c, r in results if r["outcome"] == "stable" and c > stable_prefix]
    return stable_prefix, first_fail, passes_above


def table(sizes, scenes, rungs, fine, largest, step, seconds, commit, stamp, csv):
    """The stability table: every rung at sizes[0], the fine rungs at the others; largest {(h, scene, rung):
    largest_stable(...)}; step the grid's, seconds the simulated time, csv where every trial is."""
    lines = ["| rung | h | " + " | ".join(scenes) + " |", "|---|---|" + "---|" * len(scenes)]
    for h in sizes:
        for rung in (rungs if h == sizes[0] else fine):
            cells = []
            for scene in scenes:
                value, first_fail, above = largest[(h, scene, rung)]
                cell = f"{value:.2f}" + ("*" if above else "")
                if first_fail:
                    cell += " " + ("b" if failure_kind(first_fail[1]["detail"]) == "blow-up" else "w")
                cells.append(cell)
            lines.append(f"| {rung} | {h} | " + " | ".join(cells) + " |")
    lines += ["", f"Largest c0 dt/h (c0 = sqrt(k) = 31.6) below which every value tried on a {step}-step grid ran "
              f"{seconds} s of simulated time (blob {SCENE_SECONDS['blob']} s) without a failed state check. "
              "The letter is what ended the first failing run: b = a blow-up (a particle moving more than h in "
              "one step, or NaN), w = a particle outside the box (beyond max(1e-4, h/100) + (|vx| + |vy|) dt/2 for the walls' "
              "corner defect; for the wall-less blob, beyond 1e-4); * = a larger value passed again (a ragged boundary). Measured by `make stability` "
              f"(study.stability), commit `{commit}`, {stamp}; every trial is in {csv}."]
    return "\n".join(lines)


def write_table(pages, *table_args):
    splice_or_print(pages, "stability", table(*table_args), "Stability: the largest stable c0 dt/h (make stability)",
                    "study.stability")


def retable(args, grid_step):
    """--from-csv: the table of a recorded run from its trials, running nothing. The grid's step is the spacing of
    the values tried, the simulated time the scenes' other than the blob's (--grid's and --seconds' where the
    trials do not say), and the CSV is named from the checkout's root, as `make stability` names it."""
    rows = csvfiles.recorded("stability", args.from_csv)
    trials = {}  # (h, scene, rung): [(c0 dt / h, trial)], in the order the run wrote them
    for r in rows:
        trials.setdefault((float(r["h"]), r["scene"], r["rung"]), []).append((float(r["courant"]), r))
    sizes = list(dict.fromkeys(h for h, _, _ in trials))
    scenes = list(dict.fromkeys(scene for _, scene, _ in trials))
    rungs = list(dict.fromkeys(rung for h, _, rung in trials if h == sizes[0]))
    fine = list(dict.fromkeys(rung for h, _, rung in trials if h != sizes[0]))
    steps = {round(b[0] - a[0], 6) for results in trials.values() for a, b in zip(results, results[1:])}
    seconds = {float(r["seconds"]) for r in rows if r["scene"] not in SCENE_SECONDS}
    largest = {key: largest_stable(results) for key, results in trials.items()}
    shown = os.path.relpath(os.path.realpath(args.from_csv), os.path.realpath(ROOT))
    table_args = (sizes, scenes, rungs, fine, largest, min(steps) if steps else grid_step,
                  max(seconds) if seconds else args.seconds, rows[0]["commit"], rows[0]["date"],
                  args.from_csv if shown.startswith("..") else shown)
    write_table(args.readme, *table_args)


def main():
    ap = cli.parser(__doc__)
    ap.add_argument("build")
    ap.add_argument("--sizes", default="0.05,0.02", help="h values; all rungs at the first, --fine-rungs at the rest")
    ap.add_argument("--fine-rungs", default="nostate,parbin")
    ap.add_argument("--seconds", type=float, default=1.0)
    ap.add_argument("--grid", default="0.1:1.6:0.05", help="first:last:step of c0 dt / h")
    ap.add_argument("--rungs", default="all")
    ap.add_argument("--scenes", default="all")
    ap.add_argument("--jobs", type=int, default=os.cpu_count())
    ap.add_argument("--csv", default="build/results/stability.csv")
    ap.add_argument("--from-csv", metavar="CSV", help="write the table again from an earlier --csv, running nothing")
    add_pages_argument(ap)
    registry.add_argument(ap)
    args = ap.parse_args()
    try:
        first, last, step = (float(v) for v in args.grid.split(":"))
        sizes = [float(v) for v in args.sizes.split(",")]
    except ValueError:
        sys.exit("stability: error: --grid is first:last:step (e.g. 0.1:1.6:0.05), --sizes comma-separated numbers")
    if args.from_csv:
        return retable(args, step)
    if not (0 < first <= last and step > 0 and all(0 < h <= 1 for h in sizes) and args.seconds > 0):
        sys.exit("stability: error: need 0 < first <= last, step > 0, 0 < h <= 1, seconds > 0")
    grid = [round(first + k * step, 6) for k in range(int(round((last - first) / step)) + 1)]
    rungs = ([r["ident"] for r in registry.read(args.registry, build=args.build)] if args.rungs == "all"
             else args.rungs.split(","))
    fine = [r for r in args.fine_rungs.split(",") if r in rungs]
    scenes = scenes_of(args.build) if args.scenes == "all" else args.scenes.split(",")
    commit, stamp = commit_and_date()
    rows, largest = [], {}

    def one(key):
        h, scene, rung = key
        seconds = min(args.seconds, SCENE_SECONDS.get(scene, args.seconds))
        results = []
        for courant in grid:
            results.append((courant, trial(args.build, rung, scene, h, courant, seconds)))
            # two failures in a row above the boundary: the rest of the grid is beyond it
            if len(results) >= 2 and all(r["outcome"] == "unstable" for _, r in results[-2:]):
                break
        return key, seconds, results

    keys = [(sizes[0], s, r) for s in scenes for r in rungs] + [(h, s, r) for h in sizes[1:] for s in scenes for r in fine]
    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        for (h, scene, rung), seconds, results in pool.map(one, keys):
            largest[(h, scene, rung)] = largest_stable(results)
            stable_prefix, first_fail, _ = largest[(h, scene, rung)]
            for courant, r in results:
                rows.append({"scene": scene, "rung": rung, "h": h, "seconds": seconds, "courant": courant, **r,
                             "failure_kind": failure_kind(r["detail"]) if r["outcome"] == "unstable" else "",
                             "commit": commit, "date": stamp})
            log(f"h = {h} {scene:7s} {rung:12s} largest stable c0 dt/h = {stable_prefix:.2f}"
                + (f", first failure {first_fail[0]:.2f} at step {first_fail[1]['failed_step']} "
                   f"({failure_kind(first_fail[1]['detail'])})" if first_fail else ""))
    csvfiles.write(args.csv, rows)
    log(f"wrote {args.csv}")
    if args.readme:
        write_table(args.readme, sizes, scenes, rungs, fine, largest, step, args.seconds, commit, stamp, args.csv)


if __name__ == "__main__":
    main()
