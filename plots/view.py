#!/usr/bin/env python3
"""Draw frames of an SPHView01 file as a strip of snapshots, particles coloured by speed.

The file holds positions only (docs/physics.md, the run and the file), so speed is estimated from the frames
on either side:
|x(f+1) - x(f-1)| / (2 * frame_time), frame_time = dt * steps per frame (pass the run's -t and -f).

    plots/view.py run.out -o dam.png                  # six frames spread over the run
    plots/view.py run.out --frames 0 50 399 -o a.png  # chosen frames

A file that is not a whole SPHView01 file (plots/sphview.py) is named in one line and exit status 2.
"""
import argparse
import sys

import requires

requires.modules("numpy", "matplotlib")

import sphview  # noqa: E402


def add_run_arguments(ap):
    """The options view.py and movie.py share: the file, the run's time step and steps per frame, a title, and
    whether a file that ends in a partial frame is refused."""
    ap.add_argument("file", help="SPHView01 file written by any sph-<rung>")
    ap.add_argument("--dt", type=float, default=1e-4, help="the run's time step, -t (default 1e-4)")
    ap.add_argument("--steps-per-frame", type=int, default=100, help="the run's -f (default 100)")
    ap.add_argument("--title", default=None, help="figure title (default: the file name)")
    ap.add_argument("--strict", action="store_true",
                    help="refuse a file that ends in a partial frame (by default its whole frames are drawn, with a "
                         "one-line warning: what a run killed while writing leaves)")


def scatter(ax, run, f, speed, vmax):
    """One frame in the unit box, coloured by speed (the same look in the strip and the movie)."""
    pos = run.positions(f)
    sc = ax.scatter(pos[:, 0], pos[:, 1], c=speed, s=max(1.0, 3000.0 / run.n), cmap="viridis", vmin=0, vmax=vmax,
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
    run = sphview.open_or_exit(args.file, args.strict)
    import style  # after the file is known to be good, so that a bad one is refused at once; style picks Agg
    import matplotlib.pyplot as plt
    # Default: front-loaded, since the column collapses in the first tenth of the default run.
    fractions = [0, 0.025, 0.05, 0.1, 0.25, 1.0]
    chosen = args.frames or sorted(set(int(round(x * (run.count - 1))) for x in fractions))
    bad = [f for f in chosen if not 0 <= f < run.count]
    if bad:
        sys.exit(f"{args.file} has frames 0..{run.count - 1}; asked for {bad}")
    frame_time = args.dt * args.steps_per_frame
    colour = [run.speeds(f, frame_time) for f in chosen]
    vmax = max(1e-9, max(float(c.max()) for c in colour))

    fig, axes = plt.subplots(1, len(chosen), figsize=(2.6 * len(chosen) + 0.8, 3.0), squeeze=False)
    for ax, f, c in zip(axes[0], chosen, colour):
        sc = scatter(ax, run, f, c, vmax)
        ax.set_yticks([0, 0.5, 1] if ax is axes[0][0] else [])
        ax.set_title(f"frame {f}, t = {f * frame_time:.2f} s", fontsize=9)
    fig.colorbar(sc, ax=axes[0].tolist(), shrink=0.85).set_label("speed (frames f-1, f+1)", labelpad=8)
    fig.suptitle(args.title or f"{args.file}: {run.n} particles, {run.count} frames", fontsize=10)
    style.save(fig, args.output, tight=False)
    print(f"({len(chosen)} frames of {run.count})")


if __name__ == "__main__":
    main()
