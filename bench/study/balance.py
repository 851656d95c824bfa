"""Load balancing by work (issue 11): `make bench-balance`.

    python3 -m study.balance BUILD [--sizes 0.005,0.0025] [--times 0.1,0.3] [--threads 2,4,8,16,64] [--repeats 5]
                             [--csv build/results/balance.csv] [--readme PAGE ...]
    python3 -m study.balance BUILD --from-csv results/balance.csv --readme PAGE ...   # the table again, no runs

Runs build/bin/sph_balance (bench/balance.cpp: per-column costs of the dam break timed on one thread, then the
step time LoadBal's count-balanced and WorkBal's work-balanced column ranges would take at each thread count,
phase by phase) and writes the CSV and the balance table: the imbalance (predicted step time over the ideal
total / threads) of each partition. Then both rungs are timed side by side on this machine's 2 threads by
sph_bench (the ladder's workload: the dam warmed 0.1 s; 5 interleaved repetitions, validated first).
Writes --csv (one row per size, time and thread count, with the provenance and --repeats) and, beside it,
_timed.csv (the 2-thread timings); --from-csv reads both back.
"""
import csv
import io
import os
import subprocess
import sys
import tempfile

from study import cli, csvfiles, gbench, provenance, runner
from study.pages import add_pages_argument, splice_or_print


def timed(build, sizes, tmp):
    """{(rung, n): ms per step} of loadbal and workbal on 2 threads, from sph_bench."""
    out = os.path.join(tmp, "balance_bench.json")
    flags = [f"--sizes={sizes}", "--rungs=loadbal,workbal", "--max-threads=2", "--benchmark_repetitions=5",
             "--benchmark_report_aggregates_only=true", "--benchmark_min_time=0.2",
             "--benchmark_enable_random_interleaving=true"]
    runner.bench(build, flags, out, "balance", env=dict(os.environ, OMP_WAIT_POLICY="passive"))
    _, points = gbench.points(out, "balance")
    return {(rung, n): ms for (rung, threads), at in gbench.medians_by_size(points).items() if threads == 2
            for n, ms, _ in at}


def table(rows, ms, repeats, stamp):
    """The balance table: rows are sph_balance's (strings, as its CSV holds them), ms {(rung, n): ms per step} the
    2-thread timings, repeats sph_balance's --repeats, stamp the run's commit and date."""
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
              f"count. Per-column costs timed on one thread, minimum of {repeats}; {stamp}. "
              "Every row is in the CSV."]
    lines += ["", "Measured on this machine's 2 threads (sph_bench, the dam warmed 0.1 s, median of 5 interleaved "
              "repetitions): " + "; ".join(
                  f"n = {n:,}: LoadBal {ms[('loadbal', n)]:.3g} ms/step, WorkBal {ms[('workbal', n)]:.3g} "
                  f"({ms[('loadbal', n)] / ms[('workbal', n)]:.2f}x)"
                  for n in sorted({n for _, n in ms}) if ("loadbal", n) in ms and ("workbal", n) in ms) + "."]
    return "\n".join(lines)


def write_table(pages, rows, ms, repeats, stamp):
    splice_or_print(pages, "balance", table(rows, ms, repeats, stamp), "Load balancing by work (make bench-balance)",
                    "study.balance")


def retable(args):
    """--from-csv: the table of a recorded run from its CSV and the _timed.csv beside it, running nothing."""
    timed_csv = args.from_csv.replace(".csv", "_timed.csv")
    rows, timed_rows = csvfiles.recorded("balance", args.from_csv, timed_csv)
    ms = {(r["rung"], int(r["n"])): float(r["ms_per_step"]) for r in timed_rows if int(r["threads"]) == 2}
    repeats = rows[0].get("repeats")
    if not repeats:  # a CSV written before the column: the table says the --repeats given here (the default's 5)
        repeats = args.repeats
        print(f"balance: {args.from_csv} does not record sph_balance's --repeats; the table says {repeats} "
              "(--repeats)", file=sys.stderr)
    write_table(args.readme, rows, ms, repeats, rows[0]["provenance"])


def main():
    ap = cli.parser(__doc__)
    ap.add_argument("build")
    ap.add_argument("--sizes", default="0.005,0.0025")
    ap.add_argument("--times", default="0.1,0.3")
    ap.add_argument("--threads", default="2,4,8,16,64")
    ap.add_argument("--repeats", default="5")
    ap.add_argument("--csv", default="build/results/balance.csv")
    ap.add_argument("--from-csv", metavar="CSV", help="write the table again from an earlier --csv (and the _timed.csv "
                                                      "beside it), running nothing")
    add_pages_argument(ap)
    args = ap.parse_args()
    if args.from_csv:
        return retable(args)
    exe = runner.exe(args.build, "sph_balance")
    if runner.missing(args.build, ["sph_balance"]):
        sys.exit(f"balance: error: {exe} not found (build first)")
    print(f"balance: timing every column at h = {args.sizes}, t = {args.times}", file=sys.stderr, flush=True)
    r = subprocess.run([exe, f"--sizes={args.sizes}", f"--times={args.times}", f"--threads={args.threads}",
                        f"--repeats={args.repeats}"], capture_output=True, text=True)
    if r.returncode != 0:
        print(f"balance: error: sph_balance failed (exit {r.returncode}): {r.stderr.strip()[-400:]}", file=sys.stderr)
        sys.exit(r.returncode)
    rows = list(csv.DictReader(io.StringIO(r.stdout)))
    print("balance: timing loadbal and workbal on 2 threads", file=sys.stderr, flush=True)
    with tempfile.TemporaryDirectory(prefix="sph-balance-") as tmp:
        ms = timed(args.build, args.sizes, tmp)
    stamp = provenance.stamp()
    csvfiles.write(args.csv, [{**row, "provenance": stamp, "repeats": args.repeats} for row in rows])
    timed_csv = args.csv.replace(".csv", "_timed.csv")
    with open(timed_csv, "w", newline="") as f:  # the measured 2-thread points
        w = csv.writer(f)
        w.writerow(["rung", "n", "threads", "ms_per_step", "provenance"])
        for (rung, n), value in sorted(ms.items()):
            w.writerow([rung, n, 2, f"{value:.4f}", stamp])
    print(f"balance: wrote {args.csv} and {timed_csv}", file=sys.stderr)
    if args.readme:
        write_table(args.readme, rows, ms, args.repeats, stamp)


if __name__ == "__main__":
    main()
