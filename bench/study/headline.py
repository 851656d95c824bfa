"""The front page's ladder table: every rung of the registry with its delta and one headline figure, the
rate at one particle count, read from the curated results (never typed by hand).

    python3 -m study.headline --registry results/registry.tsv --n 16900 \
        --runs results/sweep.csv results/sweep_0578e61.csv results/limit.csv results/sweep_657c0e6.csv results/sweep_80ae805.csv \
        results/sweep_e8fdada.csv \
        --readme README.md [--check]

--runs lists result CSVs in order of preference: a rung's figure comes from the first that has a median row
for it at --n (the default sweep's CSV, study.summarise, or the large sweep's, study.limit), and the
table names the run (commit) and file it came from. A rung that a run recorded as skipped or refused at --n
says so. --check rewrites nothing: it exits 1 when the table in the page is not what the results give, which
is how the test suite keeps the front page and the committed results in agreement.
"""
import os
import shutil
import sys
import tempfile

from study import cli, csvfiles, registry
from study.pages import splice

BY = "study.headline"


def rates(path):
    """{(rung, n, threads): (M particle-steps/s or None, note, commit)} from a sweep or limit CSV."""
    out = {}
    try:
        rows = csvfiles.read(path)
    except OSError as e:
        sys.exit(f"{BY}: cannot read {path}: {e.strerror}")
    n_of_h = {r["h"]: r["n"] for r in rows if r.get("n") and r.get("h")}  # a skipped point has no n of its own
    for r in rows:
        key = (r["rung"], r.get("n") or n_of_h.get(r.get("h"), ""), r.get("threads", "1"))
        commit = r.get("git_commit", "?")
        if "M_particle_steps_per_s" in r:  # study.limit: one row per point, medians
            if r["M_particle_steps_per_s"]:
                out[key] = (float(r["M_particle_steps_per_s"]), "", commit)
        elif r.get("statistic") == "median" and r.get("status") == "ok":
            out[key] = (float(r["particle_steps_per_s"]) / 1e6, "", commit)
        elif r.get("statistic") == "skipped" and key not in out:  # skipped or refused: the reason's first clause
            reason = r.get("status", "")
            reason = reason.split(":", 1)[1] if reason.startswith("skipped:") else reason
            out[key] = (None, reason.split(";")[0].split(": ")[-1].strip(), commit)  # "24.9 GiB, over its budget"
    return out


def cell(value):
    if value is None:
        return "-"
    text = f"{value:#.3g}"  # three figures, trailing zeros kept (8.50), but no bare trailing point (102, not 102.)
    return text[:-1] if text.endswith(".") else text


def table(rungs, runs, n):
    lines = [f"| rung | report | kind | delta against its parent | M particle-steps/s at n = {n:,}, 1 thread "
             "| 2 threads | from |",
             "|---|---|---|---|---|---|---|"]
    for rung in rungs:
        found = None
        for path, data in runs:
            one = data.get((rung["ident"], str(n), "1"))
            if one is not None:
                found = (path, data, one)
                break
        if found is None:
            sys.exit(f"{BY}: no run in {', '.join(p for p, _ in runs)} has {rung['ident']} at n = {n}")
        path, data, (one_rate, note, commit) = found
        two = data.get((rung["ident"], str(n), "2"))
        two_cell = cell(two[0]) if rung["kind"] == "parallel" and two else ""
        first = cell(one_rate) if one_rate is not None else f"skipped ({note})"
        section = rung["section"]
        lines.append(f"| `{rung['ident']}` | {section} | {rung['kind']} | {rung['summary']} | {first} | {two_cell} "
                     f"| `{commit}`, `{os.path.basename(path)}` |")
    return "\n".join(lines)


def main():
    ap = cli.parser(__doc__)
    ap.add_argument("--registry", help="sph-naive --list output (default: build/bin/sph-naive --list)")
    ap.add_argument("--runs", nargs="+", required=True, help="result CSVs, most preferred first")
    ap.add_argument("--n", type=int, default=16900, help="the particle count of the headline figure")
    ap.add_argument("--readme", required=True, help="the page holding the headline-table markers")
    ap.add_argument("--check", action="store_true", help="exit 1 if the page's table differs; write nothing")
    args = ap.parse_args()
    rungs = registry.read(args.registry)
    body = table(rungs, [(p, rates(p)) for p in args.runs], args.n)
    if not args.check:
        splice([args.readme], "headline", body, heading="The ladder", by=BY)
        return
    with tempfile.TemporaryDirectory() as tmp:
        copy = os.path.join(tmp, "page.md")
        shutil.copyfile(args.readme, copy)
        splice([copy], "headline", body, heading="The ladder", by=BY)
        with open(copy) as a, open(args.readme) as b:
            if a.read() != b.read():
                sys.exit(f"{BY}: the headline table in {args.readme} is not what {', '.join(args.runs)} "
                         "give; regenerate it with `make headline`")
    print(f"{BY}: {args.readme}'s headline table agrees with the results", file=sys.stderr)


if __name__ == "__main__":
    main()
