"""The one curated run the front page reads (`make sweep CURATE=1` writes results/sweep.csv): its rates and its
provenance, loaded in one place for study.headline (the ladder table) and study.findings (what each stage bought).

A CSV that holds rows of more than one commit is refused: the point of one curated run is that no rate on the
front page is read next to another run's, because this shared machine moves absolute figures between runs.
"""
import sys

from study import csvfiles

FIX = "rerun `make sweep CURATE=1`, which times every rung in one run"


class Run:
    """One sweep CSV (study.summarise): medians by (rung, n, threads), the skipped points' reasons, provenance."""

    def __init__(self, path, by):
        self.path, self.by = path, by
        rows = csvfiles.recorded(by, path)
        commits = sorted({r.get("git_commit", "?") for r in rows})
        if len(commits) != 1:
            sys.exit(f"{by}: {path} holds {len(commits)} runs (commits {', '.join(commits) or 'none'}); {FIX}")
        self.first = rows[0]
        n_of_h = {r["h"]: r["n"] for r in rows if r.get("n") and r.get("h")}  # a skipped point has no n of its own
        self.rate, self.ms, self.skipped = {}, {}, {}
        for r in rows:
            key = (r["rung"], int(r.get("n") or n_of_h.get(r.get("h"), 0)), int(r.get("threads", "1")))
            if r.get("statistic") == "median" and r.get("status") == "ok":
                self.rate[key] = float(r["particle_steps_per_s"]) / 1e6
                self.ms[key] = float(r["ms_per_step"])
            elif r.get("statistic") == "skipped":  # skipped or refused: the reason's first clause
                reason = r.get("status", "")
                reason = reason.split(":", 1)[1] if reason.startswith("skipped:") else reason
                self.skipped[key] = reason.split(";")[0].split(": ")[-1].strip()  # "24.9 GiB, over its budget"

    def at(self, rung, n, threads=1):
        """M particle-steps/s of RUNG at N on THREADS; exits naming the fix when the run lacks the point."""
        key = (rung, n, threads)
        if key not in self.rate:
            why = f"skipped it ({self.skipped[key]})" if key in self.skipped else "has no median for it"
            sys.exit(f"{self.by}: {self.path} {why}: {rung} at n = {n:,}, {threads} thread(s); {FIX}")
        return self.rate[key]

    def skip_reason(self, rung, n, threads=1):
        """Why the run recorded RUNG at N as skipped or refused, "" when it has a median for it (or no row)."""
        key = (rung, n, threads)
        return self.skipped[key] if key in self.skipped and key not in self.rate else ""

    def sizes(self, rung, threads=1):
        return sorted(n for (r, n, t) in self.ms if r == rung and t == threads)

    def provenance(self):
        """`make sweep CURATE=1` at commit `abc1234`, 2026-12-24, AMD EPYC (2 cores), g++ 12.2.0 `-O2 ...`."""
        r = self.first
        flags = r.get("flags", "").split(":", 1)[-1].strip()
        return (f"`make sweep CURATE=1` at commit `{r.get('git_commit', '?')}`, {r.get('date', '?')[:10]}, "
                f"{r.get('cpu', '?').strip()} ({r.get('cores', '?')} cores), {r.get('compiler', '?')} `{flags}`")


def cell(value):
    """Three figures, trailing zeros kept (8.50), but no bare trailing point (102, not 102.)."""
    if value is None:
        return "-"
    text = f"{value:#.3g}"
    return text[:-1] if text.endswith(".") else text
