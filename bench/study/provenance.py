"""What a table or a CSV row says about where its numbers come from: the checkout's commit, the date, the machine
and the compiler (measured here, at run time), or a Google Benchmark run's own context (sph_bench records it)."""
import datetime
import os
import platform
import subprocess


def commit():
    """The checkout's short commit, "" outside git."""
    return subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()


def commit_and_date():
    """The checkout's short commit ("" outside git) and today's UTC date, YYYY-MM-DD: the provenance a study
    writes beside its table."""
    return commit(), datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d")


def stamp():
    """`commit `abc1234`, 2026-12-18`: the commit and date as the tables print them."""
    sha, date = commit_and_date()
    return f"commit `{sha or 'unknown'}`, {date}"


def cpu_model(default=""):
    """The first model name in /proc/cpuinfo, else `default`."""
    try:
        with open("/proc/cpuinfo") as f:
            return next((line.split(":", 1)[1].strip() for line in f if line.startswith("model name")), default)
    except OSError:
        return default


def machine():
    """The run's provenance as the study CSVs' columns hold it: commit (and whether the checkout has uncommitted
    changes), compiler, the Release flags, host, CPU, cores and the UTC time."""
    def out(cmd):
        try:
            return subprocess.run(cmd, capture_output=True, text=True, shell=True).stdout.strip()
        except OSError:
            return ""
    return {
        "git_commit": out("git rev-parse --short HEAD") or "unknown",
        "git_dirty": "1" if out("git status --porcelain | head -c2") else "0",
        "compiler": out("g++ --version | head -1"),
        "flags": "-O2 -g -ffp-contract=off -fno-fast-math",
        "host": platform.node(),
        "cpu": cpu_model(),
        "cores": str(os.cpu_count()),
        "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
    }


def of_run(ctx):
    """A Google Benchmark run's provenance, from its context, as one phrase: CPU, compiler, flags, commit, date."""
    return (f"{ctx.get('cpu_model', '?').strip()} ({ctx.get('num_cpus', '?')} cpus), {ctx.get('compiler', '')}, "
            f"{ctx.get('flags', '')}, commit `{ctx.get('git_commit', '?')}`, {ctx.get('date', '')}")
