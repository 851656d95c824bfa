#!/usr/bin/env python3
"""The convergence study's figures from its CSV (study.convergence --csv): nothing is run.

    plots/convergence.py results/convergence.csv [--registry results/registry.tsv] -o plots/convergence.png
                         [--order-output plots/convergence_order.png]

convergence.png, work-precision over resolution: one panel per observable and target (dam-mm front, centre
of mass and energies; still-water slope and profile; against experiment or hydrostatics, and against the
fine reference), log error of the ensemble mean (16-84% bootstrap bars) against log wall seconds per
simulated second of one run, one series per rung along h (the shared colours and markers; filled float,
open double; dashed parallel), the h of each point written beside the reference rung's, the Pareto front
(black dashed) and each point's noise floor (grey: what finite ensembles leave by chaos alone; a point above
it is a measured error).

convergence_order.png: the same errors against h (log-log) with the fitted C h^p of each rung and its p, and
one panel in dt at fixed h.
"""
import argparse
import math

import requires

requires.modules("numpy", "matplotlib")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import NullFormatter  # noqa: E402

import style  # noqa: E402
from study.convergence.measures import MEASURES  # noqa: E402  (the study's one list of measures and names)

REQUIRED = ("kind", "study", "scene", "rung", "precision", "h", "dt", "status", "observable", "target", "error",
            "error_lo", "error_hi", "noise_floor", "s_per_sim_s", "order", "order_se", "order_lo", "order_hi",
            "fit_log_c", "members", "ref_rung", "ref_h", "commit", "date")
NUM = ("h", "dt", "error", "error_lo", "error_hi", "noise_floor", "s_per_sim_s", "order", "order_se", "order_lo",
       "order_hi", "fit_log_c", "members", "ref_h", "ref_dt")
BUDGETS = (0.05, 0.1, 0.2)


def pareto(points):
    """(cost, error) pairs that no other beats in both."""
    front = []
    for c, e in sorted(points, key=lambda p: (p[1], p[0])):
        if not front or c < front[-1][0]:
            front.append((c, e))
    return front


def series_keys(rows, rungs):
    keys = []
    for r in rows:
        k = (r["rung"], r["precision"])
        if k not in keys:
            keys.append(k)
    order = {ident: i for i, ident in enumerate(rungs.sort(k[0] for k in keys))}
    return sorted(keys, key=lambda k: (order[k[0]], k[1] != "float"))


def draw_series(ax, rungs, key, xs, ys, lo, hi, label):
    ident, precision = key
    kw = rungs.kw(ident, label=label)
    kw["mfc"] = kw["color"] if precision == "float" else "white"
    ax.errorbar(xs, ys, yerr=[[max(y - l, 0) for y, l in zip(ys, lo)], [max(u - y, 0) for y, u in zip(ys, hi)]],
                capsize=2, elinewidth=0.8, **kw)


def floor_patch(ax, xs, floors, bottom):
    pts = sorted((x, f) for x, f in zip(xs, floors) if math.isfinite(f) and f > 0)
    if pts:
        ax.fill_between([x for x, _ in pts], [bottom] * len(pts), [f for _, f in pts], color="0.8", alpha=0.6,
                        lw=0, zorder=0, step=None)
        ax.plot([x for x, _ in pts], [f for _, f in pts], "_", color="0.45", ms=9, mew=1.5, zorder=1)


