#!/usr/bin/env python3
"""Validation against experiment and hydrostatics: `make validation`.

    bench/validation.py BUILD [--rung parbin] [--mm-sizes 0.02,0.01,0.005] [--still-sizes 0.02,0.01]
                              [--still-seconds 2] [--readme README.md]

dam-mm (a 0.25 x 0.5 column): the front x_max / a against T = t sqrt(2 g / a), with the Martin & Moyce
(1952) and Koshizuka & Oka (1996) tables of SPEC section 9; error at each tabulated T from 0.8 to 2.6.
still (water 0.4 deep at rest): kinetic energy against time, and the pressure k (rho - rho0) of every
particle at the end against rho0 g (H - y), H = n hh^2 (the depth the particles fill at their initial
spacing). This scheme's summation density without wall particles is noisy at rest: the script reports
what it reaches (fitted slope against rho0 g, the offset, the mean absolute error over rho0 g H) and
does not tune anything.

Writes results/validation_dam_mm.csv, results/validation_still.csv, plots/validation_dam_mm.png,
plots/validation_still.png and the README table between its markers.
"""
import argparse
import csv
import datetime
import math
import os
import struct
import subprocess
import sys
import tempfile

from readme_table import splice

MARTIN_MOYCE = [(0.832, 1.217), (1.219, 1.474), (1.997, 2.292), (2.547, 2.995), (3.345, 4.134),
                (4.034, 4.944), (4.418, 5.881), (5.091, 6.980), (5.685, 7.945), (6.306, 8.966)]
KOSHIZUKA_OKA = [(0, 1.000), (0.381, 1.111), (0.769, 1.252), (1.153, 1.505), (1.537, 1.892),
                 (1.935, 2.241), (2.323, 2.615), (2.719, 3.003), (3.096, 3.624)]
A = 0.25  # column width
G = 9.8
RHO0 = 1000.0
K = 1e3
STILL_DEPTH = 0.4
TABLE_BEGIN = "<!-- validation-table:begin (bench/validation.py rewrites this table) -->"
TABLE_END = "<!-- validation-table:end -->"


def log(msg):
    print(f"validation: {msg}", file=sys.stderr, flush=True)


def simulate(build, rung, args):
    exe = os.path.join(build, "bin", f"sph-{rung}")
    r = subprocess.run([exe, "--no-output"] + args, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"validation: error: {rung} {' '.join(args)} failed: {r.stderr.strip()}")


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def interpolate(ts, zs, t):
    for k in range(1, len(ts)):
        if ts[k] >= t:
            w = (t - ts[k - 1]) / (ts[k] - ts[k - 1])
            return (1 - w) * zs[k - 1] + w * zs[k]
    return float("nan")


def dam_mm(build, rung, sizes, members, tmp):
    """The front of an ensemble per h: the unperturbed run and members - 1 runs perturbed by 1e-6 of the
    spacing. The front is one leading particle, which chaos moves: the mean is what is compared."""
    time_scale = math.sqrt(2 * G / A)
    runs, rows = {}, []
    for h in sizes:
        dt = 5e-5 * min(1.0, h / 0.01)
        steps_per_frame = max(1, round(1e-3 / dt))
        frames = int(0.45 / (steps_per_frame * dt)) + 1
        fronts = []
        for seed in range(members):
            obs = os.path.join(tmp, f"mm-{h}-{seed}.csv")
            log(f"dam-mm h = {h}: {rung}, dt = {dt:g}, {frames} frames, member {seed + 1} of {members}")
            perturb = ["--perturb", "1e-6", "--seed", str(seed)] if seed else []
            simulate(build, rung, ["--scene", "dam-mm", "-s", repr(h), "-t", repr(dt), "-f", str(steps_per_frame),
                                   "-F", str(frames), "--observables", obs] + perturb)
            data = read_csv(obs)
            T = [float(r["t"]) * time_scale for r in data]
            fronts.append([float(r["x_max"]) / A for r in data])
        mean = [sum(z) / members for z in zip(*fronts)]
        runs[h] = (T, mean, [min(z) for z in zip(*fronts)], [max(z) for z in zip(*fronts)])
        for name, table in (("Martin & Moyce", MARTIN_MOYCE), ("Koshizuka & Oka", KOSHIZUKA_OKA)):
            for t, z in table:
                if 0.8 <= t <= 2.6:
                    zs = interpolate(T, mean, t)
                    worst = max(abs(interpolate(T, f, t) / z - 1) for f in fronts)
                    rows.append({"h": h, "members": members, "experiment": name, "T": t, "Z_experiment": z,
                                 "Z_simulated_mean": round(zs, 4), "relative_error": round(zs / z - 1, 4),
                                 "worst_member_abs_error": round(worst, 4)})
    return runs, rows


