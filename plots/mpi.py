#!/usr/bin/env python3
"""The MPI rung's figure from its CSVs (study.mpi --csv, and the _model.csv beside it): nothing is run.

    plots/mpi.py results/mpi.csv [--model results/mpi_model.csv] -o plots/mpi.png

Four panels: strong scaling (speedup over one rank against ranks, one line per n, the twin IdOrder on two
threads and the hybrid one rank x 2 threads as points at 2 cores; beyond the cores the ranks share them,
shaded), weak scaling (efficiency), where a step's time goes (compute, halo, migrate, output, per rank
count at the largest n), and the cost model's projected efficiency at 8-256 ranks (as built: all-to-all
exchanges, solid; neighbour-only, dashed).
"""
import argparse
from collections import defaultdict

import requires

requires.modules("numpy", "matplotlib")
import matplotlib.pyplot as plt  # noqa: E402

import style  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv")
    ap.add_argument("--model", help="the model CSV (default: the CSV's name with _model)")
    ap.add_argument("-o", "--output", default="plots/mpi.png")
    args = ap.parse_args()
    rows = style.read_csv(args.csv, required=("study", "kind", "ranks", "threads", "n", "ms_per_step", "compute_ms",
                                              "halo_ms", "migrate_ms", "output_ms", "cores", "provenance"))
    model = style.read_csv(args.model or args.csv.replace(".csv", "_model.csv"),
                           required=("n_per_rank", "ranks", "efficiency_as_built", "efficiency_neighbour"))
    cores = int(rows[0]["cores"])
    for r in rows:
        for k in ("ranks", "threads", "n"):
            r[k] = int(r[k])
        for k in ("ms_per_step", "compute_ms", "halo_ms", "migrate_ms", "output_ms"):
            r[k] = float(r[k])

    fig, axes = plt.subplots(2, 2, figsize=(11, 8))
    (strong, weak), (split, proj) = axes
    sizes = sorted({r["n"] for r in rows if r["study"] == "strong"})
    colours = plt.cm.viridis([0.15 + 0.7 * i / max(1, len(sizes) - 1) for i in range(len(sizes))])
    most = max(r["ranks"] for r in rows)
    for ax in (strong, weak):
        if most > cores:
            ax.axvspan(cores + 0.5, most + 0.5, color="grey", alpha=0.12)
            ax.text(cores + 0.6, 0.05, "ranks share\nthe cores", fontsize=7, transform=ax.get_xaxis_transform())
        ax.set_xticks(range(1, most + 1))
        ax.set_xlabel("MPI ranks (1 thread each)")
    for n, colour in zip(sizes, colours):
        at = {r["ranks"]: r for r in rows if r["study"] == "strong" and r["kind"] == "mpi" and r["n"] == n
              and r["threads"] == 1}
        base = at[1]["ms_per_step"]
        ranks = sorted(at)
        strong.plot(ranks, [base / at[k]["ms_per_step"] for k in ranks], "o-", color=colour, label=f"n = {n:,}")
        for r in rows:
            if r["study"] == "strong" and r["n"] == n and r["threads"] == 2 and r["kind"] != "simdpar":
                marker = "s" if r["kind"] == "twin" else "^"
                strong.plot([2], [base / r["ms_per_step"]], marker, color=colour, fillstyle="none", markersize=8)
    strong.plot([], [], "ks", fillstyle="none", label="IdOrder, 2 threads")
    strong.plot([], [], "k^", fillstyle="none", label="1 rank x 2 threads")
    strong.plot([1, min(cores, most)], [1, min(cores, most)], "k:", linewidth=1, label="ideal on the cores")
    strong.set_ylabel("speedup over one rank")
    strong.set_title("Strong scaling (fixed n)")
    strong.legend()

    weak_rows = sorted((r for r in rows if r["study"] == "weak"), key=lambda r: r["ranks"])
    if weak_rows:
        base = weak_rows[0]["ms_per_step"]
        weak.plot([r["ranks"] for r in weak_rows], [base / r["ms_per_step"] for r in weak_rows], "o-", color="C3")
        for r in weak_rows:
            weak.annotate(f"n = {r['n']:,}", (r["ranks"], base / r["ms_per_step"]), fontsize=7,
                          textcoords="offset points", xytext=(4, 4))
    weak.axhline(1, color="k", linestyle=":", linewidth=1)
    weak.set_ylim(0, 1.15)
    weak.set_ylabel("efficiency: time at 1 rank / time at R ranks")
    weak.set_title(f"Weak scaling ({weak_rows[0]['n']:,} particles per rank)" if weak_rows else "Weak scaling")

    n = sizes[-1]
    at = sorted((r for r in rows if r["study"] == "strong" and r["n"] == n), key=lambda r: (r["kind"], r["ranks"],
                                                                                             r["threads"]))
    names = {"twin": "IdOrder", "simdpar": "SimdPar"}
    labels = [names.get(r["kind"], f"{r['ranks']} rk") + f" x {r['threads']}t" for r in at]
    bottom = [0.0] * len(at)
    for key, colour in (("compute_ms", "C0"), ("halo_ms", "C1"), ("migrate_ms", "C2"), ("output_ms", "C7")):
        values = [r[key] for r in at]
        split.bar(range(len(at)), values, bottom=bottom, color=colour, label=key.replace("_ms", ""))
        bottom = [b + v for b, v in zip(bottom, values)]
    split.set_xticks(range(len(at)))
    split.set_xticklabels(labels, rotation=30, fontsize=7)
    split.set_ylabel("ms per step (rank 0)")
    split.set_title(f"Where a step goes, n = {n:,}")
    split.legend()

    by_n = defaultdict(list)
    for m in model:
        by_n[float(m["n_per_rank"])].append((int(m["ranks"]), float(m["efficiency_as_built"]),
                                             float(m["efficiency_neighbour"])))
    for i, (n_rank, points) in enumerate(sorted(by_n.items())):
        points.sort()
        ranks = [p[0] for p in points]
        proj.plot(ranks, [100 * p[1] for p in points], "o-", color=f"C{i}", label=f"{n_rank:,.0f} per rank, as built")
        proj.plot(ranks, [100 * p[2] for p in points], "o--", color=f"C{i}", fillstyle="none",
                  label=f"{n_rank:,.0f} per rank, neighbour-only")
    proj.set_xscale("log", base=2)
    proj.set_ylim(0, 105)
    proj.set_xlabel("ranks on a cluster (projected)")
    proj.set_ylabel("parallel efficiency (%)")
    proj.set_title("Cost model: compute / (compute + halo)")
    proj.legend(fontsize=6.5)

    fig.suptitle(f"The MPI rung (sph-mpi), dam break; {rows[0]['provenance'].replace('`', '')}", fontsize=10)
    fig.tight_layout()
    style.save(fig, args.output)


if __name__ == "__main__":
    main()
