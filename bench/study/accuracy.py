"""Speed against error: the work-precision study behind `make accuracy`.

    python3 -m study.accuracy BUILD [--sizes 0.05,0.02] [--courant 0.1,0.2,0.4] [--rungs all] [--t-eval 0.1]
                                    [--members 8] [--repeats 3] [--max-run-seconds 60] [--threads 2]
                                    [--csv build/results/accuracy.csv] [--readme PAGE ...] [--registry TSV]
    python3 -m study.accuracy BUILD --from-csv results/accuracy.csv --readme PAGE ...   # the table again, no runs
    python3 -m study.accuracy BUILD --physics wcsph ...   # the second model's rungs against its own reference

With --physics wcsph the rungs are the wcsph model's, the reference is its double build (sph-wcsph-f64, the same
c0 dt / h = 0.05), c0 = 20 sqrt(g H) with the dam's H = 0.5, h is the smoothing length and the lattice spacing the
errors are counted in is h / 1.5; the table is written under the marker accuracy-wcsph.

For each size h (scene dam):
  1. the reference: sph-reference-f64, which is sph-naive-f64 bit for bit at O(n) cost (asserted by
     tests/test_reference.cpp), at c0 dt / h = 0.05, half the smallest step studied;
  2. the noise floor: the same run with its initial positions perturbed by 1e-6 of the lattice spacing
     (--perturb, seeds 1..members); the spread of their errors is the error below which two runs are
     equally accurate: chaos amplifies any rounding-level difference to that size by t_eval;
  3. every rung x precision (float, double where built) x time step (c0 dt / h about 0.1, 0.2, 0.4),
     run to exactly t_eval (dt = t_eval / steps), compared with the reference at t_eval by sph-compare:
     the error is the RMS position difference in lattice spacings. Wall time per simulated second is
     the median over --repeats runs of the run's wall time less its output phase, over t_eval.
Points a rung cannot afford (its first run took over --max-run-seconds) are recorded as skipped, not
extrapolated. Writes one CSV row per point with provenance and the guidance table (marker
accuracy-table) into the --readme pages. plots/work_precision.py draws the work-precision diagram from
the CSV (log error against log time per simulated second, one panel per h, one series per rung, the
Pareto front, the noise band).
"""
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile

from study import cli, csvfiles, registry, runner
from study.pages import add_pages_argument, splice
from study.provenance import machine as provenance

C0_OF_K = math.sqrt  # c0 = sqrt(k) (docs/physics.md: the model)
K_DEFAULT = 1e3
# Per model: the reference executable, c0 (the dam scene's), the spacing ratio h / dp, the table's marker.
MODELS = {"starter": {"reference": "sph-reference-f64", "c0": C0_OF_K(K_DEFAULT), "ratio": 1.3, "marker": "accuracy",
                      "reference_words": "sph-naive-f64's arithmetic (sph-reference-f64"},
          "wcsph": {"reference": "sph-wcsph-f64", "c0": 20 * math.sqrt(9.8 * 0.5), "ratio": 1.5,
                    "marker": "accuracy-wcsph", "reference_words": "the wcsph model's double build (sph-wcsph-f64"}}
REFERENCE_COURANT = 0.05
log = cli.logger("accuracy")


def run(cmd, timeout=None):
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    return r.returncode, r.stdout, r.stderr


def steps_for(t_eval, h, courant, c0=C0_OF_K(K_DEFAULT)):
    """Whole steps that reach t_eval exactly with c0 dt / h at most `courant`."""
    dt_max = courant * h / c0
    steps = max(2, math.ceil(t_eval / dt_max - 1e-9))
    return steps, t_eval / steps


def simulate(exe, h, steps, dt, out, extra=(), threads=None):
    """One run to t = steps * dt: frame 0 and the frame after the start step plus steps-1 steps."""
    cmd = [exe, "-s", repr(h), "-t", repr(dt), "-F", "2", "-f", str(steps - 1), "-o", out, "--json"]
    if threads:
        cmd += ["--threads", str(threads)]
    cmd += list(extra)
    code, stdout, stderr = run(cmd)
    if code != 0:
        return None, (stderr.strip().splitlines() or ["exit %d" % code])[-1]
    return runner.summary(stdout), None


def compute_seconds(summary):
    """The run's wall time less its output phase (the driver's --json "phases_s")."""
    return max(summary["wall_s"] - summary["phases_s"]["output"], 1e-9)


def compare(build, a, b, h, ratio=None):
    """sph-compare's JSON summary of two runs (error at the last frame: final_rms, final_max), in spacings h / ratio
    (the starter's 1.3 when not given)."""
    code, stdout, stderr = run([runner.exe(build, "sph-compare"), "--json", "-s", repr(h), a, b]
                               + (["--spacing-ratio", repr(ratio)] if ratio else []))
    if code != 0:
        raise RuntimeError(f"sph-compare {a} {b}: {stderr.strip()}")
    return json.loads(stdout)


