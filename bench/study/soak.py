"""A soak of checkpoint and restart (issue 28): `make soak`.

    python3 -m study.soak BUILD [--rung rows] [--size 0.00065] [--dt auto] [--frames 13] [--steps-per-frame 500]
                                [--every auto] [--kills 4] [--seed 1] [--probes 3] [--threads N] [--work DIR]
                                [--csv build/results/soak.csv] [--json build/results/soak.json] [--readme PAGE ...]
    python3 -m study.soak - --from-json results/soak.json --readme PAGE ...   # the table again, no runs
    python3 -m study.soak - --from-csv results/soak.csv --readme PAGE ...

A run of about 1e6 particles (h = 0.00065 on the dam: n is about 169 (0.05 / h)^2), -t 0.2 h / c0 (c0 = sqrt(k); inside
the acoustic limit, about 0.25 h / c0) rounded down to two figures:
  1. the reference: the run uninterrupted, no checkpoints, -o written (what is compared is its bytes);
  2. the soak: the same command with --checkpoint FILE --checkpoint-every E (default: about 15 in the run, E not a
     multiple of -f, so checkpoints fall inside frames and a restart cuts the output back mid-frame), killed
     --kills times, SIGKILL and SIGTERM in turn. Each kill is at a step drawn with --seed: the study waits until
     FILE's header says the checkpoint before that step was written, then for the rest of the steps at the
     segment's own pace between its last two checkpoints (the reference's before it has two; sooner if the next
     checkpoint comes first), so every kill lands after at least one checkpoint of its segment, between
     checkpoints or in the middle of writing one. Each kill is followed by --restart FILE (after SIGTERM by the
     command the simulator prints, which must be the one expected); after the last kill the run goes to its end;
  3. the soaked output's sha256 must be the reference's: otherwise exit 1 with a line that says where they
     part, the results written (matched false) and no table;
  4. read probes: --probes restarts from the soak's last checkpoint over the finished output (cut back, appended
     to again: each must end with the reference's bytes too), writing checkpoints every third of what is left.
A killed run prints no --json summary, so a killed segment's read and write times are not known: the medians
are over the runs that finish (the soak's last segment and the probes), each run's write time being its mean over
its checkpoints. The cost per step at the chosen interval is one write over E steps, as a share of the
reference's mean step (its wall time, frames included, over its steps).
"""
import hashlib
import json
import math
import os
import random
import re
import shlex
import shutil
import signal
import statistics
import subprocess
import sys
import tempfile
import time

from study import cli, csvfiles, runner
from study.pages import add_pages_argument, splice_or_print
from study.provenance import machine

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # the checkout
C0 = math.sqrt(1e3)     # c0 = sqrt(k) at the default -k (docs/physics.md)
COURANT = 0.2           # c0 dt / h: inside the acoustic limit (about 0.25) at every size
CHECKPOINTS = 15        # about this many in the run when --every is not given
POLL_S = 0.005          # how often the checkpoint's header is read while waiting to kill
SIGNALS = [("SIGKILL", signal.SIGKILL), ("SIGTERM", signal.SIGTERM)]  # in turn, from the first kill
log = cli.logger("soak")
die = cli.failer("soak")
refuse = cli.failer("soak", 2)


def default_dt(h):
    """COURANT h / c0 rounded down to two significant figures, as text the simulator reads back exactly."""
    x = COURANT * h / C0
    e = math.floor(math.log10(x)) - 1
    return repr(float(f"{math.floor(x / 10 ** e + 1e-9)}e{e}"))


def choose_every(total, steps_per_frame):
    """About CHECKPOINTS checkpoints in `total` steps: E not a multiple of -f (a checkpoint inside a frame), and the
    steps after the last checkpoint at least E / 2 (the read probes run them)."""
    first = max(1, round(total / CHECKPOINTS))
    for e in sorted(range(max(1, int(first * 0.7)), int(first * 1.3) + 2), key=lambda e: abs(e - first)):
        if e % steps_per_frame and total % e >= e / 2:
            return e
    return first


