#!/usr/bin/env python3
"""Speed against error in observables that chaos does not drown, over resolution; convergence in h and dt:
`make convergence`.

    bench/convergence.py BUILD [--hs 0.02,0.014,0.01,0.007,0.005] [--ref-h 0.0025]
                         [--rungs simd,simdpar,nostate,nostate-f64] [--ref-rung simdpar] [--threads 2]
                         [--members 6] [--ref-members 8] [--t-end 0.3] [--dt-per-h 0.005]
                         [--dt-h 0.01] [--dts 1e-4,5e-5,2.5e-5,1.25e-5] [--ref-dt 3.125e-6]
                         [--still-hs 0.02,0.014,0.01,0.007] [--still-ref-h 0.005] [--still-seconds 2]
                         [--still-rungs simdpar,nostate-f64] [--still-members 3] [--still-ref-members 3]
                         [--max-run-seconds 30] [--bootstrap 200]
                         [--csv build/results/convergence.csv] [--readme PAGE ...] [--registry TSV]
    bench/convergence.py --from-csv results/convergence.csv --readme PAGE ...   # the tables again, no runs

A single particle's path diverges between any two runs (docs/accuracy.md); what a user of the dam break
wants is aggregate: where the front is, where the water's centre of mass is, how its energy splits. This
study measures those, on two scenes, at the starter's spacing ratio (h / spacing = 1.3) with
dt = --dt-per-h x h (c0 dt / h = 0.16 at the default):

- dam-mm (Martin & Moyce's 0.25 x 0.5 column), from each run's --observables file over t = 0 .. --t-end:
  the front Z = x_max / a, the centre of mass (com_x, com_y), the kinetic and the potential energy;
- still (water 0.4 deep at rest), from each run's --final-state after --still-seconds: the fitted pressure
  slope over rho0 g, and the pressure profile in ten layers (bench/validation.py's still_profile).

Every point is an ensemble: the unperturbed run and members - 1 runs with their start perturbed by 1e-6 of
the spacing (--perturb 1e-6 --seed k), the error being that of the ensemble mean. Each is compared with
two targets:

- experiment: the front against Martin & Moyce and Koshizuka & Oka (bench/validation.py's
  front_against_experiments: the largest |Z/Z_exp - 1| over T = 0.8-2.6, the worse of the two tables);
  still water against hydrostatics (|slope - 1|, and validation's mean |p - rho0 g (H - y)| / (rho0 g H));
- reference: the --ref-rung ensemble of --ref-members runs at --ref-h (the finest h the fastest rung affords
  in a few minutes): the front's largest |Z/Z_ref - 1| over T = 0.8-2.6; for com_x, com_y and the two
  energies the RMS over the frames of |X - X_ref| over the reference's excursion (max - min over the run);
  still: |slope - slope_ref| / slope_ref and the layers' mean |p - p_ref| / (rho0 g H_ref).

The noise floor of a point is the error that finite ensembles leave by chaos alone: each member's deviation
from its own ensemble mean (same measure; for the front against experiment, over the whole T window), s =
their RMS (M - 1 degrees of freedom), floor = s / sqrt(M), combined in quadrature with the reference's for
the errors against the reference. The uncertainty of an error (error_lo, error_hi) is the 16-84%
range of a bootstrap over the members of both ensembles. The cost is wall seconds per simulated second of
one run (the driver's --json wall_s over the simulated time, the fastest of the members: the one least
slowed by other work on the machine, whose load average each run row records; 2 threads for parallel
rungs); an ensemble costs members times that.

Convergence: the observed order p of each error in h (vs the reference, and vs experiment) for each rung, a
least-squares fit of log(error) against log(h) over the --hs, with its standard error and the 16-84% range
of p over the same bootstrap replicates; in dt likewise at --dt-h over --dts against an ensemble at
--ref-dt (--ref-rung). A rung whose run took, or is predicted (h^-3) to take, over --max-run-seconds stops
there (rows say skipped); the reference always runs.

Writes --csv (one row per run, per error and per fitted order, each with its provenance) and the tables
(markers convergence-table, convergence-errors-table, convergence-orders-table) into the --readme pages.
plots/convergence.py draws the figures from the CSV.
"""
import argparse
import csv
import json
import math
import os
import random
import statistics
import sys
import tempfile
import zlib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import registry  # noqa: E402
import validation  # noqa: E402
from accuracy import provenance  # noqa: E402
from readme_table import add_pages_argument, commit_and_date, splice  # noqa: E402

TIME_SCALE = math.sqrt(2 * validation.G / validation.A)  # T = t sqrt(2 g / a)
FRONT_WINDOW = (0.8, 2.6)  # T over which the front is free (validation's window)
FRAME_DT = 0.0025  # seconds between the observables rows of dam-mm
BUDGETS = (0.20, 0.10, 0.05, 0.02, 0.01)

# (observable, target): what is measured, as the tables name it
MEASURES = [
    ("front", "experiment", "dam-mm front vs Martin & Moyce / Koshizuka & Oka"),
    ("front", "reference", "dam-mm front vs the reference"),
    ("com_x", "reference", "dam-mm centre of mass x vs the reference"),
    ("com_y", "reference", "dam-mm centre of mass y vs the reference"),
    ("kinetic_energy", "reference", "dam-mm kinetic energy vs the reference"),
    ("potential_energy", "reference", "dam-mm potential energy vs the reference"),
    ("still_slope", "experiment", "still: pressure slope vs hydrostatics"),
    ("still_slope", "reference", "still: pressure slope vs the reference"),
    ("still_profile", "experiment", "still: pressure profile vs hydrostatics"),
    ("still_profile", "reference", "still: pressure profile vs the reference"),
]
LABEL = {(o, t): text for o, t, text in MEASURES}
DAM_SERIES = ("com_x", "com_y", "kinetic_energy", "potential_energy")
FIELDS = ["kind", "study", "scene", "rung", "precision", "threads", "h", "dt", "seed", "members", "n", "steps",
          "t_end", "wall_s", "output_s", "s_per_sim_s", "load_1min", "status", "front_Z_end", "still_slope",
          "still_mean_abs_error", "observable", "target", "error", "error_lo", "error_hi", "noise_floor",
          "error_single_median", "error_single_max", "order", "order_se", "order_lo", "order_hi", "fit_log_c",
          "order_ref_corrected", "points", "above_floor", "hs", "verdict", "ref_rung", "ref_h", "ref_dt",
          "ref_members", "spacing_ratio", "commit", "dirty", "date", "cpu", "cores", "compiler", "host"]


class Refuse(argparse.ArgumentParser):
    """argparse that refuses bad arguments with one line and exit 2."""

    def error(self, message):
        refuse(message)


