"""Find a Python that has the plotting packages, before anything imports them, and put the study package
(bench/study/) on the path: the figures read the rung registry, the experiments and the convergence measures
from it (`from study import registry`).

    import requires
    requires.modules("numpy", "matplotlib")   # first thing in every plots/ script

If one is missing and /usr/bin/python3 is not the interpreter running, the script is run again by
/usr/bin/python3 (os.execv, same arguments): that is where `make deps-plots` installs them. Otherwise it
prints one line (what is missing and how to install it) and exits 2, never a traceback.
"""
import importlib
import os
import sys

SYSTEM_PYTHON = "/usr/bin/python3"
DEBIAN = {"numpy": "python3-numpy", "matplotlib": "python3-matplotlib", "PIL": "python3-pil"}
_GUARD = "SPH_PLOTS_REEXEC"  # set for the re-run, so that it cannot loop
BENCH = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "bench")
if BENCH not in sys.path:
    sys.path.append(BENCH)


def missing(names):
    out = []
    for name in names:
        try:
            importlib.import_module(name)
        except ImportError:
            out.append(name)
    return out


def modules(*names):
    lacking = missing(names)
    if not lacking:
        return
    if sys.executable != SYSTEM_PYTHON and os.access(SYSTEM_PYTHON, os.X_OK) and not os.environ.get(_GUARD):
        os.environ[_GUARD] = "1"
        os.execv(SYSTEM_PYTHON, [SYSTEM_PYTHON, os.path.abspath(sys.argv[0])] + sys.argv[1:])
    tried = sys.executable if sys.executable == SYSTEM_PYTHON or not os.access(SYSTEM_PYTHON, os.X_OK) \
        else f"{sys.executable} and {SYSTEM_PYTHON}"
    packages = " ".join(sorted(DEBIAN.get(n, "python3-" + n.lower()) for n in lacking))
    print(f"{os.path.basename(sys.argv[0])}: needs the Python package(s) {', '.join(lacking)} (not found by {tried}): "
          f"run `make deps-plots` or `sudo apt-get install {packages}`", file=sys.stderr)
    sys.exit(2)
