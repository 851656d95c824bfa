#!/usr/bin/env python3
"""Miss rates per rung from results/cachegrind/summary.csv (the latest row per rung and size)."""
import argparse
import csv

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from readme_table import splice


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("summary")
    ap.add_argument("-o", "--output", default="plots/cachegrind.png")
    ap.add_argument("--readme", help="README whose cachegrind table to rewrite")
    args = ap.parse_args()
    latest = {}
    with open(args.summary) as f:
        for row in csv.DictReader(f):
            latest[(row["rung"], row["n"])] = row  # later rows replace earlier ones
    if not latest:
        raise SystemExit(f"{args.summary}: no rows")
    rows = list(latest.values())
    labels = [f"{r['rung']}\nn={r['n']}" for r in rows]
    fig, axes = plt.subplots(1, 2, figsize=(max(8, 0.7 * len(rows) + 2), 4))
    axes[0].bar(labels, [100 * float(r["d1_miss_rate"]) for r in rows], color="tab:blue")
    axes[0].set_ylabel("D1 miss rate (% of data references)")
    axes[1].bar(labels, [float(r["d1_misses_per_particle_step"]) for r in rows], color="tab:orange", label="D1")
    axes[1].bar(labels, [float(r["ll_misses_per_particle_step"]) for r in rows], color="tab:red", label="LL")
    axes[1].set_ylabel("misses per particle-step")
    axes[1].legend()
    for ax in axes:
        ax.tick_params(axis="x", labelsize=7, rotation=90)
        ax.grid(True, axis="y", alpha=0.3)
    fig.suptitle("Cachegrind, report's Table I caches (D1 32 KB 8-way, LL 4 MB 16-way), one thread", fontsize=10)
    fig.tight_layout()
    fig.savefig(args.output, dpi=110)
    print(f"wrote {args.output}")
    if args.readme:
        begin, end = "<!-- cachegrind-table:begin -->", "<!-- cachegrind-table:end -->"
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
        splice(args.readme, begin, end, "\n".join(lines))
        print(f"rewrote the cachegrind table in {args.readme}")


if __name__ == "__main__":
    main()
