"""One look for every figure: each rung has ONE colour and marker, the same in every figure.

The rung's place in the registry (results/registry.tsv, written by `make sweep` from `sph-naive --list`)
fixes both: colour from tab10, darker for the second ten rungs and lighter for the third, marker from
MARKERS, so no two rungs share colour and marker. Serial rungs are drawn with solid lines, parallel ones
dashed; rungs after the report (their registry section is not one of the report's) have hollow markers.
Import it after requires.modules("numpy", "matplotlib") (requires also puts the study package on the path).
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.colors as mcolors  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from study import registry  # noqa: E402  (the one reader of the registry TSV)

MARKERS = ["o", "s", "^", "D", "v", "P", "X", "<", ">", "h", "p"]
DPI = 110
plt.rcParams.update({"axes.grid": True, "grid.alpha": 0.3, "legend.fontsize": 7.5, "axes.titlesize": 10,
                     "figure.dpi": DPI})


def arguments(doc, source, output, extra=None):
    """The command line of a figure script that draws one figure from one results file: SOURCE [--registry TSV]
    -o OUTPUT (default `output`); extra(parser), when given, adds the script's own options."""
    import argparse
    ap = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument(source)
    if extra:
        extra(ap)
    ap.add_argument("--registry", help="the rung registry TSV (default: registry.tsv in the results folder)")
    ap.add_argument("-o", "--output", default=output, help=f"the figure (default {output})")
    return ap.parse_args()


def fail(msg):
    """One line on stderr and exit 2: what a figure script says when its input is missing or unusable."""
    print(msg, file=sys.stderr)
    sys.exit(2)


def read_csv(path, required=()):
    """The rows of a results CSV as dicts; exits with one line if it is missing, empty or lacks a column."""
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        fail(f"{path}: cannot read it ({e.strerror}); run the make target that writes it, or pass FROM=")
    if not rows:
        fail(f"{path}: no rows")
    lacking = [c for c in required if c not in rows[0]]
    if lacking:
        fail(f"{path}: no column(s) {', '.join(lacking)}; it was written by an older script, rerun its make target")
    return rows


def number(value, default=float("nan")):
    try:
        return float(value)
    except (TypeError, ValueError):
        return default


def _shade(colour, group):
    rgb = mcolors.to_rgb(colour)
    if group == 1:
        return tuple(0.6 * c for c in rgb)
    if group >= 2:
        return tuple(c + 0.45 * (1 - c) for c in rgb)
    return rgb


class Rungs:
    """The rungs' order, kinds and looks. registry: a TSV path (None: registry.tsv beside `near`, if there);
    seen: the idents a figure has, in the order met, for rungs the registry lacks."""

    def __init__(self, registry_path=None, near=None, seen=()):
        if registry_path is None and near:
            guess = os.path.join(os.path.dirname(os.path.abspath(near)), "registry.tsv")
            registry_path = guess if os.path.exists(guess) else None
        self.rows = registry.read(registry_path, physics=None) if registry_path else []
        self.info = {r["ident"]: r for r in self.rows}
        self.order = {r["ident"]: i for i, r in enumerate(self.rows)}
        for ident in seen:
            self.order.setdefault(ident, len(self.order))

    def sort(self, idents):
        return sorted(set(idents), key=lambda r: self.order.get(r, len(self.order)))

    def parallel(self, ident, default=False):
        return self.info[ident]["kind"] == "parallel" if ident in self.info else default

    def after_report(self, ident):
        return ident in self.info and not self.info[ident]["in_report"]

    def name(self, ident):
        return self.info[ident]["name"] if ident in self.info else ident

    def colour(self, ident):
        i = self.order.setdefault(ident, len(self.order))
        return _shade(plt.get_cmap("tab10")(i % 10), i // 10)

    def marker(self, ident):
        return MARKERS[self.order.setdefault(ident, len(self.order)) % len(MARKERS)]

    def kw(self, ident, parallel=None, label=None):
        """Keyword arguments for ax.plot: colour, marker, solid (serial) or dashed (parallel), hollow after the
        report. parallel: override the registry's kind (None: the registry's)."""
        par = self.parallel(ident) if parallel is None else parallel
        colour = self.colour(ident)
        return {"color": colour, "marker": self.marker(ident), "linestyle": "--" if par else "-", "ms": 5.5,
                "mfc": "white" if self.after_report(ident) else colour, "mew": 1.3,
                "label": self.name(ident) if label is None else label}

    def plot(self, ax, ident, xs, ys, parallel=None, label=None, **extra):
        return ax.plot(xs, ys, **{**self.kw(ident, parallel, label), **extra})

    def key(self, idents, lines=("serial", "parallel")):
        """Legend entries that explain the line styles and hollow markers, for those the figure uses;
        lines: what solid and dashed mean (None: no such entries)."""
        handles = []
        if lines and any(self.parallel(r) for r in idents):
            handles += [Line2D([], [], color="0.3", ls="-", label=f"solid: {lines[0]}"),
                        Line2D([], [], color="0.3", ls="--", label=f"dashed: {lines[1]}")]
        if any(self.after_report(r) for r in idents):
            handles.append(Line2D([], [], color="0.3", ls="", marker="o", mfc="white", mew=1.3,
                                  label="hollow: after the report"))
        return handles


def legend(ax, rungs, idents, extra=(), lines=("serial", "parallel"), **kw):
    """The axes' own lines, then the style key (and any extra handles)."""
    handles, _ = ax.get_legend_handles_labels()
    return ax.legend(handles=handles + list(extra) + rungs.key(idents, lines), **{"fontsize": 7.5, **kw})


def outside(kw=None):
    """Legend placement to the right of the axes (the figure is saved with bbox_inches tight)."""
    return {"loc": "upper left", "bbox_to_anchor": (1.01, 1.0), "borderaxespad": 0.0, **(kw or {})}


def save(fig, path, tight=True):
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    if tight:
        fig.tight_layout()
    fig.savefig(path, dpi=DPI, bbox_inches="tight")
    plt.close(fig)
    print(f"wrote {path}")


def logxy(ax, xlabel="particles n", ylabel=None):
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    if ylabel:
        ax.set_ylabel(ylabel)
    ax.grid(True, which="both", alpha=0.3)