def label_of(key, rungs):
    ident, precision = key
    return rungs.name(ident) + (" (double)" if precision == "double" else "")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv")
    ap.add_argument("--registry", help="the rung registry TSV (default: registry.tsv in the results folder)")
    ap.add_argument("-o", "--output", default="plots/convergence.png", help="the work-precision figure")
    ap.add_argument("--order-output", help="the convergence figure (default: OUTPUT with _order before .png)")
    args = ap.parse_args()
    order_out = args.order_output or (args.output[:-4] if args.output.endswith(".png") else args.output) + \
        "_order.png"
    rows = style.read_csv(args.csv, required=REQUIRED)
    for r in rows:
        for k in NUM:
            r[k] = style.number(r.get(k))
    errs = [r for r in rows if r["kind"] == "error" and r["status"] == "ok" and math.isfinite(r["error"])]
    h_errs = [r for r in errs if r["study"] == "h"]
    if not h_errs:
        style.fail(f"{args.csv}: no error rows of the h study (every point failed or was skipped?)")
    rungs = style.Rungs(args.registry, near=args.csv, seen=[r["rung"] for r in rows])
    keys = series_keys(h_errs, rungs)
    ref_rung = rows[0]["ref_rung"]
    ref_key = (ref_rung[:-4], "double") if ref_rung.endswith("-f64") else (ref_rung, "float")
    stamp = f"commit {rows[0]['commit']}, {rows[0]['date']}"
    measures = [m for m in MEASURES if any(r["observable"] == m[0] and r["target"] == m[1] for r in h_errs)]

    # the work-precision diagram over resolution
    cols = 5 if len(measures) > 6 else 3
    nrow = math.ceil(len(measures) / cols)
    fig, axes = plt.subplots(nrow, cols, figsize=(4.3 * cols, 3.9 * nrow), squeeze=False)
    for ax, (obs, target, title) in zip(axes.flat, measures):
        here = [r for r in h_errs if r["observable"] == obs and r["target"] == target and r["error"] > 0]
        if not here:
            ax.set_visible(False)
            continue
        bottom = min(min(r["error"] for r in here), min((r["noise_floor"] for r in here if r["noise_floor"] > 0),
                                                        default=1)) / 3
        for key in keys:
            s = sorted((r for r in here if (r["rung"], r["precision"]) == key), key=lambda r: -r["h"])
            if not s:
                continue
            xs = [r["s_per_sim_s"] for r in s]
            floor_patch(ax, xs, [r["noise_floor"] for r in s], bottom)
            draw_series(ax, rungs, key, xs, [r["error"] for r in s], [r["error_lo"] for r in s],
                        [r["error_hi"] for r in s], label_of(key, rungs))
            if key == ref_key:
                for r in s:
                    ax.annotate(f"h={r['h']:g}", (r["s_per_sim_s"], r["error"]), textcoords="offset points",
                                xytext=(4, 4), fontsize=6.5, color="0.25")
        front = pareto([(r["s_per_sim_s"], r["error"]) for r in here])
        xs, ys = [], []
        for c, e in front:
            xs += [c, c]
            ys += [ys[-1] if ys else e, e]
        ax.plot(xs, ys, "k--", lw=1.1, zorder=3)
        for b in BUDGETS:
            ax.axhline(b, color="0.6", lw=0.6, ls=":", zorder=0)
        style.logxy(ax, "wall s per simulated s, one run", "error of the ensemble mean")
        ax.set_ylim(bottom=bottom)
        ax.set_title(title, fontsize=8.5)
    for ax in list(axes.flat)[len(measures):]:
        ax.set_visible(False)
    handles = [plt.Line2D([], [], **{**rungs.kw(k[0], label=label_of(k, rungs)),
                                      "mfc": rungs.colour(k[0]) if k[1] == "float" else "white"}) for k in keys]
    handles += [plt.Line2D([], [], color="k", ls="--", label="Pareto front"),
                plt.Rectangle((0, 0), 1, 1, color="0.8", label="noise floor of each point (ensemble spread)"),
                plt.Line2D([], [], color="0.6", ls=":", label="5%, 10%, 20%")]
    handles += rungs.key([k[0] for k in keys])
    fig.legend(handles=handles, loc="center left", bbox_to_anchor=(1.0, 0.5), fontsize=8, frameon=False)
    members = {r["scene"]: int(r["members"]) for r in h_errs}
    fig.suptitle(f"Work-precision over resolution (make convergence): error of {members.get('dam-mm', '?')}-run "
                 f"(dam-mm) and {members.get('still', '?')}-run (still) ensemble means against wall time; "
                 f"each series runs h from coarse (left) to fine; {stamp}", fontsize=10)
    style.save(fig, args.output)

    # error against h with the fitted orders, and one panel in dt
    orders = [r for r in rows if r["kind"] == "order"]
    dt_errs = [r for r in errs if r["study"] == "dt" and r["error"] > 0]
    panels = len(measures) + (1 if dt_errs else 0)
    cols = 4
    nrow = math.ceil(panels / cols)
    fig, axes = plt.subplots(nrow, cols, figsize=(4.3 * cols, 3.8 * nrow), squeeze=False)
    flat = list(axes.flat)
    for ax, (obs, target, title) in zip(flat, measures):
        here = [r for r in h_errs if r["observable"] == obs and r["target"] == target and r["error"] > 0]
        for key in keys:
            s = sorted((r for r in here if (r["rung"], r["precision"]) == key), key=lambda r: -r["h"])
            if not s:
                continue
            hs = [r["h"] for r in s]
            o = next((r for r in orders if r["study"] == "h" and (r["rung"], r["precision"]) == key
                      and r["observable"] == obs and r["target"] == target), None)
            text = label_of(key, rungs)
            if o and math.isfinite(o["order"]):
                half = (o["order_hi"] - o["order_lo"]) / 2 if math.isfinite(o["order_lo"]) else 0
                text += f": p = {o['order']:.2f} ± {math.hypot(o['order_se'], half):.2f}"
            draw_series(ax, rungs, key, hs, [r["error"] for r in s], [r["error_lo"] for r in s],
                        [r["error_hi"] for r in s], text)
            if o and math.isfinite(o["order"]) and math.isfinite(o["fit_log_c"]):
                ax.plot(hs, [math.exp(o["fit_log_c"]) * h ** o["order"] for h in hs], color=rungs.colour(key[0]),
                        lw=0.8, ls=":")
            if key == ref_key:
                floor_patch(ax, hs, [r["noise_floor"] for r in s],
                            min(min(r["error"] for r in here), min((r["noise_floor"] for r in here
                                                                    if r["noise_floor"] > 0), default=1)) / 3)
        style.logxy(ax, "h", "error of the ensemble mean")
        ax.set_title(title, fontsize=8.5)
        ax.legend(fontsize=6)
    if dt_errs:
        ax = flat[len(measures)]
        for i, (obs, target, title) in enumerate(m for m in MEASURES if not m[0].startswith("still")):
            s = sorted((r for r in dt_errs if r["observable"] == obs and r["target"] == target), key=lambda r: -r["dt"])
            if not s:
                continue
            o = next((r for r in orders if r["study"] == "dt" and r["observable"] == obs
                      and r["target"] == target), None)
            text = title.replace("dam-mm ", "").replace(" vs the reference", "")
            if o and math.isfinite(o["order"]):
                half = (o["order_hi"] - o["order_lo"]) / 2 if math.isfinite(o["order_lo"]) else 0
                text += f": p = {o['order']:.2f} ± {math.hypot(o['order_se'], half):.2f}"
            colour = plt.get_cmap("tab10")(i)
            dts = [r["dt"] for r in s]
            ax.errorbar(dts, [r["error"] for r in s], yerr=[[max(r["error"] - r["error_lo"], 0) for r in s],
                                                            [max(r["error_hi"] - r["error"], 0) for r in s]],
                        marker="o", color=colour, capsize=2, lw=1, label=text)
            ax.plot(dts, [r["noise_floor"] for r in s], "_", color=colour, ms=9, mew=1.5)
        style.logxy(ax, "dt (s)", "error of the ensemble mean")
        ax.xaxis.set_minor_formatter(NullFormatter())
        ax.set_title(f"dam-mm in dt at h = {dt_errs[0]['h']:g} ({dt_errs[0]['rung']}; bars: floors)", fontsize=8.5)
        ax.legend(fontsize=6)
    for ax in flat[panels:]:
        ax.set_visible(False)
    ref_h = rows[0]["ref_h"]
    fig.suptitle(f"Convergence (make convergence): error against h at spacing ratio 1.3, c0 dt/h fixed, against "
                 f"the {ref_rung} ensemble at h = {ref_h:g} (dam-mm) and against experiment; dotted: the fitted "
                 f"C h^p; grey: the noise floor; {stamp}", fontsize=10)
    style.save(fig, order_out)


if __name__ == "__main__":
    main()
