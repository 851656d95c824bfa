"""The convergence study's three tables (error budgets, errors over resolution, observed orders) from its CSV, and
their splice into the pages."""
from study import cli, csvfiles
from study.convergence.cells import label, order_text, pct
from study.convergence.findings import findings
from study.convergence.measures import BUDGETS, MEASURES
from study.pages import splice

refuse = cli.failer("convergence", 2)


def load(path):
    try:
        rows = csvfiles.read(path)
    except OSError as e:
        refuse(f"{path}: cannot read it ({e.strerror})")
    if not rows or "kind" not in rows[0]:
        refuse(f"{path}: not a convergence CSV")
    for r in rows:
        for k in ("h", "dt", "error", "error_lo", "error_hi", "noise_floor", "error_single_median", "error_single_max",
                  "s_per_sim_s", "order", "order_se", "order_lo", "order_hi", "order_ref_corrected", "ref_h", "ref_dt",
                  "members", "ref_members", "threads", "n", "points", "above_floor", "t_end"):
            try:
                r[k] = float(r[k])
            except (KeyError, TypeError, ValueError):
                r[k] = None
    return rows



def budget_table(rows, stamp):
    errs = [r for r in rows if r["kind"] == "error" and r["status"] == "ok" and r["study"] == "h"]
    members = {r["scene"]: int(r["members"]) for r in errs}
    head = ["to get", "with"] + [f"within {100 * b:g}%" for b in BUDGETS]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for obs, target, text in MEASURES:
        here = [r for r in errs if r["observable"] == obs and r["target"] == target and r["error"] is not None]
        if not here:
            continue
        finest = min(r["h"] for r in here)
        one, mean = [text, "one run"], ["", f"the mean of {int(here[0]['members'])} runs"]
        for budget in BUDGETS:
            single = [r for r in here if r["error_single_max"] is not None and r["error_single_max"] <= budget]
            if single:
                b = min(single, key=lambda r: r["s_per_sim_s"])
                one.append(f"{label(b)}, h = {b['h']:g}: {b['s_per_sim_s']:.3g} ({pct(b['error_single_max'])})")
            else:
                one.append(f"not at h ≥ {finest:g}")
            ens = [r for r in here if r["error"] <= budget and (r["noise_floor"] is None or r["noise_floor"] < budget)]
            if ens:
                b = min(ens, key=lambda r: r["s_per_sim_s"])
                m = int(b["members"])
                mean.append(f"{label(b)}, h = {b['h']:g}: {m} x {b['s_per_sim_s']:.3g} = {m * b['s_per_sim_s']:.3g} "
                            f"({pct(b['error'])}, floor {pct(b['noise_floor'])})")
            elif any(r["error"] <= budget for r in here):
                mean.append("only inside the noise floor")
            else:
                mean.append(f"not at h ≥ {finest:g}")
        lines += ["| " + " | ".join(one) + " |", "| " + " | ".join(mean) + " |"]
    lines += ["", "Each cell: the cheapest point of the work-precision diagram within the budget, its cost in wall "
              "seconds per simulated second (one run: the fastest of the members; 2 threads for parallel rungs) and, "
              "in brackets, its error. One run: every member of its ensemble was within the budget (the worst is "
              f"quoted). The mean of M runs (dam-mm: {members.get('dam-mm', '?')}, "
              f"still: {members.get('still', '?')}): "
              "the ensemble mean's error is within the budget and its noise floor below it; it costs M runs. " + stamp]
    return "\n".join(lines)