def draw_kills(total, every, kills, seed):
    """The steps the kills aim at, increasing: the first after the first checkpoint, each at least 2E after the one
    before (so the segment restarted from it writes a checkpoint of its own before its kill, even when the kill
    before landed just after the next checkpoint), the last at least 2E before the end (a checkpoint is still to
    come, so the run cannot finish before it). Uniform over the slack those gaps leave."""
    slack = total - 2 * every - every - 2 * every * (kills - 1)
    if slack < 0:
        refuse(f"{total} steps are too few for {kills} kills with a checkpoint every {every} steps (need at least "
               f"{every * (2 * kills + 1)}): more -F or -f, a smaller --every, or fewer --kills")
    rng = random.Random(seed)
    return [every + u + 2 * every * i for i, u in enumerate(sorted(rng.randint(0, slack) for _ in range(kills)))]


def header(path):
    """The checkpoint's text header as {key: value} ({} while there is none): FILE is replaced by a rename, so what
    is opened is one whole checkpoint."""
    try:
        with open(path, "rb") as f:
            head = f.read(4096)
    except FileNotFoundError:
        return {}
    out = {}
    for line in head.split(b"\n")[1:]:
        key, _, value = line.decode("ascii", "replace").partition(" ")
        if not key or key in out:
            break
        out[key] = value
        if key.startswith("-"):  # the parameters follow the counts; nothing after them is needed
            break
    return out


def steps_of(path):
    value = header(path).get("steps", "")
    return int(value) if value.isdigit() else None


