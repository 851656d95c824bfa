"""Both physics models on hydrostatics, the dam-break front and Buchner's wall pressure: `make validation-wcsph`.

    python3 -m study.wcsph BUILD [--levels 20,40,80] [--members 3] [--results build/results] [--readme PAGE ...]

Resolution is counted the same way for both models, in particles per water height N = H / dp (dp the particle
spacing: the starter's h / 1.3, wcsph's h / 1.5), so the two stand side by side at the same particle count.
Every run passes its -t: the starter at c0 dt / h = 0.15 with c0 = sqrt(k), wcsph at 0.2 with c0 = 20 sqrt(g H).

- still (water H = 0.4 deep at rest, N = levels): after 1 s of settling, averaged over t = 1-1.5 s (every 0.01 s):
  every particle's pressure against rho0 g (H - y) (the fitted slope over rho0 g, the mean |p - rho0 g (H - y)| /
  (rho0 g H)), the wall sensor at 0.267 H against its hydrostatic value, the volume (sum m / rho) and mean height
  against their start, the kinetic energy (and its peak); the particles at 1.5 s for the figure.
- dam-mm (a 0.25 x 0.5 column, N = 2 x levels, an ensemble of --members runs perturbed by 1e-6 dp): the front
  Z = x / a against T = t sqrt(2 g / a), read as the leading particle and as a level gauge 2.5 cm above the floor;
  the ensemble mean's largest distance outside the band between Martin & Moyce and Koshizuka & Oka, and its worst
  error against each.
- buchner (Buchner's 2002 tank scaled to the box, N = levels): the sensors P1 (0.267 H) and P2 (0.973 H) on the
  right wall against t sqrt(g / H), one run per level and --members at the middle level for the band; the impact
  time (P1 first above 0.1 rho g H), the first peak (t* 2-3.5) and the plateau (t* 3-5) against the experiment's.
- convergence: the observed order per model of the still-water error (against the exact profile) and, by
  successive differences, of the front (T 0.8-2.6) and of P1 (t* 2-6).
- energy (blob with wcsph, alpha = delta = 0): total energy (kinetic + Tait elastic) drift to t = 0.4 s at three
  time steps, halving.
- stability (wcsph): the largest c0 dt / h on a 0.1 grid from 0.2 at which --members seeds (perturbed by 0.01 dp)
  all run still, dam-mm and buchner for 1 s and the blob for 0.3 s at the first level.

Writes into --results: wcsph_still.csv, wcsph_still_particles.csv, wcsph_front.csv (the ensemble fronts),
wcsph_front_summary.csv, wcsph_buchner.csv (the sensors' series), wcsph_buchner_summary.csv,
wcsph_convergence.csv, wcsph_energy.csv, wcsph_stability.csv; and the tables (markers wcsph-still, wcsph-front,
wcsph-buchner, wcsph-convergence, wcsph-energy, wcsph-stability) into the --readme pages. plots/wcsph.py draws the figures from these files.
"""
import math
import os
import sys
import tempfile

from study import cli, csvfiles, provenance, runner
from study.experiments import KOSHIZUKA_OKA, MARTIN_MOYCE, buchner_points
from study.pages import add_pages_argument, splice

G, RHO0, K = 9.8, 1000.0, 1e3
STILL_DEPTH, MM_WIDTH, MM_HEIGHT = 0.4, 0.25, 0.5
BUCHNER_DEPTH = 1 / 5.366
MODELS = {  # the rung each model runs on (both parallel), its h over dp, its Courant number and sound speed
    "starter": {"rung": "parbin", "ratio": 1.3, "courant": 0.15},
    "wcsph": {"rung": "wcsph", "ratio": 1.5, "courant": 0.2},
    # still water only: the same model with more neighbours per kernel (R = 2, about 44), to show what sets its floor
    "wcsph-R2": {"rung": "wcsph", "ratio": 2.0, "courant": 0.2},
}
COMPARED = ("starter", "wcsph")  # the models of the front, the wall pressure and the work-precision figure
log = cli.logger("wcsph")


def sound_speed(model, depth):
    return math.sqrt(K) if model == "starter" else 20 * math.sqrt(G * depth)  # wcsph and wcsph-R2


