"""The front page's ladder table: every rung of the registry with its delta and one headline figure, the
rate at one particle count, read from one curated run (never typed by hand).

    python3 -m study.headline --registry results/registry.tsv --n 16900 --run results/sweep.csv \
        --readme README.md [--check]

--run is the default sweep's CSV (study.summarise; `make sweep CURATE=1` writes it): every rung's figure comes
from it, so that no rate on the front page is read next to another run's (this machine moves absolute figures
between runs). A CSV that holds more than one commit, or lacks a rung of the registry at --n, is refused with
the command that fixes it. A rung that the run recorded as skipped or refused at --n says so. The line above
the table names the run: commit, date, CPU, cores, compiler and flags. --check rewrites nothing: it exits 1
when the block in the page is not what the run gives, which is how the test suite keeps the front page and the
committed results in agreement.
"""
import os
import shutil
import sys
import tempfile

from study import cli, registry
from study.curated import Run, cell
from study.pages import splice

BY = "study.headline"


def table(rungs, run, n):
    lines = [f"Every figure below comes from one run: {run.provenance()}; M particle-steps/s of the dam break in "
             f"motion at n = {n:,}.",
             "",
             "| rung | report | kind | delta against its parent | 1 thread | 2 threads |",
             "|---|---|---|---|---|---|"]
    for rung in rungs:
        ident = rung["ident"]
        skipped = run.skip_reason(ident, n)
        first = f"skipped ({skipped})" if skipped else cell(run.at(ident, n))
        two = cell(run.at(ident, n, 2)) if rung["kind"] == "parallel" else ""
        lines.append(f"| `{ident}` | {rung['section']} | {rung['kind']} | {rung['summary']} | {first} | {two} |")
    return "\n".join(lines)


def main():
    ap = cli.parser(__doc__)
    ap.add_argument("--registry", help="sph-naive --list output (default: build/bin/sph-naive --list)")
    ap.add_argument("--run", required=True, help="the curated sweep's CSV (results/sweep.csv)")
    ap.add_argument("--n", type=int, default=16900, help="the particle count of the headline figure")
    ap.add_argument("--readme", required=True, help="the page holding the headline-table markers")
    ap.add_argument("--check", action="store_true", help="exit 1 if the page's table differs; write nothing")
    args = ap.parse_args()
    rungs = registry.read(args.registry)
    body = table(rungs, Run(args.run, BY), args.n)
    if not args.check:
        splice([args.readme], "headline", body, heading="The ladder", by=BY)
        return
    with tempfile.TemporaryDirectory() as tmp:
        copy = os.path.join(tmp, "page.md")
        shutil.copyfile(args.readme, copy)
        splice([copy], "headline", body, heading="The ladder", by=BY)
        with open(copy) as a, open(args.readme) as b:
            if a.read() != b.read():
                sys.exit(f"{BY}: the headline table in {args.readme} is not what {args.run} "
                         "gives; regenerate it with `make headline`")
    print(f"{BY}: {args.readme}'s headline table agrees with the results", file=sys.stderr)


if __name__ == "__main__":
    main()
