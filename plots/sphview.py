"""Read SPHView01 files (docs/physics.md, the run and the file) without ever crashing on a bad one.

Format, big-endian: "SPHView01\\n" (10 bytes) | n (uint32) | scale (float32) | frames of n x (x float32,
y float32, colour uint32). The frames are memory-mapped, not read into memory, so a large file is held
once at most, frame by frame as the figures ask for them.

    run = sphview.open_or_exit("run.out")   # one line on stderr and exit 2 if it is not a run file
                                            # (a partial last frame: a warning, its whole frames read)
    run.count, run.n; run.positions(f)       # (n, 2) float32 positions of frame f
    run.speeds(f, frame_time)                # speed estimated from the frames on either side

The file has no room for h, dt or the scene; the simulator writes them beside it, RUN.out.json for RUN.out (the
run's sidecar, common/sidecar.hpp). A reader takes them from a flag given on its command line, else the sidecar,
else the simulator's defaults, as sph-compare and sph-convert do (tools/lib/run_parameters.cpp):

    params = sphview.resolve_or_exit(run, {"h": None, "dt": 2e-4})   # a flag that disagrees with the sidecar
    params.dt, params.frame_time, params.spacing, params.scene       # wins, with a one-line warning; a sidecar
                                                                      # that is not one: one line and exit 2
"""
import json
import math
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


SIDECAR_FORMAT = "sph-run 1"


def sidecar_path(path):
    """Where the simulator writes the sidecar of the run whose frames are in path."""
    return path + ".json"


def read_sidecar(path):
    """The sidecar of the run file path as a dict, or None when there is none; SPHViewError naming it when there is
    a file that is not a sidecar (not JSON, not an object, another "format", a number missing or out of range)."""
    side = sidecar_path(path)
    if not os.path.isfile(side):  # a directory or a pipe of that name is not a sidecar the simulator wrote
        return None
    try:
        with open(side, "rb") as f:
            text = f.read()
    except OSError as e:
        raise SPHViewError(f"{side}: cannot open the run's sidecar ({e.strerror})") from None
    try:
        values = json.loads(text)
    except ValueError as e:  # JSONDecodeError, or bytes that are not UTF-8
        where = f" at byte {e.pos}" if isinstance(e, json.JSONDecodeError) else ""
        raise SPHViewError(f"{side}: not a run sidecar (JSON): {getattr(e, 'msg', 'not UTF-8 text')}{where}") from None
    if not isinstance(values, dict):
        raise SPHViewError(f"{side}: not a run sidecar (JSON): it holds a {type(values).__name__}, not an object")
    if values.get("format") != SIDECAR_FORMAT:
        raise SPHViewError(f'{side}: not a run sidecar (its "format" is not "{SIDECAR_FORMAT}")')
    for key in ("h", "spacing_ratio", "dt", "steps_per_frame", "n"):
        v = values.get(key)
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise SPHViewError(f'{side}: the run\'s sidecar has no number "{key}"')
    if not (0 < values["h"] <= 1 and values["dt"] > 0 and values["steps_per_frame"] >= 1
            and values["spacing_ratio"] >= 1 and values["n"] >= 0):
        raise SPHViewError(f"{side}: the run's sidecar holds an h, dt, steps_per_frame or spacing_ratio out of range")
    values["steps_per_frame"] = int(values["steps_per_frame"])
    values["path"] = side
    return values


def dam_count(h, spacing_ratio):
    """The dam break's particle count at size h, placed as common/scene.cpp places it: a float lattice
    hh = (float)(h / R) stepped from 0 by float additions, the points with x < 0.5 and y < 0.5 (the same count on
    each axis)."""
    hh = np.float32(float(np.float32(h)) / spacing_ratio)
    per_axis, x = 0, np.float32(0)
    while x < 1:
        per_axis += bool(x < 0.5)
        x = np.float32(x + hh)
    return per_axis * per_axis


# The simulator's defaults (sph-naive --help), what a file without a sidecar is read with. DEFAULT_N is the default
# run's n, 169: a file without a sidecar and another n was not a default run, so those defaults are likely wrong.
DEFAULT_H, DEFAULT_SPACING_RATIO, DEFAULT_DT, DEFAULT_STEPS_PER_FRAME, DEFAULT_SCENE = 0.05, 1.3, 1e-4, 100, "dam"
DEFAULT_N = dam_count(DEFAULT_H, DEFAULT_SPACING_RATIO)

# The flags a reader takes a run's parameters from, with the names sph-compare and sph-convert give them.
FLAGS = {"h": "-s", "spacing_ratio": "--spacing-ratio", "dt": "--dt", "steps_per_frame": "--steps-per-frame",
         "dt_frame": "--dt-frame"}


def as_float(x):
    """x as the float32 the simulator holds it in: h and dt are floats there, so two values are the same run's when
    they are the same float."""
    return np.float32(x)


def float_text(x):
    """x's float32 in its shortest text ('1e-04', '0.05'), as the sidecar prints it."""
    return str(np.float32(x))