def refuse(msg):
    print(f"convergence: error: {msg}", file=sys.stderr)
    sys.exit(2)


def log(msg):
    print(f"convergence: {msg}", file=sys.stderr, flush=True)


def numbers(text, what, least=1):
    try:
        out = [float(s) for s in text.split(",") if s.strip()]
    except ValueError:
        refuse(f"{what} takes comma-separated numbers, got '{text}'")
    if len(out) < least:
        refuse(f"{what} needs at least {least} values (an order is fitted to three or more), got '{text}'")
    if len(set(out)) != len(out) or any(not (0 < v <= 1) for v in out):
        refuse(f"{what} needs distinct values in (0, 1], got '{text}'")
    return sorted(out, reverse=True)


def parse_rung(spec, rungs):
    """'nostate' -> (nostate, float), 'nostate-f64' -> (nostate, double); refuses unknown ones."""
    ident, precision = (spec[:-4], "double") if spec.endswith("-f64") else (spec, "float")
    known = {r["ident"]: r for r in rungs}
    if ident not in known:
        refuse(f"unknown rung '{spec}'; see sph-naive --list (append -f64 for a double build)")
    if precision not in known[ident]["precisions"]:
        refuse(f"rung '{ident}' has no {precision} build (its precisions: {','.join(known[ident]['precisions'])})")
    return {"ident": ident, "precision": precision, "exe": spec, "parallel": known[ident]["kind"] == "parallel",
            "label": ident + (" (double)" if precision == "double" else "")}


# --- runs --------------------------------------------------------------------------------------------------


def run_member(build, rung, scene, h, dt, seconds, seed, threads, tmp, frame_dt):
    """One run; (member, None) or (None, why). member: the observables rows as floats, the final state (still),
    the --json summary."""
    steps_per_frame = max(1, round(frame_dt / dt))
    frames = math.ceil(seconds / (steps_per_frame * dt) - 1e-9) + 1
    obs = os.path.join(tmp, "obs.csv")
    final = os.path.join(tmp, "final.csv")
    args = ["--scene", scene, "-s", repr(h), "-t", repr(dt), "-f", str(steps_per_frame), "-F", str(frames),
            "--observables", obs, "--json"]
    if scene == "still":
        args += ["--final-state", final]
    if seed:
        args += ["--perturb", "1e-6", "--seed", str(seed)]
    if rung["parallel"]:
        args += ["--threads", str(threads)]
    try:
        stdout = validation.simulate(build, rung["exe"], args)
    except SystemExit as e:  # the simulator's state check failed: a finding, not an error of the study
        return None, str(e.code).split("failed: ", 1)[-1].splitlines()[0][:300]
    summary = json.loads(stdout.strip().splitlines()[-1])
    rows = validation.read_csv(obs)
    series = {k: [float(r[k]) for r in rows] for k in ("t", "x_max") + DAM_SERIES}
    member = {"series": series, "rows": rows, "summary": summary, "seconds": float(rows[-1]["t"])}
    if scene == "still":
        member["still"] = validation.still_profile(h, rows, validation.read_csv(final))
    return member, None


def on_grid(member, grid):
    """The dam-mm series at the common times (linear between frames): front as Z = x_max / a."""
    ts = member["series"]["t"]
    out = {"front": [validation.interpolate(ts, member["series"]["x_max"], t) / validation.A for t in grid]}
    for k in DAM_SERIES:
        out[k] = [validation.interpolate(ts, member["series"][k], t) for t in grid]
    return out


def ensemble(build, rung, scene, h, dt, seconds, members, threads, tmp, study, frame_dt):
    """members runs at one point: {'members': [...], 'rows': [run rows], 'status': ok|failed: ...}."""
    got, rows = [], []
    for seed in range(members):
        log(f"{study}: {scene} {rung['label']} h = {h:g}, dt = {dt:.4g}, {seconds:g} s, member {seed + 1} of "
            f"{members}")
        load = os.getloadavg()[0]  # the machine's load as the run starts: a busy machine slows every figure
        member, why = run_member(build, rung, scene, h, dt, seconds, seed, threads, tmp, frame_dt)
        row = {"kind": "run", "load_1min": round(load, 2), "study": study, "scene": scene, "rung": rung["ident"],
               "precision": rung["precision"],
               "threads": threads if rung["parallel"] else 1, "h": h, "dt": dt, "seed": seed, "t_end": seconds,
               "status": "ok" if member else "failed: " + why}
        if member:
            s = member["summary"]
            row.update({"n": s["n"], "steps": s["steps"], "wall_s": round(s["wall_s"], 4),
                        "output_s": round(s["phases_s"]["output"], 4),
                        "s_per_sim_s": round(s["wall_s"] / member["seconds"], 5)})
            if scene == "still":
                row.update({"still_slope": round(member["still"]["slope_ratio"], 4),
                            "still_mean_abs_error": round(member["still"]["mean_abs_error"], 4)})
            else:
                row["front_Z_end"] = round(member["series"]["x_max"][-1] / validation.A, 5)
            got.append(member)
        rows.append(row)
        if not member:
            log(f"{study}: {rung['label']} h = {h:g} member {seed + 1} failed: {why}")
            break
    status = "ok" if len(got) == members else rows[-1]["status"]
    return {"members": got, "rows": rows, "status": status, "h": h, "dt": dt, "rung": rung, "scene": scene,
            # the cost: the fastest member, the one least slowed by whatever else the machine was running
            "s_per_sim_s": min(r["s_per_sim_s"] for r in rows if "s_per_sim_s" in r) if got else None,
            "wall_s": min(r["wall_s"] for r in rows if "wall_s" in r) if got else None,
            "n": got[0]["summary"]["n"] if got else None}


# --- errors ------------------------------------------------------------------------------------------------


def mean_over(lists):
    return [sum(v) / len(lists) for v in zip(*lists)]


