# The one registry of rungs, in ladder order. The build, the tests (through the generated registry),
# the benchmark, the sweep and the plots all read this list; `sph-<ident> --list` prints it.
#
# sph_rung(<ident> <ReportName> <serial|parallel> <parent ident or -> <report section> <float|float,double>
#          "<one-line delta>")
# The rung's code is variants/<ident>.cpp and must end with SPH_RUNG_FLOAT(<ident>, Template) or
# SPH_RUNG_FLOAT_AND_DOUBLE(<ident>, Template) to match the precisions given here.

sph_rung(naive Naive serial - III float,double "the starter: O(n^2) triangle loops over the state vector")
sph_rung(binned Binned serial naive IV float,double "grid of h-boxes, half-shell pairs; grid allocated every step, O(n*boxes) nested assignment, copies in and out")
sph_rung(singlealloc SingleAlloc serial binned V-A float,double "grid allocated once with room for n in every box; count and assign in one loop")
sph_rung(struct Struct serial singlealloc V-A float,double "one array of 36-byte particle_t sorted by box, per-box offsets; O(n) memory")
sph_rung(ptrmath PtrMath serial struct V-B float,double "grid build and copy back through incremented pointers instead of nested indexing")
sph_rung(binnedlf BinnedLF serial ptrmath VI float,double "leapfrog and walls run over the binned particles, then one copy back")
sph_rung(nostate NoState serial binnedlf VI float,double "no state vector: two grids, reshuffle one into the other each step and swap")
sph_rung(static Static parallel nostate VII-A/B float,double "OpenMP over grid columns, schedule(static, 1): even columns, barrier, odd columns")
sph_rung(padpart PadPart parallel static VII-C float,double "particle_t padded and aligned to a 64-byte cache line against false sharing")
sph_rung(padbox PadBox parallel static VII-C float,double "36-byte particles, every box starting on a cache line, box head pointer table")
sph_rung(chunk Chunk parallel padpart VIII-A float,double "schedule(static): one contiguous block of columns per thread")
sph_rung(dynamic Dynamic parallel padpart VIII-A float,double "schedule(dynamic): columns to the next free thread")
sph_rung(loadbal LoadBal parallel padpart VIII-B float,double "contiguous column ranges balanced by particle count each step (partitionJobs)")

# After the report (section IX, future work).
sph_rung(morton Morton serial nostate IX float,double "NoState with boxes numbered along a Z-order (Morton) curve instead of column-major")
sph_rung(parbin ParBin parallel loadbal VI float,double "LoadBal with the rebin (a parallel stable counting sort) and the state check in parallel too")
sph_rung(bbox BBox serial nostate IX float,double "NoState with the grid fitted to the particles' bounding box at every rebin (boxes of side h + epsilon)")
