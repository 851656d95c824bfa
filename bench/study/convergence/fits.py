"""The observed order of an error: least-squares fits of log(error) against log(h) (or log(dt)), with and
without an error of the reference's own, their residuals, percentiles of bootstrap replicates, and the verdict a
table prints."""
import math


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
