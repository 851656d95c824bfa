"""The Python side of the study: one module per study, run as a module with bench/ on the path,

    PYTHONPATH=bench python3 -m study.limit results/limit.json --probe ... --csv ... --readme PAGE ...
    PYTHONPATH=bench python3 -m study.convergence --from-csv results/convergence.csv --readme PAGE ...

(the Makefile's $(STUDY).limit ... is that line), and the pieces they share, each in one place:

- pages: the marker blocks a study writes its tables into (README.md, docs/*.md, or a run page), and the check
  that every table's markers are in exactly one page (`python3 -m study.pages README.md docs/*.md`);
- gbench: reading sph_bench's Google Benchmark JSON (its points, their medians, ms per step);
- runner: running the simulators and sph_bench, and what their --json summaries say;
- provenance: the commit, date, machine and compiler a table or CSV row carries;
- csvfiles: the CSVs every study reads and writes;
- cli: the command line every study shares (its parser, its log and error lines);
- registry: the rung registry (`sph-naive --list`); experiments: the dam-break experiments' tables.

Each study module's docstring says what it measures; `python3 -m study.NAME --help` prints it. The figures
(plots/*.py) import what they need from here: the rung registry, the experiments, the convergence measures.
"""