class RunParameters:
    """A run's h, spacing ratio, dt, steps per frame and scene, with where they came from (`source`: the sidecar's
    path or "the defaults"; `given`: the flags that won)."""

    def __init__(self):
        self.h, self.spacing_ratio, self.dt = DEFAULT_H, DEFAULT_SPACING_RATIO, DEFAULT_DT
        self.steps_per_frame, self.scene, self.physics = DEFAULT_STEPS_PER_FRAME, DEFAULT_SCENE, "starter"
        self.source, self.given, self.sidecar = "the defaults", [], None
        self.frame_time = self.dt * self.steps_per_frame

    @property
    def h_known(self):
        """Whether h is the run's (its sidecar's or a flag's) rather than the default assumed."""
        return self.sidecar is not None or "h" in self.given

    @property
    def spacing(self):
        """The initial lattice spacing, (float)(h / R), as the simulator computes it."""
        return float(np.float32(float(as_float(self.h)) / self.spacing_ratio))

    def label(self):
        """What a title should add about the run: nothing for the default dam break."""
        parts = [self.physics] if self.physics != "starter" else []
        if self.scene != DEFAULT_SCENE:
            parts.append(self.scene)
        if as_float(self.h) != as_float(DEFAULT_H) or self.spacing_ratio != DEFAULT_SPACING_RATIO:
            parts.append(f"h = {float_text(self.h)}" + (f", h/dp = {self.spacing_ratio:g}"
                                                      if self.spacing_ratio != DEFAULT_SPACING_RATIO else ""))
        return ", ".join(parts)

    def describe(self):
        """One line: the values and where they came from."""
        where = self.source if self.sidecar else "the defaults: no " + self.source
        if self.given:
            where += "; " + ", ".join(FLAGS[k] for k in self.given) + " given"
        return (f"scene {self.scene}, h = {float_text(self.h)}, spacing ratio {self.spacing_ratio:g}, "
                f"dt = {float_text(self.dt)}, {self.steps_per_frame} steps per frame, {self.frame_time:g} s a frame "
                f"({where})")


def resolve(path, n, given):
    """The parameters of the run in path, whose file holds n particles, and the warnings (one line each) about them:
    each given flag (a value in `given`, keyed as FLAGS, None when not given) wins over the sidecar, warned about
    when the sidecar says otherwise; a sidecar whose n is not the file's; no sidecar, no flag and an n that is not
    the default run's. SPHViewError for a sidecar that is not one."""
    given = {k: v for k, v in given.items() if v is not None}
    side = read_sidecar(path)
    p, warnings = RunParameters(), []
    if side is None:
        p.source = sidecar_path(path)
        if not given and n != DEFAULT_N:
            warnings.append(f"no sidecar ({sidecar_path(path)}) and n = {n} is not the default dam's {DEFAULT_N}: "
                            f"the defaults (h = {DEFAULT_H}, dt = {float_text(DEFAULT_DT)}, {DEFAULT_STEPS_PER_FRAME} "
                            "steps per frame) are likely not this run's; give its parameters as flags (--help)")
    else:
        p.sidecar, p.source = side, side["path"]
        p.h, p.spacing_ratio, p.dt = float(side["h"]), float(side["spacing_ratio"]), float(side["dt"])
        p.steps_per_frame = side["steps_per_frame"]
        p.scene = side.get("scene") if isinstance(side.get("scene"), str) else DEFAULT_SCENE
        p.physics = side.get("physics") if isinstance(side.get("physics"), str) else "starter"
        if side["n"] != n:
            warnings.append(f"{p.source} says n = {side['n']} but {path} holds {n} particles: the sidecar of another "
                            "run? its parameters are used")
    p.frame_time = p.dt * p.steps_per_frame
    said = {key: p.frame_time if key == "dt_frame" else getattr(p, key) for key in FLAGS}  # before any flag
    differ = []
    for key in FLAGS:
        if key not in given:
            continue
        ours = said[key]
        value = given[key]
        # h and dt are floats in the simulator (and the sidecar's dt x steps a float's worth of digits); the rest
        # are exact
        is_float = key in ("h", "dt", "dt_frame")
        same = as_float(value) == as_float(ours) if is_float else value == ours
        if side is not None and not same:
            shown = float_text if is_float else (lambda v: f"{v:g}")
            differ.append(f"{FLAGS[key]} {shown(value)} was given, but {p.source} says {shown(ours)}")
        if key == "dt_frame":
            p.frame_time = float(value)
        else:
            setattr(p, key, value)
            p.frame_time = p.dt * p.steps_per_frame
        p.given.append(key)
    if differ:
        warnings.append("; ".join(differ) + ": using the flag" + ("s" if len(differ) > 1 else ""))
    return p, warnings


def resolve_or_exit(run, given, prog=None):
    """resolve() for an open Run: its warnings one line each on stderr (prog: warning: ...), a sidecar that is not one
    in one line naming it and exit 2."""
    prog = prog or os.path.basename(sys.argv[0])
    try:
        params, warnings = resolve(run.path, run.n, given)
    except SPHViewError as e:
        print(e, file=sys.stderr)
        sys.exit(2)
    for line in warnings:
        print(f"{prog}: warning: {line}", file=sys.stderr)
    return params