def run(build, model, scene, depth, dp, seconds, frame_dt, tmp, extra=(), final=False):
    """One run of `scene` at spacing dp to `seconds`; its observables rows (floats), final state rows (if asked),
    and --json summary."""
    m = MODELS[model]
    h = m["ratio"] * dp
    dt = m["courant"] * h / sound_speed(model, depth)
    every = max(1, round(frame_dt / dt))
    frames = int(seconds / (every * dt)) + 1
    tag = f"{model}-{scene}-{dp:.6g}-{len(os.listdir(tmp))}"
    obs, state = os.path.join(tmp, tag + ".csv"), os.path.join(tmp, tag + "-final.csv")
    args = ["--scene", scene, "-s", repr(h), "-t", repr(dt), "-f", str(every), "-F", str(frames), "--observables",
            obs, "--json"] + (["--spacing-ratio", repr(m["ratio"])] if m["rung"] == "wcsph" else []) + list(extra)
    if final:
        args += ["--final-state", state]
    summary = runner.summary(runner.simulate(build, m["rung"], args))
    rows = [{k: float(v) for k, v in r.items()} for r in csvfiles.read(obs)]
    return rows, (csvfiles.read(state) if final else None), summary


def least_squares(xs, ys):
    n = len(xs)
    sx, sy = sum(xs), sum(ys)
    sxx, sxy = sum(x * x for x in xs), sum(x * y for x, y in zip(xs, ys))
    slope = (n * sxy - sx * sy) / (n * sxx - sx * sx)
    return slope, (sy - slope * sx) / n


def order_from(levels, errors):
    """The observed order: minus the slope of log(error) against log(N)."""
    pairs = [(math.log(n), math.log(e)) for n, e in zip(levels, errors) if e > 0]
    return -least_squares(*zip(*pairs))[0] if len(pairs) >= 2 else float("nan")


# ---- still water ------------------------------------------------------------------------------------------------

