"""The front page's findings: what each stage of the ladder bought, in plain words, every figure a ratio of two
rates measured side by side in the one curated run (study.curated), and the two physics models' accuracy from
the validation run that measured it (named in its sentence).

    python3 -m study.findings --run results/sweep.csv --models results --readme README.md

Each bullet names its rungs, its ratio and the page with the detail. The words around a ratio follow the ratio
(faster, slower, within the noise), so a rerun that moves a figure never leaves a sentence contradicting it.
"""
import math
import sys

from study import cli, csvfiles, registry
from study.curated import Run, cell
from study.pages import splice

BY = "study.findings"
NOISE = 0.02  # side-by-side medians of this run closer than 2% are read as no change


def ratio(r):
    """`1.25`, `92.8`, `1,390`: three figures, thousands grouped."""
    if r >= 1000:
        return f"{round(r, 2 - int(math.floor(math.log10(r)))):,.0f}"
    return cell(r)


def compare(a, r, b):
    """A ratio r of A's rate over B's as plain words: `A is 3.10x faster than B`, `A is 1.25x slower than B`, or
    `A is within 2% of B (0.99x)` when the two are closer than this run can tell apart."""
    if r >= 1 + NOISE:
        return f"{a} is {ratio(r)}x faster than {b}"
    if r <= 1 - NOISE:
        return f"{a} is {ratio(1 / r)}x slower than {b}"
    return f"{a} is within {NOISE:.0%} of {b} ({r:.2f}x)"


def growth(run, rung):
    """The exponent a of ms per step ~ n^a over the run's sizes (least squares in log-log)."""
    ns = run.sizes(rung)
    if len(ns) < 2:
        sys.exit(f"{BY}: {run.path} has {rung} at {len(ns)} size(s); the growth needs two or more")
    xs = [math.log(n) for n in ns]
    ys = [math.log(run.ms[(rung, n, 1)]) for n in ns]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs), ns


def name_list(items):
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]


def ladder(run, n, names):
    """The timing bullets: each stage's rungs against the rung it builds on, at n, from the one run."""
    def r(a, b, ta=1, tb=1):
        return run.at(a, n, ta) / run.at(b, n, tb)

    nostate_label = "NoState (the report's serial end point)"
    naive_a, ns = growth(run, "naive")
    nostate_a, _ = growth(run, "nostate")
    out = [
        f"**A grid instead of all pairs** ([ladder](docs/ladder.md)). Sorting the particles into boxes of side h, so "
        f"that each meets only its own box and the eight around it: on one core, "
        f"{compare(nostate_label, r('nostate', 'naive'), 'the starter (Naive)')} at "
        f"n = {n:,}. Over n = {ns[0]:,}-{ns[-1]:,} Naive's step grows as n^{naive_a:.2f}, NoState's as "
        f"n^{nostate_a:.2f}.",
    ]
    together = ("NoState, after pointer arithmetic (PtrMath), the leapfrog on the binned copy (BinnedLF) and no state "
                "vector,")
    single = ("" if ("singlealloc", n, 1) in run.rate else
              f" SingleAlloc (a grid with room for n particles in every box) is not run at this n "
              f"({run.skip_reason('singlealloc', n) or 'skipped'}).")
    out.append(
        f"**The report's serial ladder** ([ladder](docs/ladder.md)). "
        f"{compare('Its first grid, Binned,', r('binned', 'naive'), 'Naive')}: the grid is rebuilt every step and "
        f"filled in O(n x boxes). {compare('One array sorted by box, Struct,', r('struct', 'binned'), 'Binned')}. "
        f"{compare(together, r('nostate', 'struct'), 'Struct')}.{single}")
    report_parallel = ["static", "padpart", "padbox", "chunk", "dynamic", "loadbal"]
    own = [r(p, p, 2, 1) for p in report_parallel]
    best = max(report_parallel, key=lambda p: run.at(p, n, 2))
    out.append(
        f"**Threads** ([ladder](docs/ladder.md)). On 2 threads the report's parallel rungs (Static to LoadBal) run "
        f"{cell(min(own))}-{cell(max(own))}x their own one-thread rate; "
        f"{compare('the fastest, ' + names[best] + ',', r(best, 'nostate', 2, 1), 'NoState on one thread')}. On one "
        f"thread, {compare('Static', r('static', 'nostate'), 'NoState')}. "
        f"{compare('Rebinning in parallel too, ParBin,', r('parbin', 'loadbal', 2, 2), 'LoadBal')} on 2 threads.")
    ideas = ["bbox", "morton", "hilbert", "hilbertwalk", "kdtree", "evict"]
    ratios = [(names[rung], r(rung, "nostate")) for rung in ideas]
    workbal = r("workbal", "loadbal", 2, 2)
    winners = [label for label, x in ratios if x >= 1 + NOISE] + (["WorkBal"] if workbal >= 1 + NOISE else [])
    verdict = (f"Only {name_list(winners)} beat{'s' if len(winners) == 1 else ''} its parent here by more than "
               f"{NOISE:.0%}" if winners else f"None of them beats its parent here by more than {NOISE:.0%}")
    out.append(
        f"**The report's future work** (section IX; [future](docs/future.md)). {verdict}: against NoState on one "
        f"thread, " + ", ".join(f"{label} {cell(x)}x" for label, x in ratios) +
        f"; WorkBal (balancing by pair work) {cell(workbal)}x LoadBal on 2 threads.")
    out.append(
        f"**Neighbour lists, then SIMD** ([limit](docs/limit.md)). Lists of each particle's neighbours within "
        f"(1 + skin) h, rebuilt only when a particle has moved half the skin: "
        f"{compare('Verlet', r('verlet', 'nostate'), 'NoState')}. Structure of arrays and full lists alone: "
        f"{compare('Gather', r('gather', 'verlet'), 'Verlet')}; they are what vectorising needs: "
        f"{compare('SIMD (Google Highway)', r('simd', 'gather'), 'Gather')}, {ratio(r('simd', 'nostate'))}x "
        f"NoState's rate.")
    fastest = max(("simdpar", "rows"), key=lambda p: run.at(p, n, 2))
    out.append(
        f"**The second core** ([limit](docs/limit.md)). SimdPar on 2 threads runs {cell(r('simdpar', 'simdpar', 2, 1))}x "
        f"its one-thread rate, Rows {cell(r('rows', 'rows', 2, 1))}x. The fastest rung on 2 threads, {names[fastest]} "
        f"({cell(run.at(fastest, n, 2))} M particle-steps/s), runs {ratio(r(fastest, 'naive', 2, 1))}x the starter's "
        f"rate and {ratio(r(fastest, 'nostate', 2, 1))}x NoState's.")
    out.append(
        f"**Sums in a fixed order, and MPI** ([mpi](docs/mpi.md)). Sorting every list by particle identity, so that no "
        f"sum depends on memory order: {compare('IdOrder', r('idorder', 'simdpar', 2, 2), 'SimdPar')} on 2 threads. "
        f"{compare('The MPI rung on one rank', r('mpi', 'idorder', 2, 2), 'IdOrder')} on 2 threads, and writes "
        f"IdOrder's bytes at any rank count.")
    return out