def sha256(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def first_difference(a, b):
    """The first byte offset at which files a and b differ (the shorter's length when one is the other's prefix)."""
    with open(a, "rb") as fa, open(b, "rb") as fb:
        offset = 0
        while True:
            x, y = fa.read(1 << 20), fb.read(1 << 20)
            if x != y:
                return offset + next((i for i, (p, q) in enumerate(zip(x, y)) if p != q), min(len(x), len(y)))
            if not x:
                return None
            offset += len(x)


class Segment:
    """One run of the simulator with its stdout and stderr in files (a pipe left unread could stall it while the
    study sleeps), killed at a drawn step or left to finish."""

    def __init__(self, cmd, logs, timeout, ckpt=None):
        self.cmd, self.timeout = cmd, timeout
        self.resumed = (steps_of(ckpt) if ckpt else None) or 0  # the checkpoint it starts from, not one it wrote
        self.out_path, self.err_path = logs + ".stdout", logs + ".stderr"
        with open(self.out_path, "w") as out, open(self.err_path, "w") as err:
            self.start = time.monotonic()
            self.proc = subprocess.Popen(cmd, stdout=out, stderr=err)
        self.seen = {}  # the checkpoints' steps seen in the header while it ran: when each was first seen

    def stderr(self):
        with open(self.err_path) as f:
            return f.read().strip()

    def alive(self, ckpt, waiting_for):
        """Polls once: whether it still runs; the checkpoint's step now. Dies if the run ended while the study was
        still waiting for it (it cannot then be killed where drawn)."""
        steps = steps_of(ckpt)
        if steps is not None:
            self.seen.setdefault(steps, time.monotonic())
        if self.proc.poll() is not None:
            die(f"{shlex.join(self.cmd)} ended (exit {self.proc.returncode}) while waiting for {waiting_for}: "
                f"{self.stderr()[-400:] or 'no message'}")
        if time.monotonic() - self.start > self.timeout:
            self.proc.kill()
            die(f"{shlex.join(self.cmd)} took over {self.timeout:.0f} s waiting for {waiting_for}")
        return steps

    def kill_at(self, sig, target, every, step_s, ckpt):
        """Waits for the checkpoint before step `target`, then (target - it) steps' worth of time or the next
        checkpoint, whichever is first, and sends `sig`. A step's time is this segment's own between its last two
        checkpoints where it has seen two (the machine's load changes while a soak runs), else `step_s`; returns
        that pace."""
        before = target // every * every
        while (self.alive(ckpt, f"the checkpoint at step {before}") or 0) < before:
            time.sleep(POLL_S)
        if before - every > self.resumed and before - every in self.seen:
            step_s = (self.seen[before] - self.seen[before - every]) / every
        due = time.monotonic() + (target - before) * step_s
        while time.monotonic() < due and (self.alive(ckpt, f"step {target}") or 0) <= before:
            time.sleep(POLL_S)
        self.signalled = time.monotonic()
        self.proc.send_signal(sig)
        return step_s

    def wait(self):
        try:
            rc = self.proc.wait(timeout=max(1.0, self.timeout - (time.monotonic() - self.start)))
        except subprocess.TimeoutExpired:
            self.proc.kill()
            die(f"{shlex.join(self.cmd)} took over {self.timeout:.0f} s")
        self.elapsed = time.monotonic() - self.start
        with open(self.out_path) as f:
            lines = f.read().strip().splitlines()
        self.summary = json.loads(lines[-1]) if rc == 0 and lines else None
        return rc


def finished(seg, what):
    """The summary of a run that had to finish, or one line with its complaint."""
    rc = seg.wait()
    if rc != 0 or seg.summary is None:
        die(f"{what}: {shlex.join(seg.cmd)} exited {rc}: {seg.stderr()[-400:] or 'no message'}")
    return seg.summary


def timings(summary):
    """The columns a finished run's --json gives (a killed run's stay empty)."""
    count = summary.get("checkpoints", 0)
    return {"exit": 0, "checkpoints": count if "checkpoints" in summary else "",
            "checkpoint_s": summary.get("checkpoint_s", ""),
            "write_s": summary["checkpoint_s"] / count if count else "",
            "checkpoint_bytes": summary.get("checkpoint_bytes", ""), "restart_s": summary.get("restart_s", ""),
            "wall_s": summary["wall_s"], "stopped_at": summary["steps"]}


def soak(args, work):
    """Every run but the table's writing: the rows (one a run), and None, or the line that says where a finished
    run's output parted from the reference's (the rows are recorded either way)."""
    exe = runner.exe(args.build, f"sph-{args.rung}")
    dt = args.dt or default_dt(args.size)
    base = [exe, "-s", repr(args.size), "-t", dt, "-F", str(args.frames), "-f", str(args.steps_per_frame)]
    base += ["--threads", str(args.threads)] if args.threads else []
    total = 1 + (args.frames - 1) * args.steps_per_frame  # the start step, then -f steps a frame after frame 0
    every = args.every or choose_every(total, args.steps_per_frame)
    targets = draw_kills(total, every, args.kills, args.seed)
    here = os.getcwd()
    os.chdir(ROOT)  # the checkout's commit, wherever the study is run from
    prov = machine()
    os.chdir(here)
    os.makedirs(os.path.join(work, "reference"))
    os.makedirs(os.path.join(work, "soak"))
    reference_out = os.path.join(work, "reference", "run.out")
    out, ckpt = os.path.join(work, "soak", "run.out"), os.path.join(work, "soak", "run.ckpt")

    log(f"reference: {args.rung}, h = {args.size}, -t {dt}, {args.frames} frames of {args.steps_per_frame} steps "
        f"= {total} steps, uninterrupted")
    ref = Segment(base + ["-o", reference_out, "--json"], os.path.join(work, "reference", "log"), timeout=3600)
    ref_summary = finished(ref, "the reference run")
    n, step_s = ref_summary["n"], ref_summary["wall_s"] / ref_summary["steps"]
    timeout = max(60.0, 10 * ref.elapsed)
    reference_sha = sha256(reference_out)
    log(f"reference: n = {n:,}, {ref.elapsed:.1f} s, {1e3 * step_s:.3f} ms a step; sha256 {reference_sha[:16]}...")

    common = {"rung": args.rung, "n": n, "h": args.size, "dt": dt, "frames": args.frames,
              "steps_per_frame": args.steps_per_frame, "total_steps": total, "every": every, "kills": args.kills,
              "seed": args.seed, "threads": ref_summary["threads"], "step_s": step_s,
              "ns_per_particle_step": ref_summary["ns_per_particle_step"], "reference_sha256": reference_sha}
    blank = {"drawn_step": "", "restarted_from": "", "stopped_at": "", "checkpoints": "", "checkpoints_seen": "",
             "checkpoint_s": "", "write_s": "", "checkpoint_bytes": "", "restart_s": "", "partial_left": "",
             "stop_s": "", "wall_s": "", "elapsed_s": "", "exit": "", "resume_command_ok": "", "sha256": "",
             "matched": ""}
    rows = [{"run": "reference", "seq": 0, **blank, **timings(ref_summary), "restarted_from": 0, "checkpoints": "",
             "write_s": "", "elapsed_s": ref.elapsed, "ended": "finished", "sha256": reference_sha,
             "matched": True}]

    soak_cmd = base + ["-o", out, "--json", "--checkpoint", ckpt, "--checkpoint-every", str(every)]
    log(f"a checkpoint every {every} steps ({total // every} in the run); kills drawn at steps "
        + ", ".join(f"{t:,}" for t in targets) + f" (seed {args.seed})")
    cmd, restarted_from, pace = soak_cmd, 0, step_s
    for i in range(args.kills + 1):
        if i < args.kills and targets[i] // every * every <= restarted_from:
            die(f"kill {i + 1} is drawn at step {targets[i]:,}, but the run already restarts from step "
                f"{restarted_from:,} (the kill before landed later than drawn): its steps, {1e3 * pace:.3f} ms, are "
                "too short to aim at; make the run larger (--size, --steps-per-frame)")
        seg = Segment(cmd, os.path.join(work, "soak", f"segment{i + 1}"), timeout, ckpt)
        row = {"run": "soak", "seq": i + 1, **blank, "restarted_from": restarted_from}
        if i == args.kills:  # after the last kill: to the end
            row.update(timings(finished(seg, f"the soak's last segment (from step {restarted_from})")),
                       ended="finished")
        else:
            name, sig = SIGNALS[i % 2]
            pace = seg.kill_at(sig, targets[i], every, pace, ckpt)
            rc = seg.wait()
            row.update(drawn_step=targets[i], ended=name, exit=rc, stop_s=time.monotonic() - seg.signalled,
                       partial_left=os.path.exists(ckpt + ".partial"))
            stopped = steps_of(ckpt)
            if stopped is None or stopped <= restarted_from:
                die(f"segment {i + 1}: no checkpoint after step {restarted_from} when {name} was sent")
            if sig == signal.SIGKILL:
                if rc != -signal.SIGKILL:
                    die(f"segment {i + 1}: SIGKILL, but the run exited {rc}: {seg.stderr()[-400:]}")
                cmd = soak_cmd + ["--restart", ckpt]
            else:
                m = re.search(r"stopped by SIGTERM at step (\d+) .*; resume with: (.*); exit 143$", seg.stderr(), re.M)
                if rc != 143 or not m:
                    die(f"segment {i + 1}: SIGTERM, but the run exited {rc} saying: {seg.stderr()[-400:]}")
                if int(m.group(1)) != stopped:
                    die(f"segment {i + 1}: stopped at step {m.group(1)}, but its checkpoint is of step {stopped}")
                cmd = shlex.split(m.group(2))
                if cmd != soak_cmd + ["--restart", ckpt]:
                    die(f"segment {i + 1}: the resume command printed, {m.group(2)}, is not the one expected, "
                        f"{shlex.join(soak_cmd + ['--restart', ckpt])}")
                row.update(stopped_at=stopped, resume_command_ok=True)
            row["checkpoint_bytes"] = os.path.getsize(ckpt)
            log(f"segment {i + 1}: {name} aimed at step {targets[i]:,} after {seg.elapsed:.1f} s; the checkpoint "
                f"holds step {stopped:,}" + (" (a .partial left behind)" if row["partial_left"] else ""))
            row["checkpoints_seen"] = len({s for s in seg.seen if s > row["restarted_from"]})
            restarted_from = stopped
        row["elapsed_s"] = seg.elapsed
        rows.append(row)
    log(f"finished after {plural(args.kills, 'kill')}, the last segment from step {restarted_from:,}")

    if args.test_corrupt_output:  # the negative control: the comparison below must catch one flipped byte
        with open(out, "r+b") as f:
            f.seek(os.path.getsize(out) // 2)
            byte = f.read(1)
            f.seek(-1, os.SEEK_CUR)
            f.write(bytes([byte[0] ^ 0x01]))
        log("--test-corrupt-output: flipped one byte in the middle of the soaked output")
    soaked_sha = sha256(out)
    rows[-1].update(sha256=soaked_sha, matched=soaked_sha == reference_sha)
    if soaked_sha != reference_sha:
        where = first_difference(reference_out, out)
        mismatch = (f"the soaked output differs from the uninterrupted run's: sha256 {soaked_sha[:16]}... against "
                    f"{reference_sha[:16]}..., {os.path.getsize(out):,} against {os.path.getsize(reference_out):,} "
                    f"bytes, first difference at byte {where:,}")
        return [{**common, **r, **prov} for r in rows], mismatch

    last = steps_of(ckpt)
    probe_every = max(1, (total - last) // 3)
    probe_ckpt = os.path.join(work, "soak", "probe.ckpt")
    for p in range(args.probes):
        shutil.copyfile(ckpt, probe_ckpt)  # each probe starts from the soak's own last checkpoint
        seg = Segment(soak_cmd[:soak_cmd.index("--checkpoint")] + ["--checkpoint", probe_ckpt, "--checkpoint-every",
                                                                   str(probe_every), "--restart", probe_ckpt],
                      os.path.join(work, "soak", f"probe{p + 1}"), timeout)
        row = {"run": "probe", "seq": p + 1, **blank, "restarted_from": last,
               **timings(finished(seg, f"read probe {p + 1}")), "ended": "finished", "elapsed_s": seg.elapsed}
        row.update(sha256=sha256(out))
        row["matched"] = row["sha256"] == reference_sha
        rows.append(row)
        log(f"probe {p + 1}: read and resumed in {row['restart_s']:.3f} s, {row['checkpoints']} checkpoints at "
            f"{row['write_s'] or 0:.3f} s each, bytes {'the same' if row['matched'] else 'DIFFERENT'}")
        if not row["matched"]:
            return ([{**common, **r, **prov} for r in rows],
                    f"read probe {p + 1}: a restart from step {last} over the finished output left it different from "
                    f"the uninterrupted run's (first difference at byte {first_difference(reference_out, out):,})")
    build = header(ckpt).get("build", "")
    return [{**common, **r, **prov, "build": build} for r in rows], None


def num(value):
    """A recorded number (a CSV's text, or the JSON's value), None when the run did not give one."""
    return None if value in ("", None) else float(value)


def truth(value):
    return value is True or str(value) == "True"


def summarise(rows):
    """What the table's prose says, from the rows alone (the CSV's and the JSON's give the same)."""
    first = rows[0]
    finished_ = [r for r in rows if r["run"] != "reference" and r["ended"] == "finished"]
    writes = [num(r["write_s"]) for r in finished_ if num(r["write_s"]) is not None]
    reads = [num(r["restart_s"]) for r in finished_ if num(r["restart_s"]) is not None]
    sizes = [num(r["checkpoint_bytes"]) for r in rows if num(r["checkpoint_bytes"]) is not None]
    n, every, step_s = int(num(first["n"])), int(num(first["every"])), num(first["step_s"])
    write = statistics.median(writes) if writes else None
    return {
        "rung": first["rung"], "n": n, "h": first["h"], "dt": first["dt"], "frames": int(num(first["frames"])),
        "steps_per_frame": int(num(first["steps_per_frame"])), "total_steps": int(num(first["total_steps"])),
        "every": every, "threads": int(num(first["threads"])), "seed": first["seed"],
        "kills": {name: sum(r["ended"] == name for r in rows) for name, _ in SIGNALS},
        "probes": sum(r["run"] == "probe" for r in rows),
        "checkpoint_bytes": int(sizes[-1]) if sizes else None,
        "bytes_per_particle": sizes[-1] / n if sizes else None,
        "write_s": write, "writes": len(writes),
        "read_s": statistics.median(reads) if reads else None, "reads": len(reads),
        "step_s": step_s, "ns_per_particle_step": num(first["ns_per_particle_step"]),
        "cost_per_step_pct": 100 * write / every / step_s if write is not None else None,
        "matched": all(truth(r["matched"]) for r in rows if r["sha256"] not in ("", None)),
        "compared": sum(r["sha256"] not in ("", None) for r in rows) - 1,
        "sha256": first["reference_sha256"],
    }


def plural(count, word):
    return f"{count} {word}" + ("" if count == 1 else "s")


def cell(value, fmt):
    return "" if num(value) is None else format(num(value), fmt)


def table(rows, csv_name):
    s = summarise(rows)
    p = rows[0]
    lines = ["| run | from step | kill drawn at step | ended | checkpoint then at step | checkpoints | "
             "read + resume (s) | write (s each) | elapsed (s) | output |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for i, r in enumerate(rows):
        label = "reference (uninterrupted)" if r["run"] == "reference" else f"{r['run']} {r['seq']}"
        checkpoints = (f"{int(num(r['checkpoints']))}" if num(r["checkpoints"]) is not None
                       else f"{int(num(r['checkpoints_seen']))} seen" if num(r["checkpoints_seen"]) is not None else "")
        ended = r["ended"] + (" (.partial left)" if truth(r["partial_left"]) else "")
        if r["ended"] == "SIGTERM":
            ended += f", stopped in {num(r['stop_s']):.2f} s"
        held = f"{int(num(rows[i + 1]['restarted_from'])):,}" if r["ended"] != "finished" else ""
        output = ("" if r["sha256"] in ("", None) else
                  "the reference" if r["run"] == "reference" else "same bytes" if truth(r["matched"]) else "DIFFERENT")
        lines.append(f"| {label} | {int(num(r['restarted_from'])):,} | "
                     f"{'' if num(r['drawn_step']) is None else format(int(num(r['drawn_step'])), ',')} | {ended} | "
                     f"{held} | {checkpoints} | {cell(r['restart_s'], '.3f')} | {cell(r['write_s'], '.3f')} | "
                     f"{cell(r['elapsed_s'], '.1f')} | {output} |")
    kills = " and ".join(f"{count} {name}" for name, count in s["kills"].items() if count)
    verdict = "byte for byte the uninterrupted run's" if s["matched"] else "**not** the uninterrupted run's"
    dirty = " with uncommitted changes" if str(p["git_dirty"]) == "1" else ""
    build = " ".join((p.get("build") or f"{p['compiler']}, {p['flags']}").split())
    if s["write_s"] is not None and s["read_s"] is not None:
        timed = (f"Writing one takes a median {s['write_s']:.3f} s (of the mean write in each of the "
                 f"{plural(s['writes'], 'finished run')}), reading, verifying and resuming from one a median "
                 f"{s['read_s']:.3f} s (of {plural(s['reads'], 'restart')} that finished). The uninterrupted run takes "
                 f"{1e3 * s['step_s']:.3f} ms a step ({s['ns_per_particle_step']:.2f} ns per particle-step, frames "
                 f"included), so one checkpoint every {s['every']:,} steps costs {s['cost_per_step_pct']:.2f}% of a "
                 f"step ({s['write_s']:.3f} s / {s['every']:,} / {1e3 * s['step_s']:.3f} ms).")
        plain = (f"In plain words: a SIGKILL at the worst moment loses the steps since the last checkpoint, at most "
                 f"{s['every'] - 1:,} ({(s['every'] - 1) * s['step_s']:.1f} s of this run), a SIGTERM none (the run "
                 f"writes a checkpoint as it stops), and either restart adds {s['read_s']:.3f} s; checkpointing every "
                 f"{s['every']:,} steps makes the run about {s['cost_per_step_pct']:.2f}% slower.")
    else:
        timed, plain = "No run that finished timed both a write and a read.", ""
    lines += [
        "",
        f"**The soak**: `{s['rung']}`, n = {s['n']:,} (h = {s['h']}, -t {s['dt']}, {s['frames']} frames of "
        f"{s['steps_per_frame']:,} steps, {s['total_steps']:,} steps in all, {plural(s['threads'], 'thread')}), a "
        f"checkpoint every {s['every']:,} steps ({s['total_steps'] // s['every']} in the run), killed "
        f"{plural(sum(s['kills'].values()), 'time')} ({kills}) at steps drawn with seed {s['seed']} and restarted "
        f"each time. Its output is {verdict} (sha256 `{s['sha256'][:16]}`), and so is that of each read probe "
        f"({plural(s['probes'], 'restart')} from the last checkpoint over the finished file).",
        "",
        f"**The checkpoint**: {s['checkpoint_bytes']:,} bytes, {s['bytes_per_particle']:.1f} bytes per particle. "
        + timed,
        "",
    ] + ([plain, ""] if plain else []) + [
        "A killed segment prints no summary: its checkpoints are those seen in the file's header while it ran, its "
        "read and write times are not known, and \"checkpoint then at step\" is where the next segment restarts. "
        f"Measured by `make soak` (study.soak) on {p['cpu']} ({p['cores']} cores), built `{build}`, commit "
        f"`{p['git_commit']}`{dirty}, {p['date']}; every run is in {csv_name}.",
    ]
    return "\n".join(lines)


def write_table(pages, rows, csv_name):
    splice_or_print(pages, "soak", table(rows, csv_name), "Soak: checkpoint, kill, restart (make soak)", "study.soak")


def shown(path):
    """A results file as the page names it: from the checkout's root when it is inside it."""
    rel = os.path.relpath(os.path.realpath(path), os.path.realpath(ROOT))
    return path if rel.startswith("..") else rel


def retable(args):
    """--from-json / --from-csv: the table of a recorded soak from its rows, running nothing."""
    if args.from_json:
        try:
            with open(args.from_json) as f:
                rows = json.load(f)["runs"]
        except (OSError, ValueError, KeyError) as e:
            die(f"{args.from_json}: {getattr(e, 'strerror', None) or e}")
        csv_name = shown(args.from_json[:-len(".json")] + ".csv" if args.from_json.endswith(".json")
                         else args.from_json)
    else:
        rows = csvfiles.recorded("soak", args.from_csv)
        csv_name = shown(args.from_csv)
    if not rows:
        die("no runs recorded")
    write_table(args.readme, rows, csv_name)


def main():
    ap = cli.parser(__doc__)
    ap.add_argument("build")
    ap.add_argument("--rung", default="rows")
    ap.add_argument("--size", type=float, default=0.00065, help="-s: h (0.00065: about 1e6 particles)")
    ap.add_argument("--dt", help="-t (default: 0.2 h / c0 rounded down to two figures)")
    ap.add_argument("--frames", type=int, default=13, help="-F")
    ap.add_argument("--steps-per-frame", type=int, default=500, help="-f")
    ap.add_argument("--every", type=int, help="steps between checkpoints (default: about 15 in the run)")
    ap.add_argument("--kills", type=int, default=4)
    ap.add_argument("--seed", type=int, default=1, help="of the steps the kills are drawn at")
    ap.add_argument("--probes", type=int, default=3, help="read probes after the soak")
    ap.add_argument("--threads", type=int, help="--threads for every run (default: the simulator's)")
    ap.add_argument("--work", help="where the runs' files go (default: a temporary folder, removed)")
    ap.add_argument("--keep", action="store_true", help="keep the work folder")
    ap.add_argument("--csv", default="build/results/soak.csv")
    ap.add_argument("--json", default="build/results/soak.json")
    ap.add_argument("--from-json", metavar="JSON", help="write the table again from an earlier --json, running nothing")
    ap.add_argument("--from-csv", metavar="CSV", help="write the table again from an earlier --csv, running nothing")
    ap.add_argument("--test-corrupt-output", action="store_true",
                    help="test only (tests/study_pipeline.sh's negative control): flip one byte of the soaked output "
                         "before it is compared, which must make the study fail")
    add_pages_argument(ap)
    args = ap.parse_args()
    if args.from_json or args.from_csv:
        return retable(args)
    if not 0 < args.size <= 1 or args.frames < 2 or args.steps_per_frame < 1 or args.kills < 1 or args.probes < 0:
        refuse("need 0 < --size <= 1, --frames >= 2, --steps-per-frame >= 1, --kills >= 1, --probes >= 0")
    if args.every is not None and args.every < 1:
        refuse("--every must be at least 1")
    if runner.missing(args.build, [f"sph-{args.rung}"]):
        refuse(f"{runner.exe(args.build, 'sph-' + args.rung)} not found (build first, or see sph-naive --list)")
    if args.work:
        os.makedirs(args.work, exist_ok=True)
    work = tempfile.mkdtemp(prefix="sph-soak-", dir=args.work)
    try:
        rows, mismatch = soak(args, work)
    finally:
        if args.keep:
            log(f"the runs' files are in {work}")
        else:
            shutil.rmtree(work, ignore_errors=True)
    csvfiles.write(args.csv, rows, fields=list(dict.fromkeys(k for r in rows for k in r)), restval="")
    os.makedirs(os.path.dirname(args.json) or ".", exist_ok=True)
    with open(args.json, "w") as f:
        json.dump({"study": "soak", "summary": summarise(rows), "runs": rows}, f, indent=1)
        f.write("\n")
    log(f"wrote {args.csv} and {args.json}")
    if mismatch:
        die(mismatch)
    s = summarise(rows)
    log(f"the same bytes in all {s['compared']} finished runs; checkpoint {s['checkpoint_bytes']:,} bytes "
        f"({s['bytes_per_particle']:.1f} per particle), write {cell(s['write_s'], '.3f')} s, read "
        f"{cell(s['read_s'], '.3f')} s, {cell(s['cost_per_step_pct'], '.2f')}% of a step at one every {s['every']}")
    if args.readme:
        write_table(args.readme, rows, shown(args.csv))


if __name__ == "__main__":
    main()
