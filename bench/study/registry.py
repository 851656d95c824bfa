"""The rung registry (`sph-naive --list`, one tab-separated line per rung, in ladder order), read in one place
by the studies and the figures: ident, report name, kind (serial or parallel), parent, section (the
report's section, or another word for the rungs after the report), precisions, gate, summary."""
import os
import re
import subprocess
import sys

FIELDS = ["ident", "name", "kind", "parent", "section", "precisions", "gate", "summary"]
REPORT_SECTION = re.compile(r"^[IVX]+(-[A-Z](/[A-Z])*)?$")  # III, V-A, VII-A/B: the report's own sections


def parse(text):
    rows = []
    for line in text.splitlines():
        if line.strip() and not line.startswith("#"):
            row = dict(zip(FIELDS, line.split("\t")))
            row["precisions"] = row.get("precisions", "float").split(",")
            row["in_report"] = bool(REPORT_SECTION.match(row.get("section", "")))
            row["physics"] = "wcsph" if row.get("gate") == "wcsph" else "starter"  # the gate names the model
            rows.append(row)
    return rows


def read(path=None, build=None, physics="starter"):
    """The registry from a TSV file (path), else from BUILD/bin/sph-naive --list; exits with a message if neither.
    Only the rungs of one physics model (starter by default: the ladder's studies; None: every rung)."""
    return [r for r in read_all(path, build) if physics is None or r["physics"] == physics]


def read_all(path=None, build=None):
    if path:
        try:
            with open(path) as f:
                return parse(f.read())
        except OSError as e:
            sys.exit(f"{path}: cannot read the rung registry ({e.strerror}); write it with sph-naive --list")
    exe = os.path.join(build or "build", "bin", "sph-naive")
    try:
        listing = subprocess.run([exe, "--list"], capture_output=True, text=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError) as e:
        sys.exit(f"{exe} --list failed ({e}); build first (make) or pass --registry")
    return parse(listing)


def add_argument(parser):
    """--registry TSV: a study that runs rungs reads the registry from this file, else asks BUILD/bin/sph-naive."""
    parser.add_argument("--registry", help="the rung registry (sph-naive --list); default: ask BUILD/bin/sph-naive")
