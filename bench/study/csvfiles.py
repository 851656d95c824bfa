"""The CSVs every study writes (one row a dict, the columns in the order given or of the first row) and reads."""
import csv
import os
import sys


def write(path, rows, fields=None, **options):
    """rows to path (its folder made if need be); options go to csv.DictWriter (restval, extrasaction)."""
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields if fields is not None else list(rows[0]), **options)
        w.writeheader()
        w.writerows(rows)


def read(path):
    """The rows of a CSV as dicts of strings (OSError if it cannot be read: each study says why in its own words)."""
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def recorded(study, *paths):
    """The rows of each of an earlier run's CSVs, for a study's table-only mode (--from-csv): exits with one line
    naming the file when one cannot be read or holds no rows, since a table from nothing would say nothing."""
    out = []
    for path in paths:
        try:
            rows = read(path)
        except OSError as e:
            sys.exit(f"{study}: error: {path}: {e.strerror}")
        if not rows:
            sys.exit(f"{study}: error: {path} has no rows")
        out.append(rows)
    return out[0] if len(out) == 1 else out
