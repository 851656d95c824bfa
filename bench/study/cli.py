"""The command line every study shares: its parser (the module's docstring is its --help) and its log and
error lines, each starting with the study's name."""
import argparse
import sys


def parser(doc, cls=argparse.ArgumentParser):
    return cls(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)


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
