#!/usr/bin/env python3
"""Draw frames of an SPHView01 file as a strip of snapshots, particles coloured by speed.

The file holds positions only (SPEC section 7), so speed is estimated from the frames on either side:
|x(f+1) - x(f-1)| / (2 * frame_time), frame_time = dt * steps per frame (pass the run's -t and -f).

    plots/view.py run.out -o dam.png                  # six frames spread over the run
    plots/view.py run.out --frames 0 50 399 -o a.png  # chosen frames
"""
import argparse
import sys

import numpy as np

MAGIC = b"SPHView01\n"


def read_sphview(path):
    """Return an array of shape (frames, n, 2) of float32 positions; exit with a message if malformed."""
    with open(path, "rb") as f:
        data = f.read()
    if len(data) < 18 or data[:10] != MAGIC:
        sys.exit(f"{path}: not an SPHView01 file (need the 'SPHView01' header of SPEC section 7)")
    n = int.from_bytes(data[10:14], "big")
    frame_bytes = 12 * n
    body = len(data) - 18
    if n == 0 or body % frame_bytes:
        sys.exit(f"{path}: truncated: {body // max(frame_bytes, 1)} whole frames then {body % max(frame_bytes, 1)} bytes")
    raw = np.frombuffer(data, dtype=">f4", offset=18).reshape(body // frame_bytes, n, 3)
    return raw[:, :, :2].astype(np.float32)


def speeds(frames, f, frame_time):
    lo, hi = max(f - 1, 0), min(f + 1, len(frames) - 1)
    if hi == lo:
        return np.zeros(frames.shape[1])
    return np.linalg.norm(frames[hi] - frames[lo], axis=1) / ((hi - lo) * frame_time)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("file", help="SPHView01 file written by any sph-<rung>")
    ap.add_argument("-o", "--output", default="view.png", help="PNG to write (default view.png)")
    ap.add_argument("--frames", type=int, nargs="+", help="frame numbers to draw (default: six, front-loaded)")
    ap.add_argument("--dt", type=float, default=1e-4, help="the run's time step, -t (default 1e-4)")
    ap.add_argument("--steps-per-frame", type=int, default=100, help="the run's -f (default 100)")
    ap.add_argument("--title", default=None, help="figure title (default: the file name)")
    args = ap.parse_args()

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    frames = read_sphview(args.file)
    count = len(frames)
    # Default: front-loaded, since the column collapses in the first tenth of the default run.
    fractions = [0, 0.025, 0.05, 0.1, 0.25, 1.0]
    chosen = args.frames or sorted(set(int(round(x * (count - 1))) for x in fractions))
    bad = [f for f in chosen if not 0 <= f < count]
    if bad:
        sys.exit(f"{args.file} has frames 0..{count - 1}; asked for {bad}")
    frame_time = args.dt * args.steps_per_frame
    colour = [speeds(frames, f, frame_time) for f in chosen]
    vmax = max(1e-9, max(float(c.max()) for c in colour))

    fig, axes = plt.subplots(1, len(chosen), figsize=(2.6 * len(chosen) + 0.8, 3.0), squeeze=False)
    size = max(1.0, 3000.0 / frames.shape[1])
    for ax, f, c in zip(axes[0], chosen, colour):
        sc = ax.scatter(frames[f, :, 0], frames[f, :, 1], c=c, s=size, cmap="viridis", vmin=0, vmax=vmax, linewidths=0)
        ax.set_xlim(0, 1)
        ax.set_ylim(0, 1)
        ax.set_aspect("equal")
        ax.set_xticks([0, 0.5, 1])
        ax.set_yticks([0, 0.5, 1] if ax is axes[0][0] else [])
        ax.set_title(f"frame {f}, t = {f * frame_time:.2f} s", fontsize=9)
    fig.colorbar(sc, ax=axes[0].tolist(), label="speed (from neighbouring frames)", shrink=0.85)
    fig.suptitle(args.title or f"{args.file}: {frames.shape[1]} particles, {count} frames", fontsize=10)
    fig.savefig(args.output, dpi=110, bbox_inches="tight")
    print(f"wrote {args.output} ({len(chosen)} frames of {count})")


if __name__ == "__main__":
    main()
