"""Read SPHView01 files (docs/physics.md, the run and the file) without ever crashing on a bad one.

Format, big-endian: "SPHView01\\n" (10 bytes) | n (uint32) | scale (float32) | frames of n x (x float32,
y float32, colour uint32). The frames are memory-mapped, not read into memory, so a large file is held
once at most, frame by frame as the figures ask for them.

    run = sphview.open_or_exit("run.out")   # one line on stderr and exit 2 if it is not a run file
                                            # (a partial last frame: a warning, its whole frames read)
    run.count, run.n; run.positions(f)       # (n, 2) float32 positions of frame f
    run.speeds(f, frame_time)                # speed estimated from the frames on either side
"""
import os
import sys

import numpy as np

MAGIC = b"SPHView01\n"
HEADER = len(MAGIC) + 8  # magic, n, scale
PARTICLE = np.dtype([("x", ">f4"), ("y", ">f4"), ("colour", ">u4")])


class SPHViewError(Exception):
    """What is wrong with a file, in one line that names it."""


class Run:
    """An SPHView01 file's header and whole frames. A file that ends in a partial frame (what a run killed while
    writing one leaves) keeps the whole frames before it and says so in self.warning, unless strict=True, which
    refuses it as every other damaged file is refused."""

    def __init__(self, path, strict=False):
        self.path = path
        self.warning = ""
        if os.path.isdir(path):
            raise SPHViewError(f"{path}: is a directory, not an SPHView01 file")
        if os.path.exists(path) and not os.path.isfile(path):
            raise SPHViewError(f"{path}: not a regular file (a device or a pipe), not an SPHView01 file")
        try:
            size = os.path.getsize(path)
            with open(path, "rb") as f:
                head = f.read(HEADER)
        except OSError as e:
            raise SPHViewError(f"{path}: cannot read it ({e.strerror})") from None
        if size == 0:
            raise SPHViewError(f"{path}: empty (0 bytes), not an SPHView01 file")
        if head[:len(MAGIC)] != MAGIC and not MAGIC.startswith(head):
            raise SPHViewError(f"{path}: not an SPHView01 file (it starts with {head[:len(MAGIC)]!r}, not 'SPHView01')")
        if len(head) < HEADER:
            raise SPHViewError(f"{path}: truncated header: {size} bytes, an SPHView01 header is {HEADER} "
                               "(magic, particle count, scale)")
        self.n = int.from_bytes(head[10:14], "big")
        self.scale = float(np.frombuffer(head[14:18], ">f4")[0])
        body = size - HEADER
        if self.n == 0:
            raise SPHViewError(f"{path}: the header's particle count is 0 ({body} bytes of frames follow)")
        if self.n >= 2 ** 31:
            raise SPHViewError(f"{path}: the header's particle count {self.n} is >= 2^31: not an SPHView01 count")
        frame_bytes = PARTICLE.itemsize * self.n
        if body < frame_bytes:
            raise SPHViewError(f"{path}: the header says {self.n} particles ({frame_bytes} bytes a frame) but only "
                               f"{body} bytes follow it: not one whole frame")
        self.count, self.ignored = divmod(body, frame_bytes)
        if self.ignored and strict:
            raise SPHViewError(f"{path}: partial last frame: {self.count} whole frames of {self.n} particles, "
                               f"then {self.ignored} bytes of a frame that was cut off")
        if self.ignored:
            self.warning = (f"{path}: ends in a partial frame (a run stopped while writing it?): read its {self.count} "
                            f"whole frames and ignored the {self.ignored} of {frame_bytes} bytes of frame {self.count} "
                            "after them; --strict refuses such a file")
        self.frames = np.memmap(path, dtype=PARTICLE, mode="r", offset=HEADER, shape=(self.count, self.n))

    def positions(self, f):
        """Frame f's positions as an (n, 2) float32 array."""
        frame = self.frames[f]
        return np.stack([frame["x"], frame["y"]], axis=1).astype(np.float32)

    def speeds(self, f, frame_time):
        """|x(f+1) - x(f-1)| / (2 frame_time), one-sided at the ends: the file holds positions only."""
        lo, hi = max(f - 1, 0), min(f + 1, self.count - 1)
        if hi == lo:
            return np.zeros(self.n)
        return np.linalg.norm(self.positions(hi) - self.positions(lo), axis=1) / ((hi - lo) * frame_time)


def open_or_exit(path, strict=False, prog=None):
    """Run(path, strict), or one line on stderr naming the file and what it holds, and exit 2; a partial last frame
    left out is one warning line on stderr."""
    prog = prog or os.path.basename(sys.argv[0])
    try:
        run = Run(path, strict)
    except SPHViewError as e:
        print(e, file=sys.stderr)
        sys.exit(2)
    if run.warning:
        print(f"{prog}: warning: {run.warning}", file=sys.stderr)
    return run

