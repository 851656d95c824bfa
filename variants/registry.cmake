# The one registry of rungs, in ladder order. The build, the tests (through the generated registry),
# the benchmark, the sweep and the plots all read this list; `sph-<ident> --list` prints it.
#
# sph_rung(<ident> <ReportName> <serial|parallel> <parent ident or -> <report section> <float|float,double>
#          "<one-line delta>")
# The rung's code is variants/<ident>.cpp and must end with SPH_RUNG_FLOAT(<ident>, Template) or
# SPH_RUNG_FLOAT_AND_DOUBLE(<ident>, Template) to match the precisions given here.

sph_rung(naive Naive serial - III float,double "the starter: O(n^2) triangle loops over the state vector")
