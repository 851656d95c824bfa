"""How the convergence tables write a value: an error as a percentage, a rung, an order with its sigma, a
measure's short name."""
import math

from study.convergence.measures import LABEL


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


def short(key):
    return LABEL[key].replace("dam-mm ", "").replace(" vs the reference", "")

