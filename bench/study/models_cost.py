"""Speed against error across the two physics models: `make work-precision-models` (runs nothing).

    python3 -m study.models_cost results --csv results/work_precision_models.csv --readme docs/wcsph_limit.md

Joins what two studies measured: the error of each model at each resolution (study.wcsph, `make validation-wcsph`:
still water against the exact hydrostatic profile, the dam-mm front against Martin & Moyce's experiment) and the
one-thread rate of each model's fastest rung at each size (the starter's list family in study.limit, `make sweep
SWEEP=large`; WcsphSimd or WcsphPar in study.wcsph_limit, `make sweep-wcsph`). A run's cost is its particle-steps over
that rate: seconds on one core of this VM, had the run been made with the fast rung (the validation runs used the
models' parallel O(n) rungs, ParBin and WCSPH; the fast rungs' physics is the same, within their gates). The rate is
interpolated in log n between the limit sweeps' sizes and held at the nearest one outside them (the validation's
particle counts are mostly below the sweeps'; the rates vary by under 2x over 16,900 to 1e6 particles).

Writes the CSV (one row per model x case x resolution), the table models-cost and the front page's sentence
(models-cost-finding) generated from the same numbers. plots/work_precision_models.py draws the figure.
"""
import math
import sys

from study import cli, csvfiles
from study.pages import add_pages_argument, splice
from study.wcsph import MM_HEIGHT, MM_WIDTH, MODELS, G, sound_speed

# Each model's candidates for its fastest rung: the list family (the fastest of them at each n, one thread).
FAST = {"starter": ["verlet", "soa", "gather", "simd", "simdpar", "idorder", "rows"], "wcsph": ["wcsphsimd", "wcsphpar"]}


def rates(rows, rungs):
    """[(n, particle-steps/s)] of the fastest of `rungs` on one thread at each n."""
    best = {}
    for r in rows:
        if r["rung"] in rungs and r["threads"] == "1":
            n, rate = int(r["n"]), float(r["M_particle_steps_per_s"]) * 1e6
            if rate > best.get(n, (0, ""))[0]:
                best[n] = (rate, r["rung"])
    return sorted((n, rate, rung) for n, (rate, rung) in best.items())


def rate_at(table, n):
    """The rate at n: interpolated in log n, held outside the table."""
    if n <= table[0][0]:
        return table[0][1]
    if n >= table[-1][0]:
        return table[-1][1]
    for (n0, r0, _), (n1, r1, _) in zip(table, table[1:]):
        if n0 <= n <= n1:
            w = math.log(n / n0) / math.log(n1 / n0)
            return math.exp((1 - w) * math.log(r0) + w * math.log(r1))
    return table[-1][1]


def front_particle_steps(model, N):
    """The dam-mm run of study.wcsph at N = 2 x level: its fluid particles and steps (its run() arithmetic)."""
    m = MODELS[model]
    dp = MM_HEIGHT / N
    n = round(MM_WIDTH / dp) * round(MM_HEIGHT / dp)
    dt = m["courant"] * m["ratio"] * dp / sound_speed(model, MM_HEIGHT)
    seconds = 3.2 / math.sqrt(2 * G / MM_WIDTH)
    return n, n * round(seconds / dt)