class DamErrors:
    """Errors of dam-mm ensemble means against the reference ensemble's mean and against the experiments."""

    def __init__(self, grid):
        self.grid = grid
        self.window = [i for i, t in enumerate(grid) if FRONT_WINDOW[0] <= t * TIME_SCALE <= FRONT_WINDOW[1]]

    def prepare(self, ens):
        ens["grid"] = [on_grid(m, self.grid) for m in ens["members"]]

    def mean(self, ens, idx):
        return {k: mean_over([ens["grid"][i][k] for i in idx]) for k in ("front",) + DAM_SERIES}

    def vs_ref(self, obs, s, r):
        """One series s against r (ensemble means, or a member against its own mean)."""
        if obs == "front":
            return max((abs(s[i] / r[i] - 1) for i in self.window), default=float("nan"))
        exc = max(r) - min(r)
        d = [(a - b) / exc for a, b in zip(s[1:], r[1:])]
        return math.sqrt(sum(x * x for x in d) / len(d))

    def vs_experiment(self, ens, idx):
        """validation's measure: the largest |Z/Z_exp - 1| of the mean over the tabulated T in 0.8-2.6, the worse of
        the two experiments (NaN when the run is too short to reach T = 0.8)."""
        fronts = [[z / validation.A for z in ens["members"][i]["series"]["x_max"]] for i in idx]
        T = [t * TIME_SCALE for t in ens["members"][idx[0]]["series"]["t"]]
        _, rows = validation.front_against_experiments(ens["h"], T, fronts)
        errs = [abs(r["relative_error"]) for r in rows if not math.isnan(r["relative_error"])]
        return max(errs) if errs else float("nan")

    def error(self, obs, target, ens, ref, idx, ridx):
        if target == "experiment":
            return self.vs_experiment(ens, idx)
        return self.vs_ref(obs, self.mean(ens, idx)[obs], self.mean(ref, ridx)[obs])

    def single(self, obs, target, ens, ref):
        """Each member alone against the target (with the whole reference)."""
        all_r = list(range(len(ref["members"]))) if ref else None
        return [self.error(obs, target, ens, ref, [i], all_r) for i in range(len(ens["members"]))]

    def spread(self, obs, target, ens):
        """s / sqrt(M): each member against its own ensemble's mean, by the same measure."""
        idx = list(range(len(ens["members"])))
        m = self.mean(ens, idx)
        if target == "experiment":  # the front against its own ensemble mean over the same window
            d = [self.vs_ref("front", g["front"], m["front"]) for g in ens["grid"]]
        else:
            d = [self.vs_ref(obs, g[obs], m[obs]) for g in ens["grid"]]
        return floor_of(d)


class StillErrors:
    """Errors of still-water ensembles: the fitted slope and the ten-layer profile."""

    def prepare(self, ens):
        ens["grid"] = [m["still"] for m in ens["members"]]

    @staticmethod
    def layers(st):
        return [b["p_mean"] for b in st["profile"]]

    def mean_slope(self, ens, idx):
        return sum(ens["grid"][i]["slope_ratio"] for i in idx) / len(idx)

    def mean_layers(self, ens, idx):
        return mean_over([self.layers(ens["grid"][i]) for i in idx])

    @staticmethod
    def scale(ens):
        return validation.RHO0 * validation.G * ens["grid"][0]["depth"]

    def error(self, obs, target, ens, ref, idx, ridx):
        if obs == "still_slope":
            s = self.mean_slope(ens, idx)
            if target == "experiment":
                return abs(s - 1)
            r = self.mean_slope(ref, ridx)
            return abs(s - r) / r
        if target == "experiment":
            return sum(ens["grid"][i]["mean_abs_error"] for i in idx) / len(idx)
        a, b = self.mean_layers(ens, idx), self.mean_layers(ref, ridx)
        return sum(abs(x - y) for x, y in zip(a, b)) / min(len(a), len(b)) / self.scale(ref)

    def single(self, obs, target, ens, ref):
        all_r = list(range(len(ref["members"]))) if ref else None
        return [self.error(obs, target, ens, ref, [i], all_r) for i in range(len(ens["members"]))]

    def spread(self, obs, target, ens):
        idx = list(range(len(ens["members"])))
        if obs == "still_slope":
            m = self.mean_slope(ens, idx)
            d = [(g["slope_ratio"] - m) / (m if target == "reference" else 1) for g in ens["grid"]]
        elif target == "experiment":
            m = sum(g["mean_abs_error"] for g in ens["grid"]) / len(idx)
            d = [g["mean_abs_error"] - m for g in ens["grid"]]
        else:
            m = self.mean_layers(ens, idx)
            d = [sum(abs(x - y) for x, y in zip(self.layers(g), m)) / len(m) / self.scale(ens) for g in ens["grid"]]
        return floor_of(d)


def floor_of(deviations):
    """s / sqrt(M), s the RMS of the members' deviations from their mean with M - 1 degrees of freedom."""
    m = len(deviations)
    if m < 2:
        return float("nan")
    s = math.sqrt(sum(d * d for d in deviations) / (m - 1))
    return s / math.sqrt(m)


def fit(hs, errors):
    """Least squares of log(error) on log(h): (p, standard error of p, log C); NaN where under three points."""
    pts = [(math.log(h), math.log(e)) for h, e in zip(hs, errors) if e and e > 0 and math.isfinite(e)]
    k = len(pts)
    if k < 3:
        return float("nan"), float("nan"), float("nan")
    mx = sum(x for x, _ in pts) / k
    my = sum(y for _, y in pts) / k
    sxx = sum((x - mx) ** 2 for x, _ in pts)
    p = sum((x - mx) * (y - my) for x, y in pts) / sxx
    c = my - p * mx
    ssr = sum((y - c - p * x) ** 2 for x, y in pts)
    return p, math.sqrt(ssr / (k - 2) / sxx), c


def fit_ref_corrected(hs, errors, h_ref):
    """The order if the reference itself is off by C h_ref^p: least squares of log(error) on log(h^p - h_ref^p)
    over p (golden section on 0.05..6); NaN where under three points."""
    pts = [(h, math.log(e)) for h, e in zip(hs, errors) if e and e > 0 and math.isfinite(e) and h > h_ref]
    if len(pts) < 3:
        return float("nan")

    def ssr(p):
        xs = [math.log(h ** p - h_ref ** p) for h, _ in pts]
        c = sum(y - x for x, (_, y) in zip(xs, pts)) / len(pts)
        return sum((y - x - c) ** 2 for x, (_, y) in zip(xs, pts))

    lo, hi = 0.05, 6.0
    g = (math.sqrt(5) - 1) / 2
    a, b = hi - g * (hi - lo), lo + g * (hi - lo)
    for _ in range(60):
        if ssr(a) < ssr(b):
            hi, b = b, a
            a = hi - g * (hi - lo)
        else:
            lo, a = a, b
            b = lo + g * (hi - lo)
    return (lo + hi) / 2


def log_residual(hs, errors, p, h_ref=None):
    """The RMS residual of log(error) about the best fit of log C + p log(h) (or, with h_ref, of
    log C + log(h^p - h_ref^p)) at the given p."""
    pts = [(h, math.log(e)) for h, e in zip(hs, errors) if e and e > 0 and math.isfinite(e)]
    xs = [math.log(h ** p - h_ref ** p) if h_ref else p * math.log(h) for h, _ in pts]
    c = sum(y - x for x, (_, y) in zip(xs, pts)) / len(pts)
    return math.sqrt(sum((y - x - c) ** 2 for x, (_, y) in zip(xs, pts)) / len(pts))


