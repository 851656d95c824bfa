"""The command line every study shares: its parser (the module's docstring is its --help) and its log and
error lines, each starting with the study's name."""
import argparse
import os
import sys


def prog():
    """How the running study is called, `python3 -m study.NAME`, for its usage line (argparse would name the file:
    limit.py, or __main__.py for a subpackage)."""
    parts = os.path.splitext(os.path.abspath(sys.argv[0]))[0].split(os.sep)
    if "study" not in parts:
        return None
    module = parts[len(parts) - 1 - parts[::-1].index("study"):]
    return "python3 -m " + ".".join(module[:-1] if module[-1] == "__main__" else module)


def parser(doc, cls=argparse.ArgumentParser):
    return cls(prog=prog(), description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)


def logger(name):
    """log(msg): "NAME: msg" on stderr, at once (a long study says where it is)."""
    def log(msg):
        print(f"{name}: {msg}", file=sys.stderr, flush=True)
    return log


def failer(name, code=1):
    """die(msg): "NAME: error: msg" on stderr and exit `code` (2: refused before anything ran)."""
    def die(msg):
        print(f"{name}: error: {msg}", file=sys.stderr)
        sys.exit(code)
    return die
