#!/usr/bin/env python3
"""Draw frames of an SPHView01 file as a strip of snapshots, particles coloured by speed.

The file holds positions only (docs/physics.md, the run and the file), so speed is estimated from the frames
on either side:
|x(f+1) - x(f-1)| / (2 * frame_time), frame_time = dt * steps per frame.

The run's h, spacing ratio, dt, steps per frame and scene come from its sidecar, RUN.out.json beside RUN.out
(the simulator writes it), else the simulator's defaults (h = 0.05, R = 1.3, dt = 1e-4, 100 steps per frame,
the dam). -s, --spacing-ratio, --dt, --steps-per-frame and --dt-frame win over the sidecar, with a one-line
warning when it says otherwise; a file with no sidecar, no such flag and not the default run's n (169) is
warned about too. They give the times in the titles, the speeds and the marker size (from the lattice
spacing h / R); one line on stdout says which were used and where they came from.

    plots/view.py run.out -o dam.png                  # six frames spread over the run
    plots/view.py run.out --frames 0 50 399 -o a.png  # chosen frames
    plots/view.py old.out -s 0.02 --dt 5e-5 -o a.png  # a run without a sidecar: its -s and -t

A file that is not a whole SPHView01 file (plots/sphview.py), or a sidecar that is not one, is named in one
line and exit status 2.
"""
import argparse
import math
import os
import sys

import requires

requires.modules("numpy", "matplotlib")

import sphview  # noqa: E402


def number(kind, ok, wanted):
    """An argparse type: a finite number of `kind` for which ok(value) holds, else argparse's refusal of the flag
    (exit 2) saying `wanted`."""
    def parse(text):
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not {'a whole' if kind is int else 'a'} number ({wanted})") \
                from None
        if not (math.isfinite(value) and ok(value)):
            raise argparse.ArgumentTypeError(f"{text} is out of range ({wanted})")
        return value
    return parse


def add_run_arguments(ap):
    """The options view.py and movie.py share: the file, the run's parameters (each wins over the run's sidecar;
    named as sph-compare and sph-convert name them), a title, and whether a file that ends in a partial frame is
    refused."""
    ap.add_argument("file", help="SPHView01 file written by any sph-<rung> (its sidecar, if any: FILE.json)")
    ap.add_argument("-s", "--h", type=number(float, lambda v: 0 < v <= 1, "0 < H <= 1"), metavar="H",
                    help="the run's h, the simulator's -s (default: the sidecar's, else 0.05); sizes the markers")
    ap.add_argument("--spacing-ratio", type=number(float, lambda v: 1 <= v <= 4, "1 <= R <= 4"), metavar="R",
                    help="the run's h over its lattice spacing (default: the sidecar's, else 1.3)")
    ap.add_argument("--dt", type=number(float, lambda v: v > 0, "T > 0"), metavar="T",
                    help="the run's time step, the simulator's -t (default: the sidecar's, else 1e-4)")
    ap.add_argument("--steps-per-frame", type=number(int, lambda v: v >= 1, "N >= 1"), metavar="N",
                    help="the run's steps between frames, the simulator's -f (default: the sidecar's, else 100)")
    ap.add_argument("--dt-frame", type=number(float, lambda v: v > 0, "T > 0"), metavar="T",
                    help="simulated seconds between frames (default: dt x steps per frame); wins over both")
    ap.add_argument("--title", default=None, help="figure title (default: the file name)")
    ap.add_argument("--strict", action="store_true",
                    help="refuse a file that ends in a partial frame (by default its whole frames are drawn, with a "
                         "one-line warning: what a run killed while writing leaves)")


def open_run(args):
    """The run file and its parameters (the flags, else its sidecar, else the defaults), or one line and exit 2.
    What was used is said on stdout, not stderr, which keeps to warnings and errors."""
    run = sphview.open_or_exit(args.file, args.strict)
    params = sphview.resolve_or_exit(run, {key: getattr(args, key) for key in sphview.FLAGS})
    print(f"{os.path.basename(sys.argv[0])}: {args.file}: {params.describe()}")
    return run, params


# Marker area (points^2) per squared lattice spacing: the old rule's 3000 / n at the default dam (n = 169, spacing
# (float)(0.05 / 1.3)), so the default figure keeps its look and a finer or coarser run keeps its particles the same
# size against their spacing, whatever its scene's n.
MARKER_PER_SPACING2 = 3000.0 / sphview.DEFAULT_N / sphview.RunParameters().spacing ** 2


def marker_area(run, params):
    """From the run's lattice spacing when its h is known (sidecar or flag); else from n, as before the sidecar:
    the same for the default run, and a better guess than an assumed h for any other."""
    return max(1.0, MARKER_PER_SPACING2 * params.spacing ** 2 if params.h_known else 3000.0 / run.n)


def time_text(f, frame_time):
    """Frame f's time, "t = 0.40 s": two decimals (the default run's 0.01 s a frame), more when frames are closer, so
    that a short run's frames do not all read t = 0.00 s."""
    decimals = max(2, math.ceil(-math.log10(frame_time) - 1e-9))
    return f"t = {f * frame_time:.{decimals}f} s"


def scatter(ax, run, params, f, speed, vmax):
    """One frame in the unit box (every scene's: the simulator's walls are its faces), coloured by speed (the same
    look in the strip and the movie)."""
    pos = run.positions(f)
    sc = ax.scatter(pos[:, 0], pos[:, 1], c=speed, s=marker_area(run, params), cmap="viridis", vmin=0, vmax=vmax,
                    linewidths=0)
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    ax.set_aspect("equal")
    ax.set_xticks([0, 0.5, 1])
    ax.grid(False)
    return sc


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_run_arguments(ap)
    ap.add_argument("-o", "--output", default="view.png", help="PNG to write (default view.png)")
    ap.add_argument("--frames", type=int, nargs="+", help="frame numbers to draw (default: six, front-loaded)")
    args = ap.parse_args()
    run, params = open_run(args)
    import style  # after the file is known to be good, so that a bad one is refused at once; style picks Agg
    import matplotlib.pyplot as plt
    # Default: front-loaded, since the column collapses in the first tenth of the default run.
    fractions = [0, 0.025, 0.05, 0.1, 0.25, 1.0]
    chosen = args.frames or sorted(set(int(round(x * (run.count - 1))) for x in fractions))
    bad = [f for f in chosen if not 0 <= f < run.count]
    if bad:
        sys.exit(f"{args.file} has frames 0..{run.count - 1}; asked for {bad}")
    frame_time = params.frame_time
    colour = [run.speeds(f, frame_time) for f in chosen]
    vmax = max(1e-9, max(float(c.max()) for c in colour))

    fig, axes = plt.subplots(1, len(chosen), figsize=(2.6 * len(chosen) + 0.8, 3.0), squeeze=False)
    for ax, f, c in zip(axes[0], chosen, colour):
        sc = scatter(ax, run, params, f, c, vmax)
        ax.set_yticks([0, 0.5, 1] if ax is axes[0][0] else [])
        ax.set_title(f"frame {f}, {time_text(f, frame_time)}", fontsize=9)
    fig.colorbar(sc, ax=axes[0].tolist(), shrink=0.85).set_label("speed (frames f-1, f+1)", labelpad=8)
    about = f" ({params.label()})" if params.label() else ""  # nothing for the default dam break
    fig.suptitle(args.title or f"{args.file}{about}: {run.n} particles, {run.count} frames", fontsize=10)
    style.save(fig, args.output, tight=False)
    print(f"({len(chosen)} frames of {run.count})")


if __name__ == "__main__":
    main()
