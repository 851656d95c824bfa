#!/usr/bin/env python3
"""The work-precision diagram from an accuracy CSV (study.accuracy --csv): nothing is run.

    plots/work_precision.py results/accuracy.csv [--registry results/registry.tsv] -o plots/work_precision.png

Log error (RMS position difference from sph-naive-f64, or the wcsph model's sph-wcsph-f64 for a CSV of
`make accuracy-wcsph` (its physics column), lattice spacings, at the CSV's t_eval) against
log wall seconds per simulated second, one panel per h: one colour per rung (the shared style), the
marker's shape is the time step (c0 dt/h), filled for float and open for double; the Pareto front
(dashed) and the noise floor of the 1e-6-perturbed ensemble (grey band).
"""

import requires

requires.modules("numpy", "matplotlib")
import matplotlib.pyplot as plt  # noqa: E402

import style  # noqa: E402

COURANT_MARKERS = {0.1: "o", 0.2: "s", 0.4: "^"}
NUMERIC = ("h", "courant_target", "error", "s_per_sim_s", "noise_floor_lo", "noise_floor_hi", "t_eval", "threads")


def pareto(points):
    """The points no other point beats in both error and time (smaller is better in both)."""
    front = []
    for p in sorted(points, key=lambda q: (q["error"], q["s_per_sim_s"])):
        if not front or p["s_per_sim_s"] < front[-1]["s_per_sim_s"]:
            front.append(p)
    return front


def main():
    args = style.arguments(__doc__, "csv", "plots/work_precision.png")
    rows = style.read_csv(args.csv, required=("rung", "precision", "status") + NUMERIC)
    ok = [dict(r, **{k: float(r[k]) for k in NUMERIC}) for r in rows if r["status"] == "ok"]
    if not ok:
        style.fail(f"{args.csv}: no point ran (every row is skipped or failed)")
    rungs = style.Rungs(args.registry, near=args.csv, seen=[r["rung"] for r in rows])
    idents = rungs.sort(r["rung"] for r in ok)
    t_eval, threads = ok[0]["t_eval"], int(max(r["threads"] for r in ok))
    wcsph = rows[0].get("physics") == "wcsph"
    reference = "sph-wcsph-f64" if wcsph else "sph-naive-f64"
    target = "make accuracy-wcsph" if wcsph else "make accuracy"
    sizes = sorted({r["h"] for r in ok}, reverse=True)

    fig, axes = plt.subplots(1, len(sizes), figsize=(6.5 * len(sizes), 5.8), squeeze=False)
    for ax, h in zip(axes[0], sizes):
        here = [r for r in ok if r["h"] == h]
        ax.axvspan(here[0]["noise_floor_lo"], here[0]["noise_floor_hi"], color="0.85", zorder=0)
        for ident in idents:
            colour = rungs.colour(ident)
            for precision, fill in (("float", True), ("double", False)):
                series = sorted((r for r in here if r["rung"] == ident and r["precision"] == precision),
                                key=lambda r: r["courant_target"])
                if not series:
                    continue
                ax.plot([r["error"] for r in series], [r["s_per_sim_s"] for r in series], "-", lw=0.8,
                        color=colour, alpha=0.7)
                for r in series:
                    ax.plot(r["error"], r["s_per_sim_s"], COURANT_MARKERS.get(r["courant_target"], "o"), ms=6,
                            color=colour, mfc=colour if fill else "white")
        front = pareto(here)
        xs, ys = [], []
        for p in front:
            xs += [p["error"], p["error"]]
            ys += [ys[-1] if ys else p["s_per_sim_s"], p["s_per_sim_s"]]
        ax.plot(xs, ys, "k--", lw=1.2)
        style.logxy(ax, f"error: RMS position difference from {reference} (lattice spacings)",
                    f"wall seconds per simulated second ({threads} threads for parallel rungs)")
        ax.set_title(f"dam, h = {h:g} (n = {here[0]['n']}), error at t = {t_eval:g} s")
    handles = [plt.Line2D([], [], color=rungs.colour(i), marker="o", ls="-", label=rungs.name(i)) for i in idents]
    handles += [plt.Line2D([], [], color="k", marker=m, ls="", mfc="k", label=f"c0 dt/h = {c}")
                for c, m in COURANT_MARKERS.items()]
    handles += [plt.Line2D([], [], color="k", marker="o", ls="", mfc="k", label="float (filled)"),
                plt.Line2D([], [], color="k", marker="o", ls="", mfc="white", label="double (open)"),
                plt.Line2D([], [], color="k", ls="--", label="Pareto front"),
                plt.Rectangle((0, 0), 1, 1, color="0.85", label="noise floor (1e-6 spacing ensemble)")]
    fig.legend(handles=handles, loc="center left", bbox_to_anchor=(1.0, 0.5), fontsize=8, frameon=False)
    fig.suptitle(f"Work-precision ({target}): rungs x float/double x time step")
    style.save(fig, args.output)


if __name__ == "__main__":
    main()
