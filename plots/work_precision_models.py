#!/usr/bin/env python3
"""Speed against error across the two physics models, from study.models_cost's CSV: nothing is run.

    plots/work_precision_models.py results/work_precision_models.csv -o plots/work_precision_models.png

One panel per case (still water against the exact hydrostatic pressure; the dam-mm front against Martin & Moyce):
log error against log seconds on one core with each model's fastest rung, one line per model through its
resolutions (labelled N, particles per water height). Read it as a work-precision diagram: for a target error,
the leftmost point below it is the cheapest way there.
"""
import requires

requires.modules("numpy", "matplotlib")
import matplotlib.pyplot as plt  # noqa: E402

import style  # noqa: E402

COLOURS = {"starter": "tab:orange", "wcsph": "tab:blue"}
CASES = (("still", "still water: mean |p - rho0 g (H - y)| / (rho0 g H)"),
         ("dam-mm front", "dam-mm front: worst error against Martin & Moyce"))


def main():
    args = style.arguments(__doc__, "csv", "plots/work_precision_models.png")
    rows = style.read_csv(args.csv, required=("model", "fast_rung", "case", "N", "seconds_one_core", "error"))
    fig, axes = plt.subplots(1, len(CASES), figsize=(11, 4.4))
    for ax, (case, title) in zip(axes, CASES):
        for model in ("starter", "wcsph"):
            pts = sorted(((float(r["seconds_one_core"]), float(r["error"]), r["N"], r["fast_rung"]) for r in rows
                          if r["case"] == case and r["model"] == model))
            if not pts:
                continue
            xs, ys = [p[0] for p in pts], [p[1] for p in pts]
            ax.plot(xs, ys, "o-", color=COLOURS[model], label=f"{model} ({pts[0][3]})")
            for x, y, N, _ in pts:
                ax.annotate(f"N = {N}", (x, y), textcoords="offset points", xytext=(4, 4), fontsize=7)
        style.logxy(ax, xlabel="seconds on one core (fastest rung)", ylabel="error")
        ax.set_title(title, fontsize=9)
        ax.legend(fontsize=8)
    fig.suptitle("Speed against error across the models: each run costed at its model's fastest one-thread rate\n"
                 f"(errors: {rows[0].get('provenance', '')}; rates: "
                 + "; ".join(sorted({r.get('rate_provenance', '?') for r in rows})) + ")", fontsize=9)
    style.save(fig, args.output)


if __name__ == "__main__":
    main()