def percentile(values, q):
    vals = sorted(v for v in values if math.isfinite(v))
    if not vals:
        return float("nan")
    pos = q * (len(vals) - 1)
    i = int(pos)
    j = min(i + 1, len(vals) - 1)
    return vals[i] + (pos - i) * (vals[j] - vals[i])


def verdict(p, sigma, above, points):
    """Judged on p and sigma as the tables print them (two decimals), so a cell never reads against itself."""
    if points < 3 or not math.isfinite(p):
        return "too few points"
    if above < 3:
        return f"inside the noise floor ({above} of {points} points above it)"
    p, sigma = round(p, 2), round(sigma, 2)
    if p - 2 * sigma > 0:
        return "converges"
    if p + 2 * sigma < 0:
        return "grows as h shrinks"
    return "no measurable convergence"


def study_errors(calc, measures, series, ref, axis, boots, base):
    """Error rows for every point of `series` (ensembles along h or dt, of one rung) and the fitted order of
    each measure. axis: 'h' or 'dt'. The bootstrap's resamples depend only on the measure and the study, so two
    rungs with the same results get the same uncertainties."""
    rows = []
    ok = [e for e in series if e["status"] == "ok"]
    for obs, target in measures:
        if target == "reference" and (ref is None or ref["status"] != "ok"):
            continue
        rng = random.Random(zlib.crc32(f"{axis}/{ok[0]['scene'] if ok else ''}/{obs}/{target}".encode()))
        errs, floors = [], []
        reps = [[] for _ in ok]  # bootstrap replicates of the error at each point
        p_boot = []
        for _ in range(boots):
            rr = [rng.randrange(len(ref["members"])) for _ in ref["members"]] if target == "reference" else None
            here = []
            for k, e in enumerate(ok):
                idx = [rng.randrange(len(e["members"])) for _ in e["members"]]
                v = calc.error(obs, target, e, ref, idx, rr)
                reps[k].append(v)
                here.append(v)
            p_boot.append(fit([e[axis] for e in ok], here)[0])
        for k, e in enumerate(ok):
            all_i = list(range(len(e["members"])))
            all_r = list(range(len(ref["members"]))) if target == "reference" else None
            err = calc.error(obs, target, e, ref, all_i, all_r)
            floor = calc.spread(obs, target, e)
            if target == "reference":
                floor = math.hypot(floor, calc.spread(obs, target, ref))
            single = calc.single(obs, target, e, ref)
            errs.append(err)
            floors.append(floor)
            rows.append({**base, "kind": "error", "scene": e["scene"], "rung": e["rung"]["ident"],
                         "precision": e["rung"]["precision"], "threads": e["rows"][0]["threads"], "h": e["h"],
                         "dt": e["dt"], "members": len(e["members"]), "n": e["n"], "t_end": e["rows"][0]["t_end"],
                         "wall_s": e["wall_s"], "s_per_sim_s": e["s_per_sim_s"], "status": "ok",
                         "observable": obs, "target": target, "error": sig(err),
                         "error_lo": sig(percentile(reps[k], 0.16)), "error_hi": sig(percentile(reps[k], 0.84)),
                         "noise_floor": sig(floor), "error_single_median": sig(statistics.median(single)),
                         "error_single_max": sig(max(single))})
        if len(ok) >= 3:
            xs = [e[axis] for e in ok]
            p, se, c = fit(xs, errs)
            lo, hi = percentile(p_boot, 0.16), percentile(p_boot, 0.84)
            sigma = math.hypot(se, (hi - lo) / 2) if math.isfinite(lo) else se
            above = sum(1 for e, f in zip(errs, floors) if math.isfinite(e) and (not math.isfinite(f) or e > f))
            points = sum(1 for e in errs if math.isfinite(e) and e > 0)
            ref_axis = base.get("ref_h") if axis == "h" else base.get("ref_dt")
            corrected = fit_ref_corrected(xs, errs, ref_axis) if target == "reference" else float("nan")
            rows.append({**base, "kind": "order", "scene": ok[0]["scene"], "rung": ok[0]["rung"]["ident"],
                         "precision": ok[0]["rung"]["precision"], "threads": ok[0]["rows"][0]["threads"],
                         "h": ok[0]["h"] if axis == "dt" else "", "dt": "", "members": len(ok[0]["members"]),
                         "status": "ok", "observable": obs, "target": target, "order": sig(p), "order_se": sig(se),
                         "order_lo": sig(lo), "order_hi": sig(hi), "fit_log_c": sig(c),
                         "order_ref_corrected": sig(corrected), "points": points, "above_floor": above,
                         "hs": " ".join(f"{x:g}" for x in xs), "verdict": verdict(p, sigma, above, points)})
    for e in series:
        if e["status"] != "ok":
            rows.append({**base, "kind": "error", "scene": e["scene"], "rung": e["rung"]["ident"],
                         "precision": e["rung"]["precision"], "h": e["h"], "dt": e["dt"], "status": e["status"]})
    return rows


def sig(x, digits=4):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return ""
    return float(f"{x:.{digits}g}")


# --- tables ------------------------------------------------------------------------------------------------


def load(path):
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        refuse(f"{path}: cannot read it ({e.strerror})")
    if not rows or "kind" not in rows[0]:
        refuse(f"{path}: not a convergence CSV")
    for r in rows:
        for k in ("h", "dt", "error", "error_lo", "error_hi", "noise_floor", "error_single_median", "error_single_max",
                  "s_per_sim_s", "order", "order_se", "order_lo", "order_hi", "order_ref_corrected", "ref_h", "ref_dt",
                  "members", "ref_members", "threads", "n", "points", "above_floor", "t_end"):
            try:
                r[k] = float(r[k])
            except (KeyError, TypeError, ValueError):
                r[k] = None
    return rows


def pct(x):
    if x is None:
        return "n/a"
    return f"{100 * x:.2g}%" if x < 0.1 else f"{100 * x:.0f}%" if x >= 1 else f"{100 * x:.1f}%"


def label(r):
    return f"`{r['rung']}`" + (" (double)" if r["precision"] == "double" else "")


def order_text(r):
    if r is None or r["order"] is None:
        return ""
    lo, hi = r["order_lo"], r["order_hi"]
    sigma = math.hypot(r["order_se"], (hi - lo) / 2) if lo is not None and hi is not None else r["order_se"]
    return f"{r['order']:.2f} ± {sigma:.2f}"


