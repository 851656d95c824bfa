"""The largest stable time step per scene and rung: `make stability`.

    python3 -m study.stability BUILD [--sizes 0.05,0.02] [--fine-rungs nostate,parbin] [--seconds 1.0]
                                     [--grid 0.1:1.6:0.05] [--rungs all] [--scenes all]
                                     [--csv build/results/stability.csv] [--readme PAGE ...] [--registry TSV]
    python3 -m study.stability BUILD --from-csv results/stability.csv --readme PAGE ...   # the table again, no runs
    python3 -m study.stability BUILD --seeds 16 [--perturb 1e-6] [--sizes 0.05] [--grid 0.2:1.2:0.02] [--rungs ...]
                                     [--csv build/results/stability_seeds.csv] [--readme PAGE ...]
    python3 -m study.stability BUILD --from-csv results/stability_seeds.csv --readme PAGE ...   # its table again

For each scene and rung, runs c0 dt / h = 0.10, 0.15, ... (c0 = sqrt(k)) for --seconds of simulated time
(blob: 0.2 s, since it leaves the wall-less box by itself near t = 0.4) and records the outcome: stable
(exit 0) or the state check's failure (exit 3, with its step). "Largest stable" is the largest value
below which every value tried was stable; values above it that happened to pass again are noted as
such (chaos makes the boundary ragged). A run is one executable invocation with --no-output. Every
rung runs at the first size; --fine-rungs also at the others. Each failure is classified by what the
check saw: a blow-up (a particle moving more than h in a step, or NaN/Inf) or a wall escape (a particle
outside the box beyond the allowance for the starter's corner defect, which grows with the step).

--seeds K makes each cell a distribution (the stability-seeds table): K runs whose initial coordinates are moved by
--perturb lattice spacings (default 1e-6: about one float ulp of a coordinate near 0.5 at h = 0.05, the size of the
rounding differences between rungs), seeds 1..K, plus the unperturbed run (recorded as seed 0, counted apart).
Per cell the fraction of the K that failed; per scene and rung the value where half fail (the first crossing of
one half, linear between the two grid values that bracket it), the spread (the first value where any seed
fails, the last where any passes), and the reading a one-trial matrix would have given with each seed. A
scene and rung stops after two grid values at which every run failed. --from-csv tells the two CSVs apart by
their seed column.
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


def trial(build, rung, scene, h, courant, seconds, perturb=0.0, seed=0):
    dt = courant * h / math.sqrt(1e3)
    steps = max(2, math.ceil(seconds / dt))
    cmd = [runner.exe(build, f"sph-{rung}"), "--scene", scene, "-s", repr(h), "-t", repr(dt), "-F", "2",
           "-f", str(steps - 1), "--no-output", "--threads", "1"]
    if perturb > 0:  # seed 0 is the unperturbed run: the one-trial matrix's command, unchanged
        cmd += ["--perturb", repr(perturb), "--seed", str(seed)]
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


# --seeds: a distribution per cell

def seeded_summary(trials):
    """Of one scene and rung's seeded trials {c0 dt / h: {seed: trial}} (seed 0 the unperturbed run, the others
    perturbed): what the stability-seeds table says of it. half: ("", value) where the failing fraction first
    reaches one half, ("<=", first) when it does at the first value, (">", last) when the grid ended first;
    ragged: the fraction falls below one half again above that; first_fail, last_pass: the spread (None when
    no seed failed or none passed); readings: each seed's one-trial reading (largest_stable); unperturbed:
    largest_stable of seed 0 (None without one); counts [(value, failed, of)] from the first failure on."""
    grid = sorted(trials)
    seeds = sorted({s for at in trials.values() for s in at if s != 0})
    failed = {c: sum(trials[c][s]["outcome"] != "stable" for s in seeds if s in trials[c]) for c in grid}
    tried = {c: sum(s in trials[c] for s in seeds) for c in grid}
    fraction = {c: failed[c] / tried[c] for c in grid}
    # The first crossing, not a fit: the smallest step at which a run is as likely to fail as to pass, read the
    # way the one-trial table reads its boundary (from below), with no shape assumed for a curve that is ragged
    # where splashes meet walls; a later dip below one half is flagged rather than averaged in.
    half, ragged = (">", grid[-1]), False
    for i, c in enumerate(grid):
        if fraction[c] >= 0.5:
            if i == 0:
                half = ("<=", c)
            else:
                b = grid[i - 1]
                half = ("", b + (0.5 - fraction[b]) / (fraction[c] - fraction[b]) * (c - b))
            ragged = any(fraction[d] < 0.5 for d in grid[i + 1:])
            break
    first_fail = next((c for c in grid if failed[c]), None)
    last_pass = next((c for c in reversed(grid) if failed[c] < tried[c]), None)
    readings = {s: largest_stable([(c, trials[c][s]) for c in grid if s in trials[c]])[0] for s in seeds}
    unperturbed = (largest_stable([(c, trials[c][0]) for c in grid if 0 in trials[c]])
                   if any(0 in at for at in trials.values()) else None)
    counts = []
    if first_fail is not None:
        for c in grid[grid.index(first_fail):]:
            counts.append((c, failed[c], tried[c]))
            if failed[c] == tried[c]:
                break
    summary = {"grid": grid, "half": half, "ragged": ragged, "first_fail": first_fail, "last_pass": last_pass,
               "open_end": failed[grid[-1]] < tried[grid[-1]], "readings": readings, "unperturbed": unperturbed,
               "counts": counts, "seeds": len(seeds)}
    summary["tail"] = tail(trials, summary)
    return summary


def half_text(summary):
    how, value = summary["half"]
    return (f"{how} " if how else "") + f"{value:.2f}" + ("*" if summary["ragged"] else "")


def reading_text(summary, value):
    """A one-trial reading: largest_stable's 0.0 is a failure at the grid's first value, a reading below it."""
    return f"< {summary['grid'][0]:.2f}" if value == 0.0 else f"{value:.2f}"


def compact(counts):
    """Counts as the table prints them: a run of three or more zeros as 0xN, since the rare failures far below the
    boundary leave long runs of them."""
    out, i = [], 0
    while i < len(counts):
        j = i
        while j < len(counts) and counts[j] == 0:
            j += 1
        if j - i >= 3:
            out.append(f"0x{j - i}")
            i = j
        else:
            out.append(str(counts[i]))
            i += 1
    return " ".join(out)


def tail(trials, summary, below=0.1):
    """Of one scene and rung's seeded trials: the perturbed runs more than `below` under its half-fail boundary, how
    many of them failed, how many of those were wall escapes, and the unperturbed runs there and how many of them
    failed (all none when the boundary is not bracketed)."""
    how, half = summary["half"]
    if how:
        return 0, 0, 0, 0, 0
    under = [at for c, at in trials.items() if c < half - below]
    runs = [r for at in under for s, r in at.items() if s != 0]
    failed = [r for r in runs if r["outcome"] != "stable"]
    plain = [at[0] for at in under if 0 in at]
    return (len(runs), len(failed), sum(failure_kind(r["detail"]) == "wall" for r in failed), len(plain),
            sum(r["outcome"] != "stable" for r in plain))


def homogeneity(rates):
    """The p-value of a chi-square test that [(runs, failed)] share one failure rate: whether rungs that differ only
    in rounding fail below their boundary more or less often than chance would make them. The survival function of
    chi-square with k - 1 degrees of freedom is the regularised upper incomplete gamma, here by its series (no
    scipy on the path the studies take)."""
    runs, failed = sum(n for n, _ in rates), sum(f for _, f in rates)
    p = failed / runs
    stat = sum((f - n * p) ** 2 / (n * p * (1 - p)) for n, f in rates if 0 < p < 1)
    a, x = (len(rates) - 1) / 2, stat / 2
    if x <= 0:
        return 1.0
    term = total = 1 / a
    for k in range(1, 1000):
        term *= x / (a + k)
        total += term
        if term < 1e-12 * total:
            break
    return max(0.0, 1 - math.exp(a * math.log(x) - x - math.lgamma(a)) * total)


def seeds_table(keys, summaries, seeds, perturb, step, seconds, commit, stamp, csv):
    """The stability-seeds table and the lines under it: keys [(h, scene, rung)] in the run's order, summaries
    {key: seeded_summary(...)}, seeds K, perturb the displacement in lattice spacings, step the grid's, seconds the
    simulated time, csv where every trial is. Every number the page quotes about the run is written here, so that
    a rerun cannot contradict its prose."""
    sizes = list(dict.fromkeys(h for h, _, _ in keys))
    lines = ["| scene | rung | h | half fail | any seed fails .. any passes | one trial reads | unperturbed | "
             f"failing seeds of {seeds}, from the first failure on |", "|---|---|---|---|---|---|---|---|"]
    for key in keys:
        h, scene, rung = key
        m = summaries[key]
        spread = (f"{m['first_fail']:.2f}" if m["first_fail"] is not None else "none") + " .. " + \
            ((">= " if m["open_end"] else "") + f"{m['last_pass']:.2f}" if m["last_pass"] is not None else "none")
        low, high = min(m["readings"].values()), max(m["readings"].values())
        reads = f"{reading_text(m, low)} .. {high:.2f}" if high > low else reading_text(m, low)
        if m["unperturbed"] is None:
            plain = ""
        else:
            value, first_fail, above = m["unperturbed"]
            plain = reading_text(m, value) + ("*" if above else "")
            if first_fail:
                plain += " " + ("b" if failure_kind(first_fail[1]["detail"]) == "blow-up" else "w")
        counts = (f"{m['counts'][0][0]:.2f}: " + compact([f for _, f, _ in m["counts"]])) if m["counts"] else "none"
        lines.append(f"| {scene} | {rung} | {h} | {half_text(m)} | {spread} | {reads} | {plain} | {counts} |")
    blob = f" (blob {SCENE_SECONDS['blob']} s)" if any(scene == "blob" for _, scene, _ in keys) else ""
    lines += ["", f"Each cell of c0 dt/h (a {step}-step grid; c0 = sqrt(k) = 31.6) ran {seeds} times for {seconds} "
              f"s of simulated time{blob}, each run's initial coordinates moved by a uniform random amount in "
              f"+-{perturb:g} lattice spacings (--perturb, seeds 1..{seeds}). **Half fail**: where the fraction of the "
              f"{seeds} that failed the state check first reaches one half, linear between the two grid "
              "values that bracket it; * = the fraction falls below one half again above it. **Any seed fails .. any "
              "passes**: the first value at which one of them failed and the last at which one passed (>= : the grid "
              "ended with a pass). **One trial reads**: the largest value below which every value passed, for each "
              "seed alone, the lowest .. the highest: what a one-trial matrix would have said. **Unperturbed**: the "
              "same reading of the run without --perturb, the one-trial table's command on this grid (letters and * "
              "as there). The last column counts the failing seeds at each grid value from the first failure to the "
              "first value at which all failed."]
    # the reading of the run, scene by scene: how far the seed alone moves one rung's one-trial reading, against how
    # far apart the rungs' half-fail boundaries lie (the rungs differ only in rounding)
    bullets = []
    for h in sizes:
        for scene in dict.fromkeys(sc for hh, sc, _ in keys if hh == h):
            at = [k for k in keys if k[0] == h and k[1] == scene]
            halves = [summaries[k]["half"][1] for k in at if not summaries[k]["half"][0]]
            text = f"- **{scene}, h = {h}**: "
            if halves:  # the distance between the values as printed, so that the sentence adds up
                low, high = round(min(halves), 2), round(max(halves), 2)
                text += (f"the half-fail boundaries of the {len(at)} rungs lie between {low:.2f} and {high:.2f} "
                         f"({high - low:.2f} apart)" if len(at) > 1 else f"the half-fail boundary is {low:.2f}")
                if len(halves) < len(at):
                    text += f", {len(at) - len(halves)} of them not bracketed by the grid"
            else:
                text += "no rung's half-fail boundary is bracketed by the grid"
            # a reading below the grid (0.0) counts as the grid's first value, and makes the move a lower bound
            def move(k):
                values = summaries[k]["readings"].values()
                low = min(values)
                return max(values) - (low or summaries[k]["grid"][0]), low == 0.0, k[2]
            moved, below, rung = max(move(k) for k in at)
            text += (f"; the seed alone moves one rung's one-trial reading by up to {'more than ' if below else ''}"
                     f"{moved:.2f} ({rung})")
            plain = [summaries[k]["unperturbed"][0] for k in at if summaries[k]["unperturbed"] is not None]
            if plain and min(plain) > 0:
                text += (f"; the unperturbed runs read between {min(plain):.2f} and {max(plain):.2f} "
                         f"({max(plain) - min(plain):.2f} apart)" if len(plain) > 1
                         else f"; the unperturbed run reads {plain[0]:.2f}")
            firsts = [summaries[k]["first_fail"] for k in at if summaries[k]["first_fail"] is not None]
            lasts = [summaries[k]["last_pass"] for k in at if summaries[k]["last_pass"] is not None]
            if firsts and lasts:
                text += f"; the first failure of any seed is at {min(firsts):.2f}, the last pass at {max(lasts):.2f}"
            runs, failed, walls = (sum(summaries[k]["tail"][i] for k in at) for i in range(3))
            if runs:
                text += (f"; of the perturbed runs more than 0.1 below their rung's half-fail boundary, {failed} of "
                         f"{runs} failed ({100 * failed / runs:.1f}%), {walls} of them by a wall escape")
                rates = [summaries[k]["tail"][:2] for k in at if summaries[k]["tail"][0]]
                if len(rates) > 1 and failed:
                    low, high = min(f / n for n, f in rates), max(f / n for n, f in rates)
                    text += (f", {100 * low:.1f}-{100 * high:.1f}% rung by rung (one rate for all rungs: "
                             f"chi-square p = {homogeneity(rates):.2g})")
            bullets.append(text + ".")
    lines += [""] + bullets
    # the unperturbed lattice is symmetric and the perturbed ones are not: whether it fails below the boundary as
    # often as they do says whether the one-trial table's runs are draws from the same distribution
    runs, failed, _, plain, plain_failed = (sum(m["tail"][i] for m in summaries.values()) for i in range(5))
    if plain and runs:
        lines += ["", "Pooled over every scene and rung, more than 0.1 below the half-fail boundary: "
                  f"{plain_failed} of the {plain} unperturbed runs failed ({100 * plain_failed / plain:.1f}%), "
                  f"against {failed} of the {runs} perturbed ones ({100 * failed / runs:.1f}%)."]
    lines += ["", f"Measured by `make stability-seeds` (study.stability --seeds {seeds}), commit `{commit}`, {stamp}; "
              f"every trial is in {csv} (seed 0: the unperturbed run)."]
    return "\n".join(lines)


def write_seeds_table(pages, *table_args):
    splice_or_print(pages, "stability-seeds", seeds_table(*table_args),
                    "Stability with a distribution: perturbed seeds per cell (make stability-seeds)", "study.stability")


def seeded_trials(rows):
    """{(h, scene, rung): {c0 dt / h: {seed: trial}}} of a seeded CSV's rows (or of the run's own), keys in the
    order met."""
    trials = {}
    for r in rows:
        trials.setdefault((float(r["h"]), r["scene"], r["rung"]), {}).setdefault(float(r["courant"]), {})[
            int(r["seed"])] = r
    return trials


def retable_seeds(args, rows, grid_step):
    """--from-csv of a seeded run: its table from its trials, running nothing (the CSV named as retable names it)."""
    trials = seeded_trials(rows)
    grid = sorted({c for at in trials.values() for c in at})
    steps = {round(b - a, 6) for a, b in zip(grid, grid[1:])}
    seeds = max(int(r["seed"]) for r in rows)
    perturb = max(float(r["perturb"]) for r in rows)
    seconds = {float(r["seconds"]) for r in rows if r["scene"] not in SCENE_SECONDS}
    shown = os.path.relpath(os.path.realpath(args.from_csv), os.path.realpath(ROOT))
    write_seeds_table(args.readme, list(trials), {k: seeded_summary(at) for k, at in trials.items()}, seeds, perturb,
                      min(steps) if steps else grid_step, max(seconds) if seconds else args.seconds, rows[0]["commit"],
                      rows[0]["date"], args.from_csv if shown.startswith("..") else shown)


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
    ap.add_argument("--seeds", type=int, default=0, metavar="K",
                    help="K perturbed runs per cell (seeds 1..K) and the unperturbed one: the stability-seeds table")
    ap.add_argument("--perturb", type=float, default=1e-6, metavar="EPS",
                    help="with --seeds: each initial coordinate moved by up to EPS lattice spacings (default 1e-6)")
    ap.add_argument("--csv", help="default build/results/stability.csv (with --seeds, stability_seeds.csv)")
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
        rows = csvfiles.recorded("stability", args.from_csv)
        return retable_seeds(args, rows, step) if "seed" in rows[0] else retable(args, step)
    if not (0 < first <= last and step > 0 and all(0 < h <= 1 for h in sizes) and args.seconds > 0):
        sys.exit("stability: error: need 0 < first <= last, step > 0, 0 < h <= 1, seconds > 0")
    if args.seeds < 0 or (args.seeds and not 0 < args.perturb <= 0.5):
        sys.exit("stability: error: need --seeds K >= 1 and 0 < --perturb <= 0.5 (lattice spacings)")
    if args.csv is None:
        args.csv = "build/results/stability_seeds.csv" if args.seeds else "build/results/stability.csv"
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
    if args.seeds:
        return run_seeds(args, keys, grid, step, commit, stamp)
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


def run_seeds(args, keys, grid, step, commit, stamp):
    """--seeds: every cell K + 1 times (seed 0 unperturbed), the CSV and the stability-seeds table."""
    def one(key):
        h, scene, rung = key
        seconds = min(args.seconds, SCENE_SECONDS.get(scene, args.seconds))
        trials, all_failed = {}, 0
        for courant in grid:
            trials[courant] = {seed: trial(args.build, rung, scene, h, courant, seconds,
                                           args.perturb if seed else 0.0, seed) for seed in range(args.seeds + 1)}
            # as the one-trial run stops: two values in a row at which every run failed end the grid
            all_failed = all_failed + 1 if all(r["outcome"] == "unstable" for r in trials[courant].values()) else 0
            if all_failed == 2:
                break
        return key, seconds, trials

    rows, summaries = [], {}
    # a pool over scenes and rungs, each walking its grid in order, so that the early stop saves the runs above it
    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        for (h, scene, rung), seconds, trials in pool.map(one, keys):
            m = summaries[(h, scene, rung)] = seeded_summary(trials)
            for courant, at in trials.items():
                for seed, r in at.items():
                    rows.append({"scene": scene, "rung": rung, "h": h, "seconds": seconds, "courant": courant,
                                 "seed": seed, "perturb": args.perturb if seed else 0.0, **r,
                                 "failure_kind": failure_kind(r["detail"]) if r["outcome"] == "unstable" else "",
                                 "commit": commit, "date": stamp})
            log(f"h = {h} {scene:7s} {rung:12s} half fail {half_text(m)}, spread "
                f"{m['first_fail']} .. {m['last_pass']}, one trial reads {min(m['readings'].values()):.2f} .. "
                f"{max(m['readings'].values()):.2f}")
    csvfiles.write(args.csv, rows)
    log(f"wrote {args.csv}")
    if args.readme:
        write_seeds_table(args.readme, keys, summaries, args.seeds, args.perturb, step, args.seconds, commit, stamp,
                          args.csv)


if __name__ == "__main__":
    main()
