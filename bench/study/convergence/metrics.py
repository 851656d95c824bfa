"""Errors of the convergence study's ensembles: of the ensemble mean against the reference ensemble's mean and
against experiment, each member's alone, the noise floor (the members' spread), and study_errors, which gives a
series of ensembles (along h or dt) its error rows, bootstrap ranges and fitted orders."""
import math
import random
import statistics
import zlib

from study import validation
from study.convergence.ensembles import on_grid
from study.convergence.fits import fit, fit_ref_corrected, percentile, verdict
from study.convergence.measures import DAM_SERIES, FRONT_WINDOW, TIME_SCALE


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