BUDGETS = (0.03, 0.1, 0.3, 1.0)  # error budgets in lattice spacings for the README's guidance


def guidance(rows, floors, t_eval, prov, threads, model="starter"):
    """Per h and error budget: the fastest point within the budget, and whether that budget is above the
    noise floor at all (below it, no configuration is measurably better than another)."""
    lines = ["| h | n | noise floor (spacings) | error budget (spacings) | fastest within it | "
             "c0 dt/h | its error | s per simulated s |", "|---|---|---|---|---|---|---|---|"]
    for h in sorted({r["h"] for r in rows}, reverse=True):
        ok = [r for r in rows if r["h"] == h and r["status"] == "ok"]
        lo, hi = floors[h]
        n = ok[0]["n"] if ok else ""
        for budget in BUDGETS:
            within = [r for r in ok if r["error"] <= budget]
            if budget < hi:
                lines.append(f"| {h} | {n} | {lo:.2g} - {hi:.2g} | {budget:g} | below the noise floor: "
                             "not measurable | | | |")
                continue
            if not within:
                lines.append(f"| {h} | {n} | {lo:.2g} - {hi:.2g} | {budget:g} | none measured (a smaller dt) | | | |")
                continue
            best = min(within, key=lambda r: r["s_per_sim_s"])
            lines.append(f"| {h} | {n} | {lo:.2g} - {hi:.2g} | {budget:g} | {best['rung']} "
                         f"({best['precision']}) | {best['courant']:.3f} | {best['error']:.2g} | "
                         f"{best['s_per_sim_s']:.3g} |")
    lines.append("")
    target = "make accuracy" if model == "starter" else "make accuracy-wcsph"
    lines.append(f"Measured by `{target}` (study.accuracy): error at t = {t_eval} s against "
                 f"{MODELS[model]['reference_words']}, c0 dt/h = {REFERENCE_COURANT}); time is the median of "
                 f"the repeats, {threads} threads for parallel rungs; {prov['cpu']} ({prov['cores']} cores), "
                 f"{prov['compiler']}, commit `{prov['git_commit']}`, {prov['date']}.")
    return "\n".join(lines)


def write_table(pages, ok, floors, t_eval, prov, threads, model="starter"):
    splice(pages, MODELS[model]["marker"], guidance(ok, floors, t_eval, prov, threads, model),
           f"Accuracy: error at t = {t_eval:g} s against time (study.accuracy)", "study.accuracy")


def retable(args):
    """The guidance table again from an earlier --csv, running nothing."""
    rows = csvfiles.read(args.from_csv)
    if not rows:
        sys.exit(f"accuracy: error: {args.from_csv} has no rows")
    numeric = ("h", "courant_target", "courant", "error", "s_per_sim_s", "noise_floor_lo", "noise_floor_hi",
               "t_eval", "threads")
    ok = []
    for r in rows:
        if r["status"] != "ok":
            continue
        for key in numeric:
            r[key] = float(r[key])
        ok.append(r)
    floors = {r["h"]: (r["noise_floor_lo"], r["noise_floor_hi"]) for r in ok}
    prov = {k: rows[0][k] for k in ("git_commit", "compiler", "cpu", "cores", "date")}
    t_eval, threads = ok[0]["t_eval"], int(max(r["threads"] for r in ok))
    model = rows[0].get("physics") or "starter"
    if args.readme:
        write_table(args.readme, ok, floors, t_eval, prov, threads, model)
    else:
        print(guidance(ok, floors, t_eval, prov, threads, model))


