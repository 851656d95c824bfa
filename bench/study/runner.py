"""Running the project's executables: the simulators (build/bin/sph-RUNG) and the benchmark (build/bin/sph_bench).

A simulator run that fails its state check is a finding of a study, not an error of it: simulate raises
RunFailed with the simulator's message, and the study decides (record it, or stop with that message)."""
import json
import os
import subprocess
import sys


class RunFailed(Exception):
    """A simulator run that exited non-zero: `what` (the rung and its arguments) and the simulator's stderr."""

    def __init__(self, what, stderr):
        super().__init__(f"{what} failed: {stderr}")
        self.what, self.stderr = what, stderr

    def first_line(self, limit=300):
        """The simulator's first line of complaint, cut to `limit` characters: what a CSV row records."""
        return (self.stderr.splitlines() or [""])[0][:limit]


def exe(build, name):
    return os.path.join(build, "bin", name)


def missing(build, names):
    """The first of build/bin/NAME that is not an executable, else None."""
    return next((exe(build, n) for n in names if not os.access(exe(build, n), os.X_OK)), None)


def simulate(build, rung, args):
    """build/bin/sph-RUNG --no-output ARGS; its stdout, or RunFailed."""
    r = subprocess.run([exe(build, f"sph-{rung}"), "--no-output"] + args, capture_output=True, text=True)
    if r.returncode != 0:
        raise RunFailed(f"{rung} {' '.join(args)}", r.stderr.strip())
    return r.stdout


def summary(stdout):
    """The driver's --json summary: the last line it printed."""
    return json.loads(stdout.strip().splitlines()[-1])


def bench(build, flags, out, who, env=None):
    """sph_bench FLAGS writing its JSON to `out`; on failure one line naming `who` and sph_bench's exit status."""
    cmd = [exe(build, "sph_bench")] + flags + [f"--benchmark_out={out}", "--benchmark_out_format=json"]
    r = subprocess.run(cmd, capture_output=True, text=True, env=env)
    if r.returncode != 0:
        print(f"{who}: error: sph_bench failed (exit {r.returncode}): {r.stderr.strip()[-400:]}", file=sys.stderr)
        sys.exit(r.returncode)
    return out