def still(build, rung, sizes, seconds, tmp):
    runs = {}
    for h in sizes:
        dt = 5e-5 * min(1.0, h / 0.01)
        steps_per_frame = max(1, round(0.01 / dt))
        frames = int(seconds / (steps_per_frame * dt)) + 1
        obs, final = os.path.join(tmp, f"still-{h}.csv"), os.path.join(tmp, f"still-final-{h}.csv")
        log(f"still h = {h}: {rung}, dt = {dt:g}, {frames} frames")
        simulate(build, rung, ["--scene", "still", "-s", repr(h), "-t", repr(dt), "-f", str(steps_per_frame),
                               "-F", str(frames), "--observables", obs, "--final-state", final])
        series = read_csv(obs)
        particles = read_csv(final)
        hh = struct.unpack("f", struct.pack("f", h / 1.3))[0]  # the lattice spacing, rounded to float as in C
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
        runs[h] = {"n": len(particles), "depth": depth, "ys": ys, "ps": ps, "slope_ratio": -slope / (RHO0 * G),
                   "offset": offset, "mean_abs_error": mean_abs, "profile": profile, "ke": ke, "peak": peak,
                   "ke_end": ke[-1][1], "rho_rel_rms_end": float(series[-1]["rho_rel_rms"])}
        log(f"still h = {h}: slope {runs[h]['slope_ratio']:.2f} rho0 g, mean |error| {mean_abs:.2f} rho0 g H, "
            f"KE peak {peak[1]:.3g} at t = {peak[0]:.2f}, end {ke[-1][1]:.3g}")
    return runs