def main():
    ap = cli.parser(__doc__)
    ap.add_argument("build")
    ap.add_argument("--sizes", default="0.05,0.02")
    ap.add_argument("--courant", default="0.1,0.2,0.4")
    ap.add_argument("--rungs", default="all", help="comma-separated idents, or all")
    ap.add_argument("--t-eval", type=float, default=0.1)
    ap.add_argument("--members", type=int, default=8)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--max-run-seconds", type=float, default=60)
    ap.add_argument("--threads", type=int, default=os.cpu_count())
    ap.add_argument("--csv", default="build/results/accuracy.csv")
    ap.add_argument("--physics", choices=sorted(MODELS), default="starter", help="whose rungs and reference")
    add_pages_argument(ap)
    registry.add_argument(ap)
    ap.add_argument("--from-csv", help="write the table again from an earlier --csv, running nothing")
    args = ap.parse_args()
    if args.from_csv:
        retable(args)
        return
    try:
        sizes = [float(s) for s in args.sizes.split(",")]
        courants = [float(c) for c in args.courant.split(",")]
    except ValueError as e:
        sys.exit(f"accuracy: error: --sizes and --courant take comma-separated numbers ({e})")
    if any(not (0 < h <= 1) for h in sizes) or any(c <= 0 for c in courants) or args.t_eval <= 0:
        sys.exit("accuracy: error: need 0 < h <= 1, c0 dt/h > 0 and t-eval > 0")
    bin_dir = os.path.join(args.build, "bin")
    model = MODELS[args.physics]
    absent = runner.missing(args.build, [model["reference"], "sph-compare"])
    if absent:
        sys.exit(f"accuracy: error: {absent} not found: build first (make)")
    rungs = registry.read(args.registry, build=args.build, physics=args.physics)
    if args.rungs != "all":
        wanted = args.rungs.split(",")
        unknown = [w for w in wanted if w not in {r["ident"] for r in rungs}]
        if unknown:
            sys.exit(f"accuracy: error: unknown rung(s) {', '.join(unknown)}; see sph-naive --list")
        rungs = [r for r in rungs if r["ident"] in wanted]
    prov = provenance()
    rows, floors = [], {}
    with tempfile.TemporaryDirectory(prefix="sph-accuracy-") as tmp:
        for h in sizes:
            steps, dt = steps_for(args.t_eval, h, REFERENCE_COURANT, model["c0"])
            ref = os.path.join(tmp, f"ref-{h}.out")
            log(f"h = {h}: reference {model['reference']}, {steps} steps of dt = {dt:.4g}")
            summary, err = simulate(os.path.join(bin_dir, model["reference"]), h, steps, dt, ref)
            if err:
                sys.exit(f"accuracy: error: the reference run failed at h = {h}: {err}")
            member_errors = []
            for seed in range(1, args.members + 1):
                out = os.path.join(tmp, f"member-{h}-{seed}.out")
                _, err = simulate(os.path.join(bin_dir, model["reference"]), h, steps, dt, out,
                                  ["--perturb", "1e-6", "--seed", str(seed)])
                if err:
                    sys.exit(f"accuracy: error: ensemble member {seed} failed at h = {h}: {err}")
                member_errors.append(compare(args.build, ref, out, h, model["ratio"])["final_rms"])
                os.remove(out)
            floors[h] = (min(member_errors), max(member_errors))
            log(f"h = {h}: noise floor {floors[h][0]:.3g} .. {floors[h][1]:.3g} spacings ({args.members} members)")
            for rung in rungs:
                too_slow = None
                for precision in ("float", "double"):
                    if precision not in rung["precisions"]:
                        continue
                    exe = os.path.join(bin_dir, f"sph-{rung['ident']}" + ("-f64" if precision == "double" else ""))
                    threads = args.threads if rung["kind"] == "parallel" else 1
                    for courant in sorted(courants):
                        n_steps, run_dt = steps_for(args.t_eval, h, courant, model["c0"])
                        row = {"rung": rung["ident"], "precision": precision, "h": h, "courant_target": courant,
                               "courant": model["c0"] * run_dt / h, "dt": run_dt, "steps": n_steps,
                               "t_eval": args.t_eval, "threads": threads, "n": "", "error": "", "error_max": "",
                               "error_com": "", "error_front": "",
                               "s_per_sim_s": "", "noise_floor_lo": floors[h][0], "noise_floor_hi": floors[h][1],
                               "status": "ok", "physics": args.physics, **prov}
                        if too_slow:
                            row["status"] = too_slow
                            rows.append(row)
                            continue
                        out = os.path.join(tmp, "run.out")
                        seconds = []
                        for repeat in range(args.repeats):
                            summary, err = simulate(exe, h, n_steps, run_dt, out, threads=threads)
                            if err:
                                row["status"] = "failed: " + err
                                break
                            seconds.append(compute_seconds(summary))
                            row["n"] = summary["n"]
                            if seconds[-1] > args.max_run_seconds:
                                too_slow = (f"skipped: a run at c0 dt/h = {courant} took {seconds[-1]:.3g} s, "
                                            f"over --max-run-seconds {args.max_run_seconds}")
                                break
                        if row["status"] == "ok" and seconds:
                            data = compare(args.build, ref, out, h, model["ratio"])
                            row["error"] = data["final_rms"]
                            row["error_max"] = data["final_max"]
                            row["error_com"] = data["per_frame"]["com_diff"][-1]
                            row["error_front"] = abs(data["per_frame"]["x_max_diff"][-1])
                            row["s_per_sim_s"] = statistics.median(seconds) / args.t_eval
                            log(f"h = {h} {rung['ident']} {precision} c0dt/h {courant}: error {row['error']:.3g} "
                                f"spacings, {row['s_per_sim_s']:.3g} s per simulated s")
                        rows.append(row)
    csvfiles.write(args.csv, rows)
    log(f"wrote {args.csv} ({len(rows)} rows)")
    ok = [r for r in rows if r["status"] == "ok"]
    if not ok:
        sys.exit("accuracy: error: no point ran")
    if args.readme:
        write_table(args.readme, ok, floors, args.t_eval, prov, args.threads, args.physics)


if __name__ == "__main__":
    main()