def budget_table(rows, stamp):
    errs = [r for r in rows if r["kind"] == "error" and r["status"] == "ok" and r["study"] == "h"]
    members = {r["scene"]: int(r["members"]) for r in errs}
    head = ["to get", "with"] + [f"within {100 * b:g}%" for b in BUDGETS]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for obs, target, text in MEASURES:
        here = [r for r in errs if r["observable"] == obs and r["target"] == target and r["error"] is not None]
        if not here:
            continue
        finest = min(r["h"] for r in here)
        one, mean = [text, "one run"], ["", f"the mean of {int(here[0]['members'])} runs"]
        for budget in BUDGETS:
            single = [r for r in here if r["error_single_max"] is not None and r["error_single_max"] <= budget]
            if single:
                b = min(single, key=lambda r: r["s_per_sim_s"])
                one.append(f"{label(b)}, h = {b['h']:g}: {b['s_per_sim_s']:.3g} ({pct(b['error_single_max'])})")
            else:
                one.append(f"not at h ≥ {finest:g}")
            ens = [r for r in here if r["error"] <= budget and (r["noise_floor"] is None or r["noise_floor"] < budget)]
            if ens:
                b = min(ens, key=lambda r: r["s_per_sim_s"])
                m = int(b["members"])
                mean.append(f"{label(b)}, h = {b['h']:g}: {m} x {b['s_per_sim_s']:.3g} = {m * b['s_per_sim_s']:.3g} "
                            f"({pct(b['error'])}, floor {pct(b['noise_floor'])})")
            elif any(r["error"] <= budget for r in here):
                mean.append("only inside the noise floor")
            else:
                mean.append(f"not at h ≥ {finest:g}")
        lines += ["| " + " | ".join(one) + " |", "| " + " | ".join(mean) + " |"]
    lines += ["", "Each cell: the cheapest point of the work-precision diagram within the budget, its cost in wall "
              "seconds per simulated second (one run: the fastest of the members; 2 threads for parallel rungs) and, "
              "in brackets, its error. One run: every member of its ensemble was within the budget (the worst is "
              f"quoted). The mean of M runs (dam-mm: {members.get('dam-mm', '?')}, "
              f"still: {members.get('still', '?')}): "
              "the ensemble mean's error is within the budget and its noise floor below it; it costs M runs. " + stamp]
    return "\n".join(lines)


def errors_table(rows, stamp):
    ref_rung = next((r["ref_rung"] for r in rows if r.get("ref_rung")), "")
    errs = [r for r in rows if r["kind"] == "error" and r["status"] == "ok" and r["study"] == "h"
            and f"{r['rung']}{'-f64' if r['precision'] == 'double' else ''}" == ref_rung]
    hs = sorted({r["h"] for r in errs}, reverse=True)
    head = ["error of the ensemble mean (noise floor)"] + [f"h = {h:g}" for h in hs]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for obs, target, text in MEASURES:
        cells = [text]
        for h in hs:
            r = next((r for r in errs if r["observable"] == obs and r["target"] == target and r["h"] == h), None)
            cells.append(f"{pct(r['error'])} ({pct(r['noise_floor'])})" if r and r["error"] is not None else "")
        if any(cells[1:]):
            lines.append("| " + " | ".join(cells) + " |")
    slopes = {h: [r["still_slope"] for r in rows if r["kind"] == "run" and r["study"] == "h" and r["scene"] == "still"
                  and r["status"] == "ok" and float(r["h"]) == h and r["rung"] + ("-f64" if r["precision"] == "double"
                                                                               else "") == ref_rung]
              for h in hs}
    if any(slopes.values()):
        lines.append("| still: fitted slope / (rho0 g), members' range | " + " | ".join(
            f"{min(map(float, v)):.2f} - {max(map(float, v)):.2f}" if v else "" for v in slopes.values()) + " |")
    cost = {h: next((r["s_per_sim_s"] for r in errs if r["h"] == h and r["scene"] == "dam-mm"), None) for h in hs}
    lines.append("| dam-mm: s per simulated s, one run | " + " | ".join(f"{c:.3g}" if c else "" for c in cost.values())
                 + " |")
    ref = next((r for r in rows if r["kind"] == "run" and r["study"] == "reference" and r["scene"] == "dam-mm"), None)
    sref = next((r for r in rows if r["kind"] == "run" and r["study"] == "reference" and r["scene"] == "still"), None)
    lines += ["", f"`{ref_rung}`; the reference: `{ref_rung}` at h = {ref['h']:g} (dam-mm, n = {int(float(ref['n']))}, "
              f"{int(ref['ref_members'])} runs)" if ref else "", ""]
    if sref:
        lines[-2] += f" and h = {sref['h']:g} (still, n = {int(float(sref['n']))}, {int(sref['ref_members'])} runs)"
    lines[-2] += (". Front: the largest relative error over T = 0.8-2.6; centre of mass and energies: the RMS "
                  "difference over the run over the reference's excursion; still slope: relative; still profile: the "
                  f"layers' mean |p - p_ref| over rho0 g H. {stamp}")
    return "\n".join(line for line in lines if line is not None)


def orders_table(rows, stamp):
    orders = [r for r in rows if r["kind"] == "order"]
    h_orders = [r for r in orders if r["study"] == "h"]
    rungs = []
    for r in h_orders:
        key = (r["rung"], r["precision"])
        if key not in rungs:
            rungs.append(key)
    dt = [r for r in orders if r["study"] == "dt"]
    head = ["order p of the error"] + [f"in h: `{k}`" + (" (double)" if p == "double" else "") for k, p in rungs]
    if dt:
        head.append(f"in dt: `{dt[0]['rung']}`, h = {dt[0]['h']:g}")
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for obs, target, text in MEASURES:
        cells = [text]
        for key in rungs:
            r = next((r for r in h_orders if (r["rung"], r["precision"]) == key and r["observable"] == obs
                      and r["target"] == target), None)
            cells.append(f"{order_text(r)}: {r['verdict']}" if r else "")
        if dt:
            r = next((r for r in dt if r["observable"] == obs and r["target"] == target), None)
            cells.append(f"{order_text(r)}: {r['verdict']}" if r else "")
        if any(cells[1:]):
            lines.append("| " + " | ".join(cells) + " |")
    any_h = h_orders[0] if h_orders else None
    lines += ["", "p ± sigma: the least-squares slope of log(error) on log(h) (or log(dt)), sigma the fit's standard "
              "error and half the 16-84% range of p over bootstrap replicates of the ensembles, in quadrature; "
              "'converges' when p - 2 sigma > 0 with at least three points above their noise floor"
              + (f"; h = {any_h['hs'].replace(' ', ', ')} against h = {any_h['ref_h']:g}" if any_h else "")
              + (f"; dt = {dt[0]['hs'].replace(' ', ', ')} against dt = {dt[0]['ref_dt']:g}" if dt else "")
              + f". {stamp}"]
    lines += [""] + findings(rows)
    return "\n".join(lines)


