#!/usr/bin/env python3
"""Load balancing by work (issue 11): `make bench-balance`.

    bench/balance.py BUILD [--sizes 0.005,0.0025] [--times 0.1,0.3] [--threads 2,4,8,16,64] [--repeats 5]
                     [--csv build/results/balance.csv] [--readme PAGE ...]

Runs build/bin/sph_balance (bench/balance.cpp: per-column costs of the dam break timed on one thread, then the
step time LoadBal's count-balanced and WorkBal's work-balanced column ranges would take at each thread count,
phase by phase) and writes the CSV and the balance table: the imbalance (predicted step time over the ideal
total / threads) of each partition. The measured 2-thread rates of both rungs are the sweep's (make sweep).
"""
import argparse
import csv
import io
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from readme_table import add_pages_argument, commit_and_date, splice  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("build")
    ap.add_argument("--sizes", default="0.005,0.0025")
    ap.add_argument("--times", default="0.1,0.3")
    ap.add_argument("--threads", default="2,4,8,16,64")
    ap.add_argument("--repeats", default="5")
    ap.add_argument("--csv", default="build/results/balance.csv")
    add_pages_argument(ap)
    args = ap.parse_args()
    exe = os.path.join(args.build, "bin", "sph_balance")
    if not os.access(exe, os.X_OK):
        sys.exit(f"balance: error: {exe} not found (build first)")
    print(f"balance: timing every column at h = {args.sizes}, t = {args.times}", file=sys.stderr, flush=True)
    r = subprocess.run([exe, f"--sizes={args.sizes}", f"--times={args.times}", f"--threads={args.threads}",
                        f"--repeats={args.repeats}"], capture_output=True, text=True)
    if r.returncode != 0:
        print(f"balance: error: sph_balance failed (exit {r.returncode}): {r.stderr.strip()[-400:]}", file=sys.stderr)
        sys.exit(r.returncode)
    rows = list(csv.DictReader(io.StringIO(r.stdout)))
    commit, date = commit_and_date()
    stamp = f"commit `{commit or 'unknown'}`, {date}"
    os.makedirs(os.path.dirname(args.csv) or ".", exist_ok=True)
    with open(args.csv, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]) + ["provenance"])
        w.writeheader()
        for row in rows:
            w.writerow({**row, "provenance": stamp})
    print(f"balance: wrote {args.csv}", file=sys.stderr)
    if args.readme:
        teams = sorted({int(x["threads"]) for x in rows})
        head = "| n | t (s) | columns | " + " | ".join(f"{p} threads" for p in teams) + " |"
        lines = ["Imbalance (predicted step time / ideal) of the column ranges balanced by particle count (LoadBal) / "
                 "by estimated work (WorkBal) / by the timed costs themselves (partitionJobs given exact weights):", "", head,
                 "|---|---|---|" + "---|" * len(teams)]
        for key in dict.fromkeys((x["n"], x["t"]) for x in rows):
            at = {int(x["threads"]): x for x in rows if (x["n"], x["t"]) == key}
            first = next(iter(at.values()))
            cells = [f"{float(at[p]['imbalance_count']):.2f} / {float(at[p]['imbalance_work']):.2f} / "
                     f"{float(at[p]['imbalance_measured']):.2f}" for p in teams]
            lines.append(f"| {int(key[0]):,} | {float(key[1]):g} | {first['columns']} | " + " | ".join(cells) + " |")
        better = sum(float(x["imbalance_work"]) < float(x["imbalance_count"]) - 0.01 for x in rows)
        worse = sum(float(x["imbalance_work"]) > float(x["imbalance_count"]) + 0.01 for x in rows)
        ratios = [float(x["imbalance_count"]) / float(x["imbalance_measured"]) for x in rows]
        lines += ["", f"Balancing by estimated work is better than by count (by more than 0.01) in {better} of "
                  f"{len(rows)} cases and worse in {worse}; by the timed costs, the predicted step is between "
                  f"{100 * (1 - 1 / max(ratios)):.0f}% shorter and {100 * (1 / min(ratios) - 1):.0f}% longer than by "
                  f"count. Per-column costs timed on one thread, minimum of {args.repeats}; {stamp}. "
                  "Every row is in the CSV."]
        splice(args.readme, "balance", "\n".join(lines), "Load balancing by work (make bench-balance)",
               "bench/balance.py")


if __name__ == "__main__":
    main()