def errors_table(rows, stamp):
    ref_rung = next((r["ref_rung"] for r in rows if r.get("ref_rung")), "")
    errs = [r for r in rows if r["kind"] == "error" and r["status"] == "ok" and r["study"] == "h"
            and f"{r['rung']}{'-f64' if r['precision'] == 'double' else ''}" == ref_rung]
    hs = sorted({r["h"] for r in errs}, reverse=True)
    head = ["error of the ensemble mean (noise floor)"] + [f"h = {h:g}" for h in hs]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for obs, target, text in MEASURES:
        cells = [text]
        for h in hs:
            r = next((r for r in errs if r["observable"] == obs and r["target"] == target and r["h"] == h), None)
            cells.append(f"{pct(r['error'])} ({pct(r['noise_floor'])})" if r and r["error"] is not None else "")
        if any(cells[1:]):
            lines.append("| " + " | ".join(cells) + " |")
    slopes = {h: [r["still_slope"] for r in rows if r["kind"] == "run" and r["study"] == "h" and r["scene"] == "still"
                  and r["status"] == "ok" and float(r["h"]) == h and r["rung"] + ("-f64" if r["precision"] == "double"
                                                                               else "") == ref_rung]
              for h in hs}
    if any(slopes.values()):
        lines.append("| still: fitted slope / (rho0 g), members' range | " + " | ".join(
            f"{min(map(float, v)):.2f} - {max(map(float, v)):.2f}" if v else "" for v in slopes.values()) + " |")
    cost = {h: next((r["s_per_sim_s"] for r in errs if r["h"] == h and r["scene"] == "dam-mm"), None) for h in hs}
    lines.append("| dam-mm: s per simulated s, one run | " + " | ".join(f"{c:.3g}" if c else "" for c in cost.values())
                 + " |")
    ref = next((r for r in rows if r["kind"] == "run" and r["study"] == "reference" and r["scene"] == "dam-mm"), None)
    sref = next((r for r in rows if r["kind"] == "run" and r["study"] == "reference" and r["scene"] == "still"), None)
    lines += ["", f"`{ref_rung}`; the reference: `{ref_rung}` at h = {ref['h']:g} (dam-mm, n = {int(float(ref['n']))}, "
              f"{int(ref['ref_members'])} runs)" if ref else "", ""]
    if sref:
        lines[-2] += f" and h = {sref['h']:g} (still, n = {int(float(sref['n']))}, {int(sref['ref_members'])} runs)"
    lines[-2] += (". Front: the largest relative error over T = 0.8-2.6; centre of mass and energies: the RMS "
                  "difference over the run over the reference's excursion; still slope: relative; still profile: the "
                  f"layers' mean |p - p_ref| over rho0 g H. {stamp}")
    return "\n".join(line for line in lines if line is not None)


def orders_table(rows, stamp):
    orders = [r for r in rows if r["kind"] == "order"]
    h_orders = [r for r in orders if r["study"] == "h"]
    rungs = []
    for r in h_orders:
        key = (r["rung"], r["precision"])
        if key not in rungs:
            rungs.append(key)
    dt = [r for r in orders if r["study"] == "dt"]
    head = ["order p of the error"] + [f"in h: `{k}`" + (" (double)" if p == "double" else "") for k, p in rungs]
    if dt:
        head.append(f"in dt: `{dt[0]['rung']}`, h = {dt[0]['h']:g}")
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for obs, target, text in MEASURES:
        cells = [text]
        for key in rungs:
            r = next((r for r in h_orders if (r["rung"], r["precision"]) == key and r["observable"] == obs
                      and r["target"] == target), None)
            cells.append(f"{order_text(r)}: {r['verdict']}" if r else "")
        if dt:
            r = next((r for r in dt if r["observable"] == obs and r["target"] == target), None)
            cells.append(f"{order_text(r)}: {r['verdict']}" if r else "")
        if any(cells[1:]):
            lines.append("| " + " | ".join(cells) + " |")
    any_h = h_orders[0] if h_orders else None
    lines += ["", "p ± sigma: the least-squares slope of log(error) on log(h) (or log(dt)), sigma the fit's standard "
              "error and half the 16-84% range of p over bootstrap replicates of the ensembles, in quadrature; "
              "'converges' when p - 2 sigma > 0 with at least three points above their noise floor"
              + (f"; h = {any_h['hs'].replace(' ', ', ')} against h = {any_h['ref_h']:g}" if any_h else "")
              + (f"; dt = {dt[0]['hs'].replace(' ', ', ')} against dt = {dt[0]['ref_dt']:g}" if dt else "")
              + f". {stamp}"]
    lines += [""] + findings(rows)
    return "\n".join(lines)


def write_tables(pages, rows):
    commit, date, cpu = rows[0]["commit"], rows[0]["date"], rows[0]["cpu"]
    stamp = (f"Measured by `make convergence` (study.convergence), {cpu} ({rows[0]['cores']} cores), "
             f"commit `{commit}`, {date}; every run is a row of the CSV.")
    splice(pages, "convergence", budget_table(rows, stamp), "Error budgets over resolution (make convergence)",
           "study.convergence")
    splice(pages, "convergence-errors", errors_table(rows, stamp), "Errors over resolution (make convergence)",
           "study.convergence")
    splice(pages, "convergence-orders", orders_table(rows, stamp), "Observed orders (make convergence)",
           "study.convergence")

