"""Validation against experiment and hydrostatics: `make validation`.

    python3 -m study.validation BUILD [--rung parbin] [--mm-sizes 0.02,0.01,0.005] [--still-sizes 0.02,0.01]
                                      [--still-seconds 2] [--spacing-ratio 1.3] [--results build/results]
                                      [--readme PAGE ...]
    python3 -m study.validation BUILD --from-csv results/validation_dam_mm.csv --readme PAGE ...   # no runs

dam-mm (a 0.25 x 0.5 column): the front x_max / a against T = t sqrt(2 g / a), with the Martin & Moyce
(1952) and Koshizuka & Oka (1996) tables (bench/study/experiments.py; docs/physics.md, facts used for
validation); error at each tabulated T from 0.8 to 2.6.
still (water 0.4 deep at rest): kinetic energy against time, and the pressure k (rho - rho0) of every
particle at the end against rho0 g (H - y), H = n hh^2 (the depth the particles fill at their initial
spacing). This scheme's summation density without wall particles is noisy at rest: the script reports
what it reaches (fitted slope against rho0 g, the offset, the mean absolute error over rho0 g H) and
does not tune anything.

Writes into --results: validation_dam_mm.csv (the error at each tabulated T), validation_still.csv (the
pressure profile by layer), and what the figures need: validation_dam_mm_front.csv (the ensemble's front
against T), validation_still_series.csv (kinetic energy and the density's relative RMS against t) and
validation_still_particles.csv (every particle's y and p at the end); and the validation table (marker
validation-table) into the --readme pages. plots/validation.py draws the figures from these files.
--from-csv reads validation_dam_mm.csv and the still water's series and particles beside it back.
"""
import math
import os
import struct
import sys
import tempfile

from study import cli, csvfiles, provenance, runner
from study.experiments import KOSHIZUKA_OKA, MARTIN_MOYCE
from study.pages import add_pages_argument, splice_or_print

A = 0.25  # column width
G = 9.8
RHO0 = 1000.0
K = 1e3
STILL_DEPTH = 0.4
log = cli.logger("validation")


def interpolate(ts, zs, t):
    for k in range(1, len(ts)):
        if ts[k] >= t:
            w = (t - ts[k - 1]) / (ts[k] - ts[k - 1])
            return (1 - w) * zs[k - 1] + w * zs[k]
    return float("nan")


def ratio_args(spacing_ratio):
    """--spacing-ratio for the simulator, only when it is not the starter's (the default runs stay the starter's
    command lines)."""
    return [] if spacing_ratio == 1.3 else ["--spacing-ratio", repr(spacing_ratio)]


def step_for(h):
    """The time step of these studies: 5e-5, scaled with h below h = 0.01 (c0 dt / h = 0.16 there)."""
    return 5e-5 * min(1.0, h / 0.01)


def front_against_experiments(h, T, fronts):
    """The ensemble mean of the fronts (Z = x_max / a, one list per member, all at the times T) and one row per
    tabulated experimental point with T in 0.8-2.6: the mean's relative error and the worst single member's."""
    members = len(fronts)
    mean = [sum(z) / members for z in zip(*fronts)]
    rows = []
    for name, table in (("Martin & Moyce", MARTIN_MOYCE), ("Koshizuka & Oka", KOSHIZUKA_OKA)):
        for t, z in table:
            if 0.8 <= t <= 2.6:
                zs = interpolate(T, mean, t)
                worst = max(abs(interpolate(T, f, t) / z - 1) for f in fronts)
                rows.append({"h": h, "members": members, "experiment": name, "T": t, "Z_experiment": z,
                             "Z_simulated_mean": round(zs, 4), "relative_error": round(zs / z - 1, 4),
                             "worst_member_abs_error": round(worst, 4)})
    return mean, rows