def still(build, levels, tmp):
    rows, particles = [], []
    for N in levels:
        dp = STILL_DEPTH / N
        for model in MODELS:
            log(f"still N = {N}: {model}")
            obs, final, summary = run(build, model, "still", STILL_DEPTH, dp, 1.5, 0.01, tmp, final=True)
            ys = [float(p["y"]) for p in final]
            ps = [float(p["p"]) for p in final]
            window = [r for r in obs if r["t"] >= 1.0]

            def mean(column):
                return sum(r[column] for r in window) / len(window)
            sensor = mean("sensor_p1") / (RHO0 * G * STILL_DEPTH * (1 - 0.267))
            ke = [r["kinetic_energy"] for r in obs]
            rows.append({"model": model, "N": N, "dp": round(dp, 6), "n": len(final),
                         "slope_over_rho0_g": round(mean("pressure_slope"), 4),
                         "mean_abs_error": round(mean("hydrostatic_error"), 5),
                         "sensor_p1_over_hydrostatic": round(sensor, 4),
                         "volume_change": round(mean("volume") / obs[0]["volume"] - 1, 5),
                         "height_change": round(mean("y_mean") / obs[0]["y_mean"] - 1, 5),
                         "ke_peak": f"{max(ke):.3g}", "ke_peak_t": round(obs[ke.index(max(ke))]["t"], 3),
                         "ke_end": f"{mean('kinetic_energy'):.3g}",
                         "reflections": summary.get("counters", {}).get("wall_reflections_total", ""),
                         "wall_s": round(summary["wall_s"], 2), "particle_steps": summary["n"] * summary["steps"]})
            if N == levels[len(levels) // 2]:
                particles += [{"model": model, "N": N, "y": round(y, 5), "p": round(p, 1)} for y, p in zip(ys, ps)]
            r = rows[-1]
            log(f"  slope {r['slope_over_rho0_g']} rho0 g, mean |error| {r['mean_abs_error']:.2%} rho0 g H, "
                f"volume {r['volume_change']:+.2%}, height {r['height_change']:+.2%}, KE end {r['ke_end']} J")
    return rows, particles


# ---- the dam-break front ----------------------------------------------------------------------------------------

def interpolate(ts, zs, t):
    for k in range(1, len(ts)):
        if ts[k] >= t >= ts[k - 1]:
            w = (t - ts[k - 1]) / (ts[k] - ts[k - 1]) if ts[k] > ts[k - 1] else 0
            return (1 - w) * zs[k - 1] + w * zs[k]
    return float("nan")


def band_distance(T, Z):
    """The largest distance of Z(T) outside the band between the two experiments, relative to the band's edge, at
    every tabulated time where both have data (0.832 <= T <= 3.096)."""
    mm_t, mm_z = zip(*MARTIN_MOYCE)
    ko_t, ko_z = zip(*KOSHIZUKA_OKA)
    times = sorted(t for t in set(mm_t) | set(ko_t) if max(mm_t[0], ko_t[0]) <= t <= min(mm_t[-1], ko_t[-1]))
    worst = 0.0
    for t in times:
        a, b = interpolate(mm_t, mm_z, t), interpolate(ko_t, ko_z, t)
        lo, hi = min(a, b), max(a, b)
        z = interpolate(T, Z, t)
        worst = max(worst, (z - hi) / hi if z > hi else (lo - z) / lo if z < lo else 0.0)
    return worst


def worst_error(T, Z, table):
    return max(abs(interpolate(T, Z, t) / z - 1) for t, z in table if 0.8 <= t <= min(T[-1], 3.1))


def ensemble(build, model, scene, depth, dp, seconds, frame_dt, tmp, members, label, columns):
    """`members` runs of one case (the first unperturbed, the others perturbed by 1e-6 dp with seeds 1, 2, ...): the
    frame times, per observables column one series per member, and the mean wall seconds of a run."""
    series, cost = {c: [] for c in columns}, 0.0
    for seed in range(members):
        log(f"{label}: {model}, member {seed + 1} of {members}")
        perturb = ["--perturb", "1e-6", "--seed", str(seed)] if seed else []
        obs, _, summary = run(build, model, scene, depth, dp, seconds, frame_dt, tmp, perturb)
        for c in columns:
            series[c].append([r[c] for r in obs])
        times = [r["t"] for r in obs]
        cost += summary["wall_s"]
    return times, series, cost / members


def mean_of(series):
    """The member-by-member mean of equally long series."""
    return [sum(v) / len(series) for v in zip(*series)]


def front(build, levels, members, tmp):
    series, summary_rows = [], []
    scale = math.sqrt(2 * G / MM_WIDTH)
    for N in levels:
        dp = MM_HEIGHT / N
        for model in COMPARED:
            times, runs, cost = ensemble(build, model, "dam-mm", MM_HEIGHT, dp, 3.2 / scale, 0.002, tmp, members,
                                         f"dam-mm N = {N}", ("x_max", "x_gauge"))
            T = [t * scale for t in times]
            fronts = [[x / MM_WIDTH for x in run_] for run_ in runs["x_max"]]
            gauges = [[x / MM_WIDTH for x in run_] for run_ in runs["x_gauge"]]
            Z, Zg = mean_of(fronts), mean_of(gauges)
            series += [{"model": model, "N": N, "T": round(t, 4), "Z_mean": round(z, 4), "Z_min": round(min(zs), 4),
                        "Z_max": round(max(zs), 4), "Z_gauge_mean": round(zg, 4)}
                       for t, z, zs, zg in zip(T, Z, zip(*fronts), Zg)]
            summary_rows.append({"model": model, "N": N, "dp": round(dp, 6), "members": members,
                                 "band_distance": round(band_distance(T, Z), 4),
                                 "band_distance_gauge": round(band_distance(T, Zg), 4),
                                 "error_martin_moyce": round(worst_error(T, Z, MARTIN_MOYCE), 4),
                                 "error_koshizuka_oka": round(worst_error(T, Z, KOSHIZUKA_OKA), 4),
                                 "gauge_error_martin_moyce": round(worst_error(T, Zg, MARTIN_MOYCE), 4),
                                 "gauge_error_koshizuka_oka": round(worst_error(T, Zg, KOSHIZUKA_OKA), 4),
                                 "wall_s": round(cost, 2)})
            log(f"  outside the band by {summary_rows[-1]['band_distance']:.1%} (gauge "
                f"{summary_rows[-1]['band_distance_gauge']:.1%})")
    return series, summary_rows


# ---- Buchner's wall pressure ------------------------------------------------------------------------------------

def pressure_numbers(ts, p1):
    """Impact time (P1 first above 0.1), first peak (largest P1 for t* in 2-3.5) and its time, plateau (mean P1 over
    t* 3-5), from a series."""
    impact = next((t for t, p in zip(ts, p1) if p > 0.1), float("nan"))
    early = [(p, t) for t, p in zip(ts, p1) if 2 <= t <= 3.5]
    peak, peak_t = max(early) if early else (float("nan"), float("nan"))
    plateau = [p for t, p in zip(ts, p1) if 3 <= t <= 5]
    return {"impact_t": round(impact, 3), "peak": round(peak, 3), "peak_t": round(peak_t, 3),
            "plateau": round(sum(plateau) / len(plateau), 3) if plateau else float("nan")}


def buchner(build, levels, members, tmp):
    series, summary_rows = [], []
    scale = math.sqrt(G / BUCHNER_DEPTH)
    unit = RHO0 * G * BUCHNER_DEPTH
    middle = levels[len(levels) // 2]
    for N in levels:
        dp = BUCHNER_DEPTH / N
        for model in COMPARED:
            runs = members if N == middle else 1
            times, sensors, cost = ensemble(build, model, "buchner", BUCHNER_DEPTH, dp, 7.0 / scale, 0.02 / scale,
                                            tmp, runs, f"buchner N = {N}", ("sensor_p1", "sensor_p2"))
            ts = [t * scale for t in times]
            p1s = [[p / unit for p in run_] for run_ in sensors["sensor_p1"]]
            p2s = [[p / unit for p in run_] for run_ in sensors["sensor_p2"]]
            P1, P2 = mean_of(p1s), mean_of(p2s)
            series += [{"model": model, "N": N, "members": runs, "t_star": round(t, 4), "P1": round(a, 4),
                        "P1_min": round(min(a_), 4), "P1_max": round(max(a_), 4), "P2": round(b, 4),
                        "P2_min": round(min(b_), 4), "P2_max": round(max(b_), 4)}
                       for t, a, a_, b, b_ in zip(ts, P1, zip(*p1s), P2, zip(*p2s))]
            numbers = pressure_numbers(ts, P1)
            late = [p for t, p in zip(ts, P2) if 4.6 <= t <= 7]
            summary_rows.append({"model": model, "N": N, "dp": round(dp, 6), "members": runs, **numbers,
                                 "P2_mean_4.6_7": round(sum(late) / len(late), 3) if late else float("nan"),
                                 "wall_s": round(cost, 2)})
            log(f"  impact t* {numbers['impact_t']}, peak {numbers['peak']} at {numbers['peak_t']}, plateau "
                f"{numbers['plateau']}")
    exp1, exp2 = buchner_points()
    numbers = pressure_numbers([t for t, _ in exp1], [p for _, p in exp1])
    late = [p for t, p in exp2 if 4.6 <= t <= 7]
    summary_rows.append({"model": "experiment", "N": "", "dp": "", "members": "", **numbers,
                         "P2_mean_4.6_7": round(sum(late) / len(late), 3), "wall_s": ""})
    return series, summary_rows


# ---- convergence and energy -------------------------------------------------------------------------------------

def successive(levels, curves, lo, hi):
    """Mean |f_N - f_2N| over x in [lo, hi] for each pair of successive levels (curves: N -> (xs, ys))."""
    out = []
    for a, b in zip(levels, levels[1:]):
        xa, ya = curves[a]
        xb, yb = curves[b]
        grid = [x for x in xa if lo <= x <= hi]
        diffs = [abs(interpolate(xa, ya, x) - interpolate(xb, yb, x)) for x in grid]
        diffs = [d for d in diffs if not math.isnan(d)]
        out.append(sum(diffs) / len(diffs) if diffs else float("nan"))
    return out


def convergence(levels, still_rows, front_series, mm_levels, buchner_series):
    rows = []
    for model in MODELS:
        errors = [next(r["mean_abs_error"] for r in still_rows if r["model"] == model and r["N"] == N) for N in levels]
        rows.append({"model": model, "measure": "still: mean |p - rho0 g (H - y)| / (rho0 g H)",
                     "levels": "/".join(map(str, levels)), "values": " / ".join(f"{e:.3g}" for e in errors),
                     "order": round(order_from(levels, errors), 2)})
        if model not in COMPARED:
            continue
        curves = {N: ([r["T"] for r in front_series if r["model"] == model and r["N"] == N],
                      [r["Z_mean"] for r in front_series if r["model"] == model and r["N"] == N]) for N in mm_levels}
        d = successive(mm_levels, curves, 0.8, 2.6)
        rows.append({"model": model, "measure": "front Z(T), T 0.8-2.6: successive differences",
                     "levels": "/".join(map(str, mm_levels)), "values": " / ".join(f"{e:.3g}" for e in d),
                     "order": round(math.log2(d[0] / d[1]), 2) if len(d) == 2 and d[1] > 0 else float("nan")})
        curves = {N: ([r["t_star"] for r in buchner_series if r["model"] == model and r["N"] == N],
                      [r["P1"] for r in buchner_series if r["model"] == model and r["N"] == N]) for N in levels}
        d = successive(levels, curves, 2, 6)
        rows.append({"model": model, "measure": "P1(t*), t* 2-6: successive differences",
                     "levels": "/".join(map(str, levels)), "values": " / ".join(f"{e:.3g}" for e in d),
                     "order": round(math.log2(d[0] / d[1]), 2) if len(d) == 2 and d[1] > 0 else float("nan")})
    return rows


def energy(build, tmp):
    rows = []
    dp = 0.01
    for courant in (0.2, 0.1, 0.05):
        h = 1.5 * dp
        dt = courant * h / 5.0  # the blob's c0: 20 x its largest initial speed, 0.25 m/s
        every = max(1, round(0.01 / dt))
        frames = int(0.4 / (every * dt)) + 1
        obs = os.path.join(tmp, f"blob-{courant}.csv")
        log(f"energy: blob, c0 dt / h = {courant}")
        runner.simulate(build, "wcsph", ["--scene", "blob", "-s", repr(h), "-t", repr(dt), "-f", str(every), "-F",
                                         str(frames), "--alpha", "0", "--delta", "0", "--observables", obs])
        data = [{k: float(v) for k, v in r.items()} for r in csvfiles.read(obs)]
        e = [r["kinetic_energy"] + r["elastic_energy"] for r in data]
        drift = max(abs(x - e[0]) for x in e) / e[0]
        rows.append({"courant": courant, "dt": f"{dt:.4g}", "steps": (frames - 1) * every + 1,
                     "energy_start": f"{e[0]:.6g}", "max_relative_drift": f"{drift:.3g}"})
    for a, b in zip(rows, rows[1:]):
        b["order"] = round(math.log2(float(a["max_relative_drift"]) / float(b["max_relative_drift"])), 2)
    rows[0]["order"] = ""
    return rows


STABILITY_SCENES = {"still": (STILL_DEPTH, 1.0), "dam-mm": (MM_HEIGHT, 1.0), "buchner": (BUCHNER_DEPTH, 1.0),
                    "blob": (None, 0.3)}  # scene: (water height, or None for the blob's c0; seconds simulated)
STABILITY_GRID = [0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]


def stability(build, level, seeds):
    """wcsph's largest stable c0 dt / h per scene at N = level: every seed (perturbed by 0.01 dp) must run its
    seconds without a failed state check; the grid stops at the first value where a seed fails."""
    import subprocess
    rows = []
    for scene, (depth, seconds) in STABILITY_SCENES.items():
        dp = (depth if depth else 0.5) / level
        h = 1.5 * dp
        c0 = 5.0 if depth is None else 20 * math.sqrt(G * depth)
        largest, failure = 0.0, ""
        for courant in STABILITY_GRID:
            dt = courant * h / c0
            steps = max(2, math.ceil(seconds / dt))
            failed = []
            for seed in range(seeds):
                cmd = [runner.exe(build, "sph-wcsph"), "--scene", scene, "-s", repr(h), "-t", repr(dt), "-F", "2", "-f",
                       str(steps - 1), "--no-output", "--perturb", "0.01", "--seed", str(seed + 1)]
                r = subprocess.run(cmd, capture_output=True, text=True)
                if r.returncode not in (0, 3):
                    raise runner.RunFailed(" ".join(cmd), r.stderr.strip())
                if r.returncode == 3:
                    failed.append((seed + 1, (r.stderr.splitlines() or [""])[0][:200]))
            log(f"stability: {scene} c0 dt / h = {courant}: {seeds - len(failed)} of {seeds} seeds stable")
            if failed:
                failure = f"seed {failed[0][0]}: {failed[0][1].removeprefix('sph-wcsph: ')}"
                break
            largest = courant
        rows.append({"scene": scene, "N": level if depth else "", "dp": round(dp, 6), "seeds": seeds,
                     "seconds": seconds, "largest_stable_courant": largest, "first_failure": failure})
    return rows


# ---- the page's tables ------------------------------------------------------------------------------------------

def pct(x):
    return f"{float(x):.2%}"


CSV_NAMES = ("wcsph_still", "wcsph_front_summary", "wcsph_buchner_summary", "wcsph_convergence", "wcsph_energy",
             "wcsph_stability")


def tables_from(results):
    """The page's tables from the CSVs in `results` (what the study writes; the pages' check rebuilds them so)."""
    rows = [csvfiles.read(os.path.join(results, name + ".csv")) for name in CSV_NAMES]
    return tables(*rows, rows[0][0]["provenance"])


def tables(still_rows, front_rows, buchner_rows, convergence_rows, energy_rows, stability_rows, stamp):
    out = {}
    lines = ["| model | N = H/dp | n | pressure slope / (rho0 g) | mean \\|p - rho0 g (H-y)\\| / (rho0 g H) | "
             "sensor at 0.267 H / hydrostatic | volume | mean height | KE peak (t) | KE, last 0.5 s | reflections |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in still_rows:
        lines.append(f"| {r['model']} | {r['N']} | {r['n']} | {float(r['slope_over_rho0_g']):.3f} | "
                     f"{pct(r['mean_abs_error'])} | {float(r['sensor_p1_over_hydrostatic']):.3f} | "
                     f"{float(r['volume_change']):+.2%} | "
                     f"{float(r['height_change']):+.2%} | {r['ke_peak']} J ({r['ke_peak_t']} s) | {r['ke_end']} J | "
                     f"{r['reflections'] if r['reflections'] != '' else '(no wall particles)'} |")
    out["wcsph-still"] = lines
    lines = ["| model | N = 2a/dp | members | outside the band (leading particle) | (level gauge) | worst vs Martin & "
             "Moyce | vs Koshizuka & Oka | gauge vs M&M | gauge vs K&O | seconds per run |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in front_rows:
        lines.append(f"| {r['model']} | {r['N']} | {r['members']} | {pct(r['band_distance'])} | "
                     f"{pct(r['band_distance_gauge'])} | {pct(r['error_martin_moyce'])} | "
                     f"{pct(r['error_koshizuka_oka'])} | {pct(r['gauge_error_martin_moyce'])} | "
                     f"{pct(r['gauge_error_koshizuka_oka'])} | {r['wall_s']} |")
    out["wcsph-front"] = lines
    lines = ["| model | N = H/dp | runs | impact t* (P1 > 0.1) | first peak P1 (t*) | plateau P1, t* 3-5 | "
             "P2 mean, t* 4.6-7 | seconds per run |", "|---|---|---|---|---|---|---|---|"]
    for r in buchner_rows:
        lines.append(f"| {r['model']} | {r['N']} | {r['members']} | {r['impact_t']} | {r['peak']} ({r['peak_t']}) | "
                     f"{r['plateau']} | {r['P2_mean_4.6_7']} | {r['wall_s']} |")
    out["wcsph-buchner"] = lines
    lines = ["| model | measure | levels | values | observed order |", "|---|---|---|---|---|"]
    for r in convergence_rows:
        measure = r["measure"].replace("|", "\\|")
        lines.append(f"| {r['model']} | {measure} | {r['levels']} | {r['values']} | {r['order']} |")
    out["wcsph-convergence"] = lines
    lines = ["| c0 dt / h | dt (s) | steps | total energy at start (J) | largest relative drift | order |",
             "|---|---|---|---|---|---|"]
    for r in energy_rows:
        lines.append(f"| {r['courant']} | {r['dt']} | {r['steps']} | {r['energy_start']} | {r['max_relative_drift']} | "
                     f"{r['order']} |")
    out["wcsph-energy"] = lines
    lines = ["| scene | N = H/dp | seeds | seconds | largest stable c0 dt / h | what ended the first failing run |",
             "|---|---|---|---|---|---|"]
    for r in stability_rows:
        failure = r["first_failure"].split(": |v|")[0].replace("|", "\\|") or "none up to 1.0, the largest -t accepts"
        lines.append(f"| {r['scene']} | {r['N'] or '(dp = 0.5/' + str(round(0.5 / float(r['dp']))) + ')'} | "
                     f"{r['seeds']} | {r['seconds']} | {r['largest_stable_courant']} | {failure} |")
    out["wcsph-stability"] = lines
    return {name: "\n".join(body + ["", f"Measured by `make validation-wcsph` (study.wcsph), {stamp}."])
            for name, body in out.items()}


def main():
    ap = cli.parser(__doc__)
    ap.add_argument("build", nargs="?", help="the build folder (not with --tables)")
    ap.add_argument("--tables", metavar="RESULTS", help="only write the tables from the CSVs in RESULTS; run nothing")
    ap.add_argument("--levels", default="20,40,80", help="N = H / dp of still and buchner (dam-mm runs 2N)")
    ap.add_argument("--members", type=int, default=3, help="ensemble size (dam-mm; buchner at the middle level)")
    ap.add_argument("--results", default="build/results")
    add_pages_argument(ap)
    args = ap.parse_args()
    die = cli.failer("wcsph", 2)
    if args.tables:
        try:
            blocks = tables_from(args.tables)
        except (OSError, KeyError, IndexError, ValueError) as e:
            die(f"--tables {args.tables}: cannot read the wcsph CSVs ({e}); run make validation-wcsph first")
        for name, body in blocks.items():
            splice(args.readme or [], name, body, f"The two physics models ({name})", "study.wcsph")
        return
    if not args.build:
        die("give the build folder (or --tables RESULTS)")
    try:
        levels = [int(s) for s in args.levels.split(",")]
    except ValueError as e:
        die(f"--levels takes comma-separated integers ({e})")
    if len(levels) < 3 or levels != sorted(levels) or levels[-1] < 4 * levels[0]:
        die("--levels needs three or more increasing levels spanning 4x (an observed order from successive differences)")
    if (gone := runner.missing(args.build, ["sph-wcsph", "sph-parbin"])):
        die(f"{gone} not found (build first: make)")
    stamp = provenance.stamp()
    mm_levels = [2 * n for n in levels]
    with tempfile.TemporaryDirectory(prefix="sph-wcsph-") as tmp:
        try:
            still_rows, particles = still(args.build, levels, tmp)
            front_series, front_rows = front(args.build, mm_levels, max(1, args.members), tmp)
            buchner_series, buchner_rows = buchner(args.build, levels, max(1, args.members), tmp)
            energy_rows = energy(args.build, tmp)
            stability_rows = stability(args.build, levels[0], max(1, args.members))
        except runner.RunFailed as e:
            sys.exit(f"wcsph: error: {e}")
    convergence_rows = convergence(levels, still_rows, front_series, mm_levels, buchner_series)
    extra = {"provenance": stamp}
    for name, rows in (("wcsph_still", still_rows), ("wcsph_still_particles", particles), ("wcsph_front", front_series),
                       ("wcsph_front_summary", front_rows), ("wcsph_buchner", buchner_series),
                       ("wcsph_buchner_summary", buchner_rows), ("wcsph_convergence", convergence_rows),
                       ("wcsph_energy", energy_rows), ("wcsph_stability", stability_rows)):
        csvfiles.write(os.path.join(args.results, name + ".csv"), [{**r, **extra} for r in rows])
    log(f"wrote the wcsph CSVs in {args.results}")
    if args.readme:
        for name, body in tables_from(args.results).items():
            splice(args.readme, name, body, f"The two physics models ({name})", "study.wcsph")


if __name__ == "__main__":
    main()
