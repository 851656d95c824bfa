"""The convergence study's findings: the key claims, stated against the run's own numbers, written under the
orders table."""
import math

from study.convergence.cells import order_text, pct, short
from study.convergence.fits import fit_ref_corrected, log_residual
from study.convergence.measures import LABEL, MEASURES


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
