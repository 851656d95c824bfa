"""The one way the bench scripts rewrite a generated table of README.md: everything between its begin
and end markers is replaced, the rest of the file is kept byte for byte."""
import sys


def splice(path, begin, end, text):
    with open(path) as f:
        readme = f.read()
    if begin not in readme or end not in readme:
        sys.exit(f"{path}: markers {begin!r} ... {end!r} not found")
    head, rest = readme.split(begin, 1)
    _, tail = rest.split(end, 1)
    with open(path, "w") as f:
        f.write(head + begin + "\n" + text + "\n" + end + tail)