def dam_mm(build, rung, sizes, members, tmp, spacing_ratio=1.3):
    """The front of an ensemble per h: the unperturbed run and members - 1 runs perturbed by 1e-6 of the
    spacing. The front is one leading particle, which chaos moves: the mean is what is compared. A run that fails
    raises runner.RunFailed."""
    time_scale = math.sqrt(2 * G / A)
    runs, rows = {}, []
    for h in sizes:
        dt = step_for(h)
        steps_per_frame = max(1, round(1e-3 / dt))
        frames = int(0.45 / (steps_per_frame * dt)) + 1
        fronts = []
        for seed in range(members):
            obs = os.path.join(tmp, f"mm-{h}-{seed}.csv")
            log(f"dam-mm h = {h}: {rung}, dt = {dt:g}, {frames} frames, member {seed + 1} of {members}")
            perturb = ["--perturb", "1e-6", "--seed", str(seed)] if seed else []
            runner.simulate(build, rung, ["--scene", "dam-mm", "-s", repr(h), "-t", repr(dt), "-f",
                                          str(steps_per_frame), "-F", str(frames), "--observables", obs]
                            + perturb + ratio_args(spacing_ratio))
            data = csvfiles.read(obs)
            T = [float(r["t"]) * time_scale for r in data]
            fronts.append([float(r["x_max"]) / A for r in data])
        mean, against = front_against_experiments(h, T, fronts)
        runs[h] = (T, mean, [min(z) for z in zip(*fronts)], [max(z) for z in zip(*fronts)])
        rows += against
    return runs, rows


def still_profile(h, series, particles, spacing_ratio=1.3):
    """The still water's end state against hydrostatics, from one run's observables rows (`series`) and its
    final particles (`particles`, rows of --final-state): the fitted pressure slope over rho0 g between 2h and
    H - 2h, its offset, the mean |p - rho0 g (H - y)| / (rho0 g H), the profile in ten layers, the kinetic
    energy series."""
    h_float = struct.unpack("f", struct.pack("f", h))[0]  # the simulator's float h
    hh = struct.unpack("f", struct.pack("f", h_float / spacing_ratio))[0]  # its lattice spacing, a float
    depth = len(particles) * hh * hh  # the depth the particles fill at their initial spacing, unit width
    ys = [float(p["y"]) for p in particles]
    ps = [float(p["p"]) for p in particles]
    inner = [(y, p) for y, p in zip(ys, ps) if 2 * h <= y <= depth - 2 * h]
    n = len(inner)
    sy = sum(y for y, _ in inner)
    sp = sum(p for _, p in inner)
    syy = sum(y * y for y, _ in inner)
    syp = sum(y * p for y, p in inner)
    slope = (n * syp - sy * sp) / (n * syy - sy * sy)
    offset = (sp - slope * sy) / n
    scale = RHO0 * G * depth
    mean_abs = sum(abs(p - RHO0 * G * (depth - y)) for y, p in inner) / n / scale
    bins = 10
    profile = []
    for b in range(bins):
        lo, hi = depth * b / bins, depth * (b + 1) / bins
        sel = [p for y, p in zip(ys, ps) if lo <= y < hi]
        if sel:
            mid = (lo + hi) / 2
            mean = sum(sel) / len(sel)
            profile.append({"h": h, "y_lo": round(lo, 4), "y_hi": round(hi, 4), "particles": len(sel),
                            "p_mean": round(mean, 1), "p_hydrostatic": round(RHO0 * G * (depth - mid), 1),
                            "error_over_rho0_g_H": round((mean - RHO0 * G * (depth - mid)) / scale, 3)})
    ke = [(float(r["t"]), float(r["kinetic_energy"])) for r in series]
    peak = max(ke, key=lambda p: p[1])
    rho_rel_rms = [float(r["rho_rel_rms"]) for r in series]
    return {"n": len(particles), "depth": depth, "ys": ys, "ps": ps, "slope_ratio": -slope / (RHO0 * G),
            "offset": offset, "mean_abs_error": mean_abs, "profile": profile, "ke": ke, "peak": peak,
            "ke_end": ke[-1][1], "rho_rel_rms": rho_rel_rms, "rho_rel_rms_end": rho_rel_rms[-1]}


def still(build, rung, sizes, seconds, tmp, spacing_ratio=1.3):
    """still_profile of one run per h (runner.RunFailed if one fails)."""
    runs = {}
    for h in sizes:
        dt = step_for(h)
        steps_per_frame = max(1, round(0.01 / dt))
        frames = int(seconds / (steps_per_frame * dt)) + 1
        obs, final = os.path.join(tmp, f"still-{h}.csv"), os.path.join(tmp, f"still-final-{h}.csv")
        log(f"still h = {h}: {rung}, dt = {dt:g}, {frames} frames")
        runner.simulate(build, rung, ["--scene", "still", "-s", repr(h), "-t", repr(dt), "-f", str(steps_per_frame),
                                      "-F", str(frames), "--observables", obs, "--final-state", final]
                        + ratio_args(spacing_ratio))
        runs[h] = still_profile(h, csvfiles.read(obs), csvfiles.read(final), spacing_ratio)
        r = runs[h]
        log(f"still h = {h}: slope {r['slope_ratio']:.2f} rho0 g, mean |error| {r['mean_abs_error']:.2f} rho0 g H, "
            f"KE peak {r['peak'][1]:.3g} at t = {r['peak'][0]:.2f}, end {r['ke_end']:.3g}")
    return runs


