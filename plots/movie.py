#!/usr/bin/env python3
"""An animation of an SPHView01 file, particles coloured by speed (as plots/view.py draws its strip).

    plots/movie.py run.out -o dam_break.gif [--every 4 --fps 25 --title ...]
    plots/movie.py run.out -o dam_break.mp4     # needs ffmpeg
    plots/movie.py old.out -o old.gif --dt 5e-5 --steps-per-frame 20 -s 0.02   # a run without a sidecar

Speed is estimated from the frames on either side (plots/sphview.py), on one colour scale for the whole
movie. The run's h, spacing ratio, dt, steps per frame and scene come from its sidecar (RUN.out.json,
written by the simulator beside RUN.out), else the simulator's defaults (h = 0.05, R = 1.3, dt = 1e-4,
100 steps per frame, the dam), and give the times in the title, the speeds and the marker size; -s,
--spacing-ratio, --dt, --steps-per-frame and --dt-frame win, with a one-line warning when the sidecar
says otherwise (and a file with no sidecar and not the default run's n is warned about), as in view.py.
One line on stdout says what was used and from where. --every K draws every K-th frame of the file. A GIF
needs Pillow (python3-pil); an MP4 needs ffmpeg. A file that is not a whole SPHView01 file, or a sidecar
that is not one, is named in one line and exit status 2.
"""
import argparse
import os
import shutil
import sys

import requires

requires.modules("numpy", "matplotlib", *(["PIL"] if any(a.endswith(".gif") for a in sys.argv) else []))
import numpy as np  # noqa: E402

import view  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    view.add_run_arguments(ap)
    ap.add_argument("-o", "--output", required=True, help="out.gif or out.mp4")
    ap.add_argument("--every", type=int, default=1, help="draw every K-th frame (default 1)")
    ap.add_argument("--fps", type=float, default=25, help="frames per second of the movie (default 25)")
    ap.add_argument("--dpi", type=int, default=80, help="resolution (default 80)")
    args = ap.parse_args()
    kind = os.path.splitext(args.output)[1].lower()
    if kind not in (".gif", ".mp4"):
        sys.exit(f"movie: {args.output}: the output must end in .gif or .mp4")
    if kind == ".mp4" and not shutil.which("ffmpeg"):
        print("movie: an .mp4 needs ffmpeg, which is not installed: `sudo apt-get install ffmpeg`, or write a .gif",
              file=sys.stderr)
        sys.exit(2)
    if args.every < 1 or args.fps <= 0:
        sys.exit("movie: --every must be >= 1 and --fps > 0")
    run, params = view.open_run(args)
    import style  # noqa: F401  (after the file is known to be good, so that a bad one is refused at once: Agg)
    import matplotlib.pyplot as plt
    from matplotlib import animation
    frames = list(range(0, run.count, args.every))
    if frames[-1] != run.count - 1:
        frames.append(run.count - 1)
    frame_time = params.frame_time
    vmax = max(1e-9, max(float(np.max(run.speeds(f, frame_time))) for f in frames))

    fig, ax = plt.subplots(figsize=(4.6, 4.0))
    sc = view.scatter(ax, run, params, 0, run.speeds(0, frame_time), vmax)
    ax.set_yticks([0, 0.5, 1])
    fig.colorbar(sc, ax=ax, shrink=0.85).set_label("speed (frames f-1, f+1)", labelpad=8)
    title = ax.set_title("")
    about = f" ({params.label()})" if params.label() else ""
    name = args.title or f"{os.path.basename(args.file)}{about}: {run.n} particles"

    def draw(f):
        sc.set_offsets(run.positions(f))
        sc.set_array(run.speeds(f, frame_time))
        title.set_text(f"{name}\nframe {f} of {run.count - 1}, {view.time_text(f, frame_time)}")
        return sc, title

    fig.subplots_adjust(left=0.1, right=0.95, top=0.86, bottom=0.08)
    movie = animation.FuncAnimation(fig, draw, frames=frames, blit=False)
    writer = animation.PillowWriter(fps=args.fps) if kind == ".gif" else animation.FFMpegWriter(fps=args.fps)
    os.makedirs(os.path.dirname(args.output) or ".", exist_ok=True)
    movie.save(args.output, writer=writer, dpi=args.dpi)
    plt.close(fig)
    print(f"wrote {args.output} ({len(frames)} frames of {run.count}, {os.path.getsize(args.output) / 1e6:.2f} MB)")


if __name__ == "__main__":
    main()