def models(results):
    """The accuracy bullet: still water and the dam-mm front for both models (study.wcsph's CSVs), with the run."""
    still, front = csvfiles.recorded(BY, f"{results}/wcsph_still.csv", f"{results}/wcsph_front_summary.csv")
    stamps = sorted({row["provenance"] for row in still + front})

    def span(rows, model, field, scale=1.0, digits=2):
        values = [float(row[field]) * scale for row in rows if row["model"] == model]
        if not values:
            sys.exit(f"{BY}: {results} has no {model} rows for {field}; rerun `make validation-wcsph CURATE=1`")
        lo, hi = min(values), max(values)
        return (f"{lo:.{digits}f}" if f"{lo:.{digits}f}" == f"{hi:.{digits}f}"
                else f"{lo:.{digits}f}-{hi:.{digits}f}")

    ns = sorted({int(row["N"]) for row in still})
    fronts = sorted({int(row["N"]) for row in front})
    slope_off = [abs(float(row["slope_over_rho0_g"]) - 1) * 100 for row in still if row["model"] == "wcsph"]
    return (
        f"**Physics that converges** ([wcsph](docs/wcsph.md); {', '.join(stamps)}, `make validation-wcsph`). Still "
        f"water, N = {ns[0]}-{ns[-1]} particles across: the starter's model settles at "
        f"{span(still, 'starter', 'slope_over_rho0_g')}x the hydrostatic pressure slope (mean error "
        f"{span(still, 'starter', 'mean_abs_error', 100, 0)}% of rho0 g H) at every resolution tried; "
        f"`--physics wcsph` holds the slope within {max(slope_off):.1f}% (mean error "
        f"{span(still, 'wcsph', 'mean_abs_error', 100)}%). The dam-mm front against Martin & Moyce, N = "
        f"{fronts[0]}-{fronts[-1]}: the starter within {span(front, 'starter', 'error_martin_moyce', 100, 1)}%, "
        f"wcsph {span(front, 'wcsph', 'error_martin_moyce', 100, 1)}%.")


def main():
    ap = cli.parser(__doc__)
    ap.add_argument("--run", required=True, help="the curated sweep's CSV (results/sweep.csv)")
    ap.add_argument("--models", required=True, help="the folder with wcsph_still.csv and wcsph_front_summary.csv")
    ap.add_argument("--registry", help="sph-naive --list output (default: build/bin/sph-naive --list)")
    ap.add_argument("--n", type=int, default=16900, help="the particle count the ratios are read at")
    ap.add_argument("--readme", nargs="+", required=True, help="the pages, one of which holds the findings markers")
    args = ap.parse_args()
    run = Run(args.run, BY)
    lines = [f"Measured side by side in one run ({run.provenance()}), the dam break in motion at n = {args.n:,}, one "
             "thread unless said:", ""]
    names = {rung["ident"]: rung["name"] for rung in registry.read(args.registry)}
    lines += [f"- {bullet}" for bullet in ladder(run, args.n, names)]
    lines.append(f"- {models(args.models)}")
    splice(args.readme, "findings", "\n".join(lines), heading="What the study found", by=BY)


if __name__ == "__main__":
    main()