def write_csv(path, rows, extra=()):
    """rows with the columns `extra` (name, value pairs: the rung and the provenance) added to every one."""
    csvfiles.write(path, [{**r, **dict(extra)} for r in rows])


def write_series(results, mm_runs, still_runs, rung, stamp):
    """What plots/validation.py draws: the ensemble front per h, and per still run its kinetic energy over
    time and every particle's height and pressure at the end."""
    extra = (("rung", rung), ("provenance", stamp))
    write_csv(os.path.join(results, "validation_dam_mm_front.csv"),
              [{"h": h, "T": round(t, 5), "Z_mean": round(z, 5), "Z_min": round(lo_, 5), "Z_max": round(hi_, 5)}
               for h, (T, Z, lo, hi) in mm_runs.items() for t, z, lo_, hi_ in zip(T, Z, lo, hi)], extra)
    write_csv(os.path.join(results, "validation_still_series.csv"),
              [{"h": h, "n": r["n"], "depth": round(r["depth"], 6), "t": t, "kinetic_energy": e, "rho_rel_rms": rms}
               for h, r in still_runs.items() for (t, e), rms in zip(r["ke"], r["rho_rel_rms"])], extra)
    # every particle as the simulator wrote it: --from-csv fits them again (still_profile) to the same figures
    write_csv(os.path.join(results, "validation_still_particles.csv"),
              [{"h": h, "y": y, "p": p} for h, r in still_runs.items() for y, p in zip(r["ys"], r["ps"])], extra)


def readme_table(mm_rows, still_runs, rung, stamp):
    lines = ["| dam-mm: h | points (T in 0.8-2.6) | ensemble | largest \\|Z/Z_exp - 1\\| of the mean, vs Martin & Moyce "
             "| vs Koshizuka & Oka | worst single member |", "|---|---|---|---|---|---|"]
    for h in sorted({r["h"] for r in mm_rows}, reverse=True):
        mine = [r for r in mm_rows if r["h"] == h]
        worst = {name: max(abs(r["relative_error"]) for r in mine if r["experiment"] == name)
                 for name in ("Martin & Moyce", "Koshizuka & Oka")}
        lines.append(f"| {h} | {len(mine)} | {mine[0]['members']} runs | {worst['Martin & Moyce']:.1%} | "
                     f"{worst['Koshizuka & Oka']:.1%} | {max(r['worst_member_abs_error'] for r in mine):.1%} |")
    lines += ["", "| still: h | n | KE peak (t) | KE at end | pressure slope / (rho0 g) | offset (Pa) | "
              "mean \\|p - rho0 g (H - y)\\| / (rho0 g H) | density rel. RMS |", "|---|---|---|---|---|---|---|---|"]
    for h, r in sorted(still_runs.items(), reverse=True):
        lines.append(f"| {h} | {r['n']} | {r['peak'][1]:.3g} J ({r['peak'][0]:.2f} s) | {r['ke_end']:.3g} J | "
                     f"{r['slope_ratio']:.2f} | {r['offset']:.0f} | {r['mean_abs_error']:.2f} | "
                     f"{r['rho_rel_rms_end']:.2%} |")
    lines += ["", f"Measured by `make validation` (study.validation) with sph-{rung}, {stamp}."]
    return "\n".join(lines)


def write_table(pages, mm_rows, still_runs, rung, stamp):
    splice_or_print(pages, "validation", readme_table(mm_rows, still_runs, rung, stamp),
                    "Validation against experiment and hydrostatics (make validation)", "study.validation")