def short(key):
    return LABEL[key].replace("dam-mm ", "").replace(" vs the reference", "")


def findings(rows):
    """The key claims, stated against this run's numbers (written with the tables, so a rerun cannot leave a
    sentence that contradicts them)."""
    out = ["In this run:"]
    ref_rung = next((r["ref_rung"] for r in rows if r.get("ref_rung")), "")

    def is_ref(r):
        return f"{r['rung']}{'-f64' if r['precision'] == 'double' else ''}" == ref_rung

    mine = [r for r in rows if r["kind"] == "error" and r["status"] == "ok" and r["study"] == "h" and is_ref(r)]
    order = {(r["observable"], r["target"]): r for r in rows if r["kind"] == "order" and r["study"] == "h"
             and is_ref(r)}

    def span(obs, target):  # (h, error, floor), coarse first
        return sorted(((r["h"], r["error"], r["noise_floor"]) for r in mine if r["observable"] == obs
                       and r["target"] == target and r["error"] is not None), reverse=True)

    def with_order(key):
        o = order.get(key)
        return f"order {order_text(o)} ({o['verdict']})" if o else "no order fitted"

    fe = span("front", "experiment")
    if fe:
        o = order.get(("front", "experiment"))
        tail = ("it shrinks with h" if o and o["verdict"] == "converges" else
                "it does not shrink with h, so what is left at fine h is the model's (and the experiment's), not "
                "the resolution's")
        out.append(f"- The front against experiment (`{ref_rung}`, largest |Z/Z_exp - 1| over T = 0.8-2.6): "
                   + ", ".join(f"{pct(e)} at h = {h:g}" for h, e, _ in fe)
                   + f"; {with_order(('front', 'experiment'))}; {tail}.")
    fr = span("front", "reference")
    if fr:
        out.append("- The front against the reference: " + ", ".join(f"{pct(e)} (floor {pct(f)}) at h = {h:g}"
                                                                     for h, e, f in fr)
                   + f"; {with_order(('front', 'reference'))}.")
    groups = {}
    for key, o in order.items():
        if key[1] == "reference":
            verdict_, _, detail = o["verdict"].partition(" (")
            groups.setdefault(verdict_, []).append(f"{short(key)} (p = {order_text(o)}"
                                                   + (f"; {detail}" if detail else ")"))
    if groups:
        out.append(f"- Against the reference in h (`{ref_rung}`): " + "; ".join(
            f"{verdict}: {', '.join(items)}"
            for verdict, items in sorted(groups.items(), key=lambda g: g[0] != "converges"))
                   + ".")
    conv = [(key, o) for key, o in order.items() if key[1] == "reference" and o["verdict"] == "converges"]
    if conv:
        ref_h = conv[0][1]["ref_h"]
        cells, moved = [], []
        for key, o in conv:
            pts = sorted((r["h"], r["error"]) for r in mine if (r["observable"], r["target"]) == key
                         and r["error"] is not None)
            hs_, es_ = [h for h, _ in pts], [e for _, e in pts]
            q = fit_ref_corrected(hs_, es_, ref_h)
            cells.append(f"{short(key)} {q:.2f} (RMS residual of log error {log_residual(hs_, es_, q, ref_h):.2f}; "
                         f"the plain fit's {log_residual(hs_, es_, o['order']):.2f})")
            if abs(q - o["order"]) > math.hypot(o["order_se"], (o["order_hi"] - o["order_lo"]) / 2):
                moved.append(short(key))
        out.append(f"- These orders are fitted over h = {min(r['h'] for r in mine):g} to {max(r['h'] for r in mine):g} "
                   f"against a reference at h = {ref_h:g}. Allowing the reference an error of its own, C h_ref^p "
                   f"(error = C (h^p - h_ref^p)), the same errors give p = " + ", ".join(cells)
                   + (f": for {', '.join(moved)} the choice between the two models moves p by more than its ± "
                      "(a finer reference, or the differences between successive h, would tell the two apart)."
                      if moved else "."))
    slopes = [float(r["still_slope"]) for r in rows if r["kind"] == "run" and r["scene"] == "still"
              and r["status"] == "ok" and r.get("still_slope") not in (None, "")]
    if slopes:
        hs_st = sorted({r["h"] for r in rows if r["kind"] == "run" and r["scene"] == "still" and r["status"] == "ok"})
        sh = order.get(("still_slope", "experiment"))
        converges = sh and sh["verdict"] == "converges"
        out.append(f"- Still water {'approaches' if converges else 'does not converge to'} hydrostatics: every run's "
                   f"fitted slope is {min(slopes):.2f} to {max(slopes):.2f} rho0 g (1 is hydrostatic) from "
                   f"h = {hs_st[-1]:g} to {hs_st[0]:g}, and |slope - 1| has "
                   f"{with_order(('still_slope', 'experiment'))}"
                   + ("." if converges else
                      ": at a fixed neighbour count (spacing ratio 1.3, about four neighbours within h) the discrete "
                      "pressure gradient does not approach the hydrostatic one as h shrinks (docs/validation.md), and "
                      "more neighbours are unstable with this scheme (spacing ratio 1.5 or more, docs/validation.md)."))
    wp = [r for r in rows if r["kind"] == "error" and r["status"] == "ok" and r["study"] == "h"
          and r["error"] is not None]
    if wp:
        def above(r):
            return r["noise_floor"] is None or r["error"] > r["noise_floor"]
        panels, per_h = {}, {}
        for r in wp:
            panels.setdefault((r["observable"], r["target"]), []).append(r)
            per_h.setdefault((r["scene"], r["h"]), []).append(r)
        inside = [LABEL[k] for k, v in panels.items() if not any(above(r) for r in v)]
        quiet = [f"{scene} h = {h:g}" for (scene, h), v in per_h.items() if not any(above(r) for r in v)]
        least = min(sum(map(above, v)) / len(v) for v in per_h.values())
        out.append(f"- The work-precision diagram: {sum(map(above, wp))} of {len(wp)} points are above their noise "
                   f"floor; " + ("no panel is entirely inside it" if not inside else
                                 "entirely inside it: " + ", ".join(inside))
                   + ("" if quiet else f", and at every h (of either scene) at least {100 * least:.0f}% of the points "
                      "are above it") + (f"; nothing is above it at {', '.join(quiet)}" if quiet else "") + ".")
    dts = [r for r in rows if r["kind"] == "order" and r["study"] == "dt"]
    if dts:
        dt_err = [r for r in rows if r["kind"] == "error" and r["study"] == "dt" and r["status"] == "ok"
                  and r["observable"] == "front" and r["target"] == "reference"]
        text = f"- In dt at h = {dts[0]['h']:g} (`{dts[0]['rung']}`): "
        if dt_err:
            text += ("the front is " + ", ".join(f"{pct(r['error'])} (floor {pct(r['noise_floor'])}) "
                                                  f"at dt = {r['dt']:g}"
                                                  for r in sorted(dt_err, key=lambda r: -r["dt"]))
                     + f" off the dt = {dts[0]['ref_dt']:g} ensemble; ")
        by = {}
        for r in dts:
            key = (r["observable"], r["target"])
            name = short(key) if key[1] == "reference" else "front vs experiment"
            verdict_, _, detail = r["verdict"].partition(" (")
            by.setdefault(verdict_, []).append(f"{name} (p = {order_text(r)}" + (f"; {detail}" if detail else ")"))
        text += "; ".join(f"{verdict}: {', '.join(items)}" for verdict, items in by.items())
        dt_h = dts[0]["h"]
        pairs = []
        for obs, target in [(o, t) for o, t, _ in MEASURES if t == "reference" and not o.startswith("still")]:
            from_dt = [r["error"] for r in rows if r["kind"] == "error" and r["study"] == "dt" and r["status"] == "ok"
                       and r["observable"] == obs and r["target"] == target and r["error"] is not None]
            from_h = [r["error"] for r in mine if r["observable"] == obs and r["target"] == target and r["h"] == dt_h]
            if from_dt and from_h:
                pairs.append(f"{short((obs, target))} {pct(max(from_dt))} against {pct(from_h[0])}")
        if pairs:
            text += (f". The largest error any of these dt leaves, against what h = {dt_h:g} leaves against the h "
                     "reference: " + ", ".join(pairs))
        out.append(text + ".")
    return out


