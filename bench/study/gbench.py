"""Reading sph_bench's output, Google Benchmark JSON: a point is one rung at one size h and thread count, named
`RUNG/h:H/threads:T/real_time` (with `_median`, `_mean`, ... for the aggregates of repetitions); each entry
carries the rung's counters (n, steps_per_iteration, particle_steps_per_s, s_per_step_<phase>, ...) and the file's
context the run's provenance (commit, compiler, flags, CPU, date, and what the run was given)."""
import json
import re
import sys
from collections import defaultdict

POINT = re.compile(r"^(?P<rung>[a-z0-9_]+)/h:(?P<h>[0-9.e-]+)/threads:(?P<threads>\d+)/real_time(?:_(?P<stat>\w+))?$")
TIME_UNIT_MS = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}


def read(path, who):
    """The whole file; exits with one line naming `who` if it is missing or not JSON (a run cut off mid-write)."""
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        sys.exit(f"{who}: error: {path} is not a readable Google Benchmark JSON ({e})")


def points(path, who):
    """(context, {(rung, h, threads): {statistic: entry}}): the aggregates by name (median, mean, stddev, cv), the
    repetitions of a run without aggregates under "runs", and a point sph_bench refused or skipped under
    "skipped"."""
    data = read(path, who)
    out = defaultdict(dict)
    for b in data.get("benchmarks", []):
        m = POINT.match(b["name"])
        if not m:
            continue
        key = (m["rung"], float(m["h"]), int(m["threads"]))
        if b.get("error_occurred"):
            out[key]["skipped"] = b
            continue
        stat = b.get("aggregate_name") or "single"
        if b.get("run_type") == "iteration" and stat == "single":
            out[key].setdefault("runs", []).append(b)
        else:
            out[key][stat] = b
    return data.get("context", {}), out


def statistic(rec, name):
    """The aggregate `name` of one point if present, else the median of its repetitions (the middle one by time)."""
    if name in rec:
        return rec[name]
    runs = rec.get("runs", [])
    if not runs:
        return None
    runs = sorted(runs, key=lambda r: r["real_time"])
    return runs[len(runs) // 2]


def ms_per_step(b):
    """Milliseconds per step of an entry (real_time is per iteration, in the entry's time unit)."""
    return b["real_time"] * TIME_UNIT_MS[b.get("time_unit", "ms")] / b["steps_per_iteration"]


def medians_by_size(pts):
    """(rung, threads) -> [(n, ms per step, entry)] of the median statistic, by n; skipped points left out."""
    out = defaultdict(list)
    for (rung, h, threads), rec in pts.items():
        b = statistic(rec, "median")
        if b is not None and "skipped" not in rec:
            out[(rung, threads)].append((int(b["n"]), ms_per_step(b), b))
    for v in out.values():
        v.sort()
    return out


def median_aggregates(path, who):
    """(context, {run name without /real_time: its median aggregate}); exits if the file has none (a run without
    repetitions has no aggregates)."""
    data = read(path, who)
    out = {}
    for b in data["benchmarks"]:
        if b.get("aggregate_name") == "median" and not b.get("error_occurred"):
            name = b["run_name"]
            out[name[: -len("/real_time")] if name.endswith("/real_time") else name] = b
    if not out:
        sys.exit(f"{who}: error: {path} has no median aggregates (run with --benchmark_repetitions > 1)")
    return data["context"], out