def plot(mm_runs, still_runs, out_dir):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 5))
    for h, (T, Z, lo, hi) in sorted(mm_runs.items(), reverse=True):
        line, = ax.plot(T, Z, "-", label=f"SPH, h = {h} (ensemble mean, band: min-max)")
        ax.fill_between(T, lo, hi, color=line.get_color(), alpha=0.2, lw=0)
    ax.plot(*zip(*MARTIN_MOYCE), "ks", mfc="white", label="Martin & Moyce 1952")
    ax.plot(*zip(*KOSHIZUKA_OKA), "k^", label="Koshizuka & Oka 1996")
    ax.axvspan(0.8, 2.6, color="0.92", zorder=0, label="asserted range (+-10%)")
    ax.axhline(4.0, color="0.5", ls=":", lw=1)
    ax.text(0.1, 4.05, "right wall (x = 1)", fontsize=8, color="0.4")
    ax.set_xlim(0, 4.2)
    ax.set_ylim(0.9, 4.4)
    ax.set_xlabel("T = t sqrt(2 g / a)")
    ax.set_ylabel("front Z = x_max / a")
    ax.set_title("dam-mm: surge front against experiment (a = 0.25)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "validation_dam_mm.png"), dpi=110)

    fig, (left, right) = plt.subplots(1, 2, figsize=(12, 5))
    for h, r in sorted(still_runs.items(), reverse=True):
        t, e = zip(*r["ke"][1:])  # frame 0 is at rest: KE = 0 has no logarithm
        left.semilogy(t, e, label=f"h = {h} (n = {r['n']})")
        line, = right.plot([p / 1000 for p in r["ps"]], r["ys"], ".", ms=1.5, alpha=0.35)
        mids = [(b["y_lo"] + b["y_hi"]) / 2 for b in r["profile"]]
        right.plot([b["p_mean"] / 1000 for b in r["profile"]], mids, "o-", color=line.get_color(),
                   label=f"h = {h}: layer means; slope {r['slope_ratio']:.2f} rho0 g")
    depth = max(r["depth"] for r in still_runs.values())
    right.plot([RHO0 * G * depth / 1000, 0], [0, depth], "k--", lw=2, label="rho0 g (H - y)")
    left.set_xlabel("t (s)")
    left.set_ylabel("kinetic energy (J per m of tank)")
    left.set_title("still: the settling decays")
    left.legend(fontsize=8)
    left.grid(alpha=0.3, which="both")
    right.set_xlabel("pressure k (rho - rho0) (kPa), at the end")
    right.set_ylabel("y (m)")
    right.set_title("still: pressure profile against hydrostatics")
    right.legend(fontsize=8)
    right.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "validation_still.png"), dpi=110)
    log(f"wrote {out_dir}/validation_dam_mm.png and validation_still.png")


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
    lines += ["", f"Measured by `make validation` (bench/validation.py) with sph-{rung}, {stamp}."]
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("build")
    ap.add_argument("--rung", default="parbin")
    ap.add_argument("--mm-sizes", default="0.02,0.01,0.005")
    ap.add_argument("--still-sizes", default="0.02,0.01")
    ap.add_argument("--still-seconds", type=float, default=2.0)
    ap.add_argument("--members", type=int, default=4, help="dam-mm ensemble size (1 = the unperturbed run only)")
    ap.add_argument("--results", default="results")
    ap.add_argument("--plots", default="plots")
    ap.add_argument("--readme")
    args = ap.parse_args()
    try:
        mm_sizes = [float(s) for s in args.mm_sizes.split(",")]
        still_sizes = [float(s) for s in args.still_sizes.split(",")]
    except ValueError as e:
        sys.exit(f"validation: error: sizes are comma-separated numbers ({e})")
    if not os.access(os.path.join(args.build, "bin", f"sph-{args.rung}"), os.X_OK):
        sys.exit(f"validation: error: {args.build}/bin/sph-{args.rung} not found (build first, or see --list)")
    stamp = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d")
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
    stamp = f"commit `{commit or 'unknown'}`, {stamp}"
    with tempfile.TemporaryDirectory(prefix="sph-validation-") as tmp:
        mm_runs, mm_rows = dam_mm(args.build, args.rung, mm_sizes, max(1, args.members), tmp)
        still_runs = still(args.build, args.rung, still_sizes, args.still_seconds, tmp)
    os.makedirs(args.results, exist_ok=True)
    with open(os.path.join(args.results, "validation_dam_mm.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(mm_rows[0].keys()) + ["rung", "provenance"])
        w.writeheader()
        for r in mm_rows:
            w.writerow({**r, "rung": args.rung, "provenance": stamp})
    with open(os.path.join(args.results, "validation_still.csv"), "w", newline="") as f:
        rows = [b for r in still_runs.values() for b in r["profile"]]
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()) + ["slope_over_rho0_g", "mean_abs_error", "rung",
                                                                 "provenance"])
        w.writeheader()
        for h, r in still_runs.items():
            for b in r["profile"]:
                w.writerow({**b, "slope_over_rho0_g": round(r["slope_ratio"], 3),
                            "mean_abs_error": round(r["mean_abs_error"], 3), "rung": args.rung, "provenance": stamp})
    plot(mm_runs, still_runs, args.plots)
    if args.readme:
        splice(args.readme, TABLE_BEGIN, TABLE_END, readme_table(mm_rows, still_runs, args.rung, stamp))
        log(f"rewrote the validation table in {args.readme}")


if __name__ == "__main__":
    main()