def write_tables(pages, rows):
    commit, date, cpu = rows[0]["commit"], rows[0]["date"], rows[0]["cpu"]
    stamp = (f"Measured by `make convergence` (bench/convergence.py), {cpu} ({rows[0]['cores']} cores), "
             f"commit `{commit}`, {date}; every run is a row of the CSV.")
    splice(pages, "convergence", budget_table(rows, stamp), "Error budgets over resolution (make convergence)",
           "bench/convergence.py")
    splice(pages, "convergence-errors", errors_table(rows, stamp), "Errors over resolution (make convergence)",
           "bench/convergence.py")
    splice(pages, "convergence-orders", orders_table(rows, stamp), "Observed orders (make convergence)",
           "bench/convergence.py")


# --- main --------------------------------------------------------------------------------------------------


def main():
    ap = Refuse(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("build", nargs="?", help="the build folder (its bin/ holds sph-<rung>)")
    ap.add_argument("--hs", default="0.02,0.014,0.01,0.007,0.005", help="dam-mm h values (three or more)")
    ap.add_argument("--ref-h", type=float, default=0.0025, help="the reference's h (finer than every --hs)")
    ap.add_argument("--rungs", default="simd,simdpar,nostate,nostate-f64",
                    help="rungs of the work-precision diagram; IDENT-f64 for a double build")
    ap.add_argument("--ref-rung", default="simdpar", help="the rung of the references and of the dt study")
    ap.add_argument("--threads", type=int, default=2, help="threads for parallel rungs")
    ap.add_argument("--members", type=int, default=6, help="ensemble size at each point (2 or more)")
    ap.add_argument("--ref-members", type=int, default=8, help="ensemble size of the dam-mm reference")
    ap.add_argument("--t-end", type=float, default=0.3, help="dam-mm simulated seconds (0.3: T = 2.66)")
    ap.add_argument("--dt-per-h", type=float, default=0.005, help="dt = this x h (0.005: c0 dt / h = 0.16)")
    ap.add_argument("--dt-h", type=float, default=0.01, help="h of the dt study")
    ap.add_argument("--dts", default="1e-4,5e-5,2.5e-5,1.25e-5", help="dt values of the dt study (three or more)")
    ap.add_argument("--ref-dt", type=float, default=3.125e-6, help="the dt study's reference step")
    ap.add_argument("--still-hs", default="0.02,0.014,0.01,0.007", help="still h values (three or more)")
    ap.add_argument("--still-ref-h", type=float, default=0.005, help="the still reference's h")
    ap.add_argument("--still-seconds", type=float, default=2.0, help="still simulated seconds")
    ap.add_argument("--still-rungs", default="simdpar,nostate-f64", help="rungs of the still-water study")
    ap.add_argument("--still-members", type=int, default=3, help="still ensemble size at each point")
    ap.add_argument("--still-ref-members", type=int, default=3, help="still reference ensemble size")
    ap.add_argument("--max-run-seconds", type=float, default=30.0,
                    help="a rung stops at the h where one run took, or is predicted to take, longer")
    ap.add_argument("--bootstrap", type=int, default=200, help="bootstrap replicates for the uncertainties")
    ap.add_argument("--csv", default="build/results/convergence.csv")
    add_pages_argument(ap)
    ap.add_argument("--registry", help="the rung registry (sph-naive --list); default: ask BUILD/bin/sph-naive")
    ap.add_argument("--from-csv", help="write the tables again from an earlier --csv, running nothing")
    args = ap.parse_args()
    if args.from_csv:
        rows = load(args.from_csv)
        if args.readme:
            write_tables(args.readme, rows)
        else:
            stamp = f"commit `{rows[0]['commit']}`, {rows[0]['date']}"
            print(budget_table(rows, stamp), errors_table(rows, stamp), orders_table(rows, stamp), sep="\n\n")
        return
    if not args.build:
        refuse("BUILD is required (the build folder), or --from-csv")
    hs = numbers(args.hs, "--hs", 3)
    dts = numbers(args.dts, "--dts", 3)
    still_hs = numbers(args.still_hs, "--still-hs", 3)
    for what, v in (("--members", args.members), ("--ref-members", args.ref_members),
                    ("--still-members", args.still_members), ("--still-ref-members", args.still_ref_members)):
        if v < 2:
            refuse(f"{what} must be 2 or more (the noise floor is the members' spread), got {v}")
    if not 0 < args.ref_h < min(hs):
        refuse(f"--ref-h must be finer than every --hs (got {args.ref_h:g}, finest h {min(hs):g})")
    if not 0 < args.still_ref_h < min(still_hs):
        refuse(f"--still-ref-h must be finer than every --still-hs (got {args.still_ref_h:g})")
    if not 0 < args.ref_dt < min(dts):
        refuse(f"--ref-dt must be smaller than every --dts (got {args.ref_dt:g})")
    if args.t_end <= 0 or args.still_seconds <= 0 or args.dt_per_h <= 0 or not 0 < args.dt_h <= 1:
        refuse("--t-end, --still-seconds, --dt-per-h must be > 0 and --dt-h in (0, 1]")
    if args.threads < 1 or args.bootstrap < 2 or args.max_run_seconds <= 0:
        refuse("--threads must be >= 1, --bootstrap >= 2, --max-run-seconds > 0")
    if not os.access(os.path.join(args.build, "bin", "sph-naive"), os.X_OK):
        refuse(f"{args.build}/bin/sph-naive not found: build first (make)")
    reg = registry.read(args.registry, build=args.build)
    rungs = []
    for spec in args.rungs.split(","):
        if spec.strip():
            rungs.append(parse_rung(spec.strip(), reg))
    still_rungs = [parse_rung(spec.strip(), reg) for spec in args.still_rungs.split(",") if spec.strip()]
    if not rungs or not still_rungs:
        refuse("--rungs and --still-rungs need a rung each at least")
    ref_rung = parse_rung(args.ref_rung, reg)
    for r in rungs + still_rungs + [ref_rung]:
        if not os.access(os.path.join(args.build, "bin", f"sph-{r['exe']}"), os.X_OK):
            refuse(f"{args.build}/bin/sph-{r['exe']} not found: build first (make)")

    prov = provenance(args.build)
    commit, date = commit_and_date()
    base = {"ref_rung": args.ref_rung, "ref_h": args.ref_h, "ref_members": args.ref_members, "spacing_ratio": 1.3,
            "commit": commit or "unknown", "dirty": prov["git_dirty"], "date": date, "cpu": prov["cpu"],
            "cores": prov["cores"], "compiler": prov["compiler"], "host": prov["host"]}
    rows = []
    # dam-mm's common times: every FRAME_DT to t_end
    grid = [k * FRAME_DT for k in range(int(args.t_end / FRAME_DT + 1e-9) + 1)]
    dam = DamErrors(grid)
    still = StillErrors()
    dam_measures = [(o, t) for o, t, _ in MEASURES if not o.startswith("still")]
    still_measures = [(o, t) for o, t, _ in MEASURES if o.startswith("still")]
    with tempfile.TemporaryDirectory(prefix="sph-convergence-") as tmp:
        def point(rung, scene, h, dt, seconds, members, study):
            e = ensemble(args.build, rung, scene, h, dt, seconds, members, args.threads, tmp, study,
                         FRAME_DT if scene == "dam-mm" else 0.01)
            for r in e["rows"]:
                r.update({**base, "members": members})
                rows.append(r)
            if e["status"] == "ok":
                (dam if scene == "dam-mm" else still).prepare(e)
            return e

        def reference(scene, h, dt, seconds, members, failure):
            e = point(ref_rung, scene, h, dt, seconds, members, "reference")
            if e["status"] != "ok":
                refuse(f"the {scene} reference ({args.ref_rung}, h = {h:g}, dt = {dt:g}) failed: {e['status']}; "
                       f"{failure}")
            return e

        def along_h(scene, rungs_, hs_, seconds, members, ref, calc, measures):
            for rung in rungs_:
                series, stop = [], None
                for k, h in enumerate(hs_):
                    if stop:
                        rows.append({**base, "kind": "run", "study": "h", "scene": scene, "rung": rung["ident"],
                                     "precision": rung["precision"], "h": h, "dt": args.dt_per_h * h,
                                     "t_end": seconds, "members": members, "status": stop})
                        continue
                    e = point(rung, scene, h, args.dt_per_h * h, seconds, members, "h")
                    series.append(e)
                    if e["status"] != "ok":
                        stop = f"skipped: the run at h = {h:g} failed"
                    elif k + 1 < len(hs_):
                        predicted = e["wall_s"] * (h / hs_[k + 1]) ** 3
                        if max(e["wall_s"], predicted) > args.max_run_seconds:
                            stop = (f"skipped: a run at h = {h:g} took {e['wall_s']:.3g} s, predicted "
                                    f"{predicted:.3g} s at h = {hs_[k + 1]:g}, over --max-run-seconds "
                                    f"{args.max_run_seconds:g}")
                            log(f"{rung['label']} on {scene}: {stop}")
                log(f"{scene} {rung['label']}: errors and orders ({args.bootstrap} bootstrap replicates)")
                rows.extend(study_errors(calc, measures, series, ref, "h", args.bootstrap,
                                         {**base, "study": "h", "ref_h": ref["h"], "ref_members": len(ref["members"])}))

        # dam-mm: the reference, every rung along h, then the dt study
        dam_ref = reference("dam-mm", args.ref_h, args.dt_per_h * args.ref_h, args.t_end, args.ref_members,
                            "choose a coarser --ref-h")
        along_h("dam-mm", rungs, hs, args.t_end, args.members, dam_ref, dam, dam_measures)
        dt_ref = reference("dam-mm", args.dt_h, args.ref_dt, args.t_end, args.members, "choose another --ref-dt")
        series = [point(ref_rung, "dam-mm", args.dt_h, dt, args.t_end, args.members, "dt") for dt in dts]
        log(f"dt study: errors and orders ({args.bootstrap} bootstrap replicates)")
        rows.extend(study_errors(dam, dam_measures, series, dt_ref, "dt", args.bootstrap,
                                 {**base, "study": "dt", "ref_h": args.dt_h, "ref_dt": args.ref_dt,
                                  "ref_members": args.members}))
        for r in rows:
            if r.get("study") == "reference" and r.get("h") == args.dt_h and r.get("dt") == args.ref_dt:
                r["study"] = "dt-reference"
        # still water: the reference and every rung along h
        still_ref = reference("still", args.still_ref_h, args.dt_per_h * args.still_ref_h, args.still_seconds,
                              args.still_ref_members, "choose a coarser --still-ref-h")
        along_h("still", still_rungs, still_hs, args.still_seconds, args.still_members, still_ref, still,
                still_measures)

    for r in rows:
        if r.get("study") == "reference":
            r["ref_members"] = args.ref_members if r["scene"] == "dam-mm" else args.still_ref_members
    os.makedirs(os.path.dirname(args.csv) or ".", exist_ok=True)
    with open(args.csv, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=FIELDS, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    log(f"wrote {args.csv} ({len(rows)} rows)")
    if args.readme:
        write_tables(args.readme, load(args.csv))


if __name__ == "__main__":
    main()