def main():
    ap = cli.parser(__doc__)
    ap.add_argument("results", help="the folder with wcsph_still.csv, wcsph_front_summary.csv, limit.csv and "
                                    "wcsph_limit.csv")
    ap.add_argument("--csv", required=True)
    add_pages_argument(ap)
    args = ap.parse_args()
    folder = args.results.rstrip("/")
    still = csvfiles.read(f"{folder}/wcsph_still.csv")
    front = csvfiles.read(f"{folder}/wcsph_front_summary.csv")
    limit_rows = {"starter": csvfiles.read(f"{folder}/limit.csv"), "wcsph": csvfiles.read(f"{folder}/wcsph_limit.csv")}
    tables = {m: rates(rows, FAST[m]) for m, rows in limit_rows.items()}
    rates_from = {m: f"commit `{rows[0].get('git_commit', '?')}`, {rows[0].get('date', '')[:10]}"
                  for m, rows in limit_rows.items() if rows}
    for model, table in tables.items():
        if not table:
            sys.exit(f"study.models_cost: no one-thread rate of {' or '.join(FAST[model])} in {folder}")

    out = []
    for r in still:
        if r["model"] not in tables:
            continue  # wcsph-R2 has no fast rung of its own timed at its ratio
        n, steps = int(r["n"]), int(r["particle_steps"])
        rate = rate_at(tables[r["model"]], n)
        out.append({"model": r["model"], "case": "still", "N": r["N"], "n": n, "particle_steps": steps,
                    "rate_M_per_s": f"{rate / 1e6:.1f}", "seconds_one_core": f"{steps / rate:.3g}",
                    "error": r["mean_abs_error"], "error_against": "exact hydrostatic pressure",
                    "provenance": r["provenance"]})
    for r in front:
        if r["model"] not in tables:
            continue
        n, steps = front_particle_steps(r["model"], int(r["N"]))
        rate = rate_at(tables[r["model"]], n)
        out.append({"model": r["model"], "case": "dam-mm front", "N": r["N"], "n": n, "particle_steps": steps,
                    "rate_M_per_s": f"{rate / 1e6:.1f}", "seconds_one_core": f"{steps / rate:.3g}",
                    "error": r["error_martin_moyce"], "error_against": "Martin & Moyce (1952)",
                    "provenance": r["provenance"]})
    fast = {m: "/".join(sorted({rung for _, _, rung in t})) for m, t in tables.items()}
    for row in out:
        row["fast_rung"] = fast[row["model"]]
        row["rate_provenance"] = rates_from[row["model"]]
    cols = ["model", "fast_rung", "case", "N", "n", "particle_steps", "rate_M_per_s", "seconds_one_core", "error",
            "error_against", "provenance", "rate_provenance"]
    csvfiles.write(args.csv, out, cols)
    print(f"wrote {args.csv}")

    lines = ["| case | model (fast rung) | N | n | particle-steps | seconds on one core | error |", "|---" * 7 + "|"]
    for row in out:
        lines.append(f"| {row['case']} | {row['model']} ({row['fast_rung']}) | {row['N']} | {row['n']:,} | "
                     f"{row['particle_steps']:.3g} | {row['seconds_one_core']} | {100 * float(row['error']):.2f}% |")
    lines += ["", "Errors: still water, the mean |p - rho0 g (H - y)| over rho0 g H after settling (study.wcsph); the "
                  "dam-mm front, the worst relative error of the ensemble-mean front against Martin & Moyce over "
                  "T = 0.8-3.1. Cost: the run's particle-steps over its model's fastest one-thread rate "
                  "(interpolated in n, held outside the sweeps' sizes). Sources: "
                  + "; ".join(sorted({row["provenance"] for row in out}))
                  + f"; rates from limit.csv ({rates_from['starter']}) and wcsph_limit.csv ({rates_from['wcsph']})."]
    finding = [sentence(out)]
    if args.readme:
        splice(args.readme, "models-cost", "\n".join(lines), "Speed against error across the models",
               "study.models_cost")
        splice(args.readme, "models-cost-finding", "\n".join(finding), "Speed against error across the models",
               "study.models_cost")


def sentence(rows):
    """Which model reaches a given error cheapest, case by case, from the table's own numbers."""
    parts = []
    for case in ("still", "dam-mm front"):
        by_model = {m: [r for r in rows if r["case"] == case and r["model"] == m] for m in ("starter", "wcsph")}
        if not all(by_model.values()):
            continue
        best = {m: min(rs, key=lambda r: float(r["error"])) for m, rs in by_model.items()}
        cheap = {m: min(rs, key=lambda r: float(r["seconds_one_core"])) for m, rs in by_model.items()}
        s, w = best["starter"], cheap["wcsph"]
        if case == "still":
            parts.append(f"for still water, wcsph's cheapest run ({w['seconds_one_core']} s on one core at N = "
                         f"{w['N']}) is within {100 * float(w['error']):.2f}% of the exact pressure, where the "
                         f"starter's best ({s['seconds_one_core']} s at N = {s['N']}) is off by "
                         f"{100 * float(s['error']):.0f}%")
        else:
            ws, sc = best["wcsph"], cheap["starter"]
            winner = "the starter" if float(sc["error"]) <= float(ws["error"]) else "wcsph"
            parts.append(f"for the dam-break front against Martin & Moyce, {winner} gets there cheaper: the "
                         f"starter's cheapest run ({sc['seconds_one_core']} s at N = {sc['N']}) is within "
                         f"{100 * float(sc['error']):.1f}%, wcsph's best ({ws['seconds_one_core']} s at N = "
                         f"{ws['N']}) within {100 * float(ws['error']):.1f}%")
    return ("Speed against error across the models (one core, each model's fastest rung; the table above): "
            + "; ".join(parts) + ".")


if __name__ == "__main__":
    main()