def retable(args):
    """--from-csv: the table of a recorded run, running nothing: the dam-mm rows as the run wrote them, and each still
    run's end state again by still_profile from its recorded series and particles (a CSV written before they were
    kept whole has y to 1e-5 m and p to 0.1 Pa: a fitted figure can move in its last printed digit). The spacing
    ratio is --spacing-ratio's, checked against the depth the series records. A series written before its
    rho_rel_rms column gives the end's from the particles' pressure: p = K (rho - rho0), so rho / rho0 - 1 =
    p / (K rho0)."""
    folder = os.path.dirname(args.from_csv)
    mm_rows, series, particles = csvfiles.recorded("validation", args.from_csv,
                                                   os.path.join(folder, "validation_still_series.csv"),
                                                   os.path.join(folder, "validation_still_particles.csv"))
    for r in mm_rows:
        for key in ("h", "relative_error", "worst_member_abs_error"):
            r[key] = float(r[key])
    recorded_rms = "rho_rel_rms" in series[0]
    if not recorded_rms:
        log(f"{os.path.join(folder, 'validation_still_series.csv')} has no rho_rel_rms column; the density's relative "
            "RMS at the end is the particles' pressure over K rho0")
    still_runs = {}
    for h in dict.fromkeys(r["h"] for r in series):
        run_series = [r for r in series if r["h"] == h]
        run_particles = [r for r in particles if r["h"] == h]
        if not recorded_rms:
            rms = math.sqrt(sum((float(p["p"]) / (K * RHO0)) ** 2 for p in run_particles) / len(run_particles))
            run_series = [{**r, "rho_rel_rms": rms} for r in run_series]
        run = still_profile(float(h), run_series, run_particles, args.spacing_ratio)
        if round(run["depth"], 6) != float(run_series[0]["depth"]):
            sys.exit(f"validation: error: at --spacing-ratio {args.spacing_ratio:g} the still water at h = {h} is "
                     f"{run['depth']:.6f} deep, the series says {run_series[0]['depth']}: give the run's "
                     "--spacing-ratio")
        still_runs[float(h)] = run
    rung, stamp = mm_rows[0]["rung"], mm_rows[0]["provenance"]
    write_table(args.readme, mm_rows, still_runs, rung, stamp)


def main():
    ap = cli.parser(__doc__)
    ap.add_argument("build")
    ap.add_argument("--rung", default="parbin")
    ap.add_argument("--mm-sizes", default="0.02,0.01,0.005")
    ap.add_argument("--still-sizes", default="0.02,0.01")
    ap.add_argument("--still-seconds", type=float, default=2.0)
    ap.add_argument("--members", type=int, default=4, help="dam-mm ensemble size (1 = the unperturbed run only)")
    ap.add_argument("--spacing-ratio", type=float, default=1.3, help="h over the initial lattice spacing")
    ap.add_argument("--results", default="build/results")
    ap.add_argument("--from-csv", metavar="CSV", help="write the table again from an earlier run's "
                                                      "validation_dam_mm.csv (and the still CSVs beside it), running "
                                                      "nothing")
    add_pages_argument(ap)
    args = ap.parse_args()
    if args.from_csv:
        return retable(args)
    try:
        mm_sizes = [float(s) for s in args.mm_sizes.split(",")]
        still_sizes = [float(s) for s in args.still_sizes.split(",")]
    except ValueError as e:
        sys.exit(f"validation: error: sizes are comma-separated numbers ({e})")
    if runner.missing(args.build, [f"sph-{args.rung}"]):
        sys.exit(f"validation: error: {args.build}/bin/sph-{args.rung} not found (build first, or see --list)")
    stamp = provenance.stamp()
    with tempfile.TemporaryDirectory(prefix="sph-validation-") as tmp:
        try:
            mm_runs, mm_rows = dam_mm(args.build, args.rung, mm_sizes, max(1, args.members), tmp, args.spacing_ratio)
            still_runs = still(args.build, args.rung, still_sizes, args.still_seconds, tmp, args.spacing_ratio)
        except runner.RunFailed as e:
            sys.exit(f"validation: error: {e}")
    os.makedirs(args.results, exist_ok=True)
    extra = (("rung", args.rung), ("provenance", stamp))
    write_csv(os.path.join(args.results, "validation_dam_mm.csv"), mm_rows, extra)
    write_csv(os.path.join(args.results, "validation_still.csv"),
              [{**b, "slope_over_rho0_g": round(r["slope_ratio"], 3), "mean_abs_error": round(r["mean_abs_error"], 3)}
               for r in still_runs.values() for b in r["profile"]], extra)
    write_series(args.results, mm_runs, still_runs, args.rung, stamp)
    log(f"wrote the validation CSVs in {args.results}")
    if args.readme:
        write_table(args.readme, mm_rows, still_runs, args.rung, stamp)


if __name__ == "__main__":
    main()
