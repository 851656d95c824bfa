# The one registry of rungs, in ladder order. The build, the tests (through the generated registry),
# the benchmark, the sweep and the plots all read this list; `sph-<ident> --list` prints it.
#
# sph_rung(<ident> <ReportName> <serial|parallel> <parent ident or -> <section> <float|float,double>
#          <naive|f64> "<one-line delta>")
# <section> is the report's section for its own rungs (III .. VIII-B); a rung after the report starts with
# "after": after-IX for the report's future work (section IX), after-VI for what section VI left undone,
# after for ours.
# The gate is how every timing (and the ladder tests) validates the rung on a state before it is timed
# (common/validate.hpp): naive = within 1e-6 / 1e-5 of Naive's own bits in the same precision (the starter's
# arithmetic, at most in another summation order); f64 = within 1e-5 / 1e-4 of the double-precision reference
# (rungs that change the arithmetic itself: float sqrt, fused multiply-add, one division for two); wcsph = a rung of
# the second physics model (common/wcsph.hpp), within 1e-4 of that model's double-precision reference.
# The rung's code is variants/<ident>.cpp and must end with SPH_RUNG_FLOAT(<ident>, Template) or
# SPH_RUNG_FLOAT_AND_DOUBLE(<ident>, Template) (or SPH_RUNG_FLOAT_TYPE(<ident>, Class)) to match the precisions
# given here.

sph_rung(naive Naive serial - III float,double naive "the starter: O(n^2) triangle loops over the state vector")
sph_rung(binned Binned serial naive IV float,double naive "grid of h-boxes, half-shell pairs; grid allocated every step, O(n*boxes) nested assignment, copies in and out")
sph_rung(singlealloc SingleAlloc serial binned V-A float,double naive "grid allocated once with room for n in every box; count and assign in one loop")
sph_rung(struct Struct serial singlealloc V-A float,double naive "one array of 36-byte particle_t sorted by box, per-box offsets; O(n) memory")
sph_rung(ptrmath PtrMath serial struct V-B float,double naive "grid build and copy back through incremented pointers instead of nested indexing")
sph_rung(binnedlf BinnedLF serial ptrmath VI float,double naive "leapfrog and walls run over the binned particles, then one copy back")
sph_rung(nostate NoState serial binnedlf VI float,double naive "no state vector: two grids, reshuffle one into the other each step and swap")
sph_rung(static Static parallel nostate VII-A/B float,double naive "OpenMP over grid columns, schedule(static, 1): even columns, barrier, odd columns")
sph_rung(padpart PadPart parallel static VII-C float,double naive "particle_t padded and aligned to a 64-byte cache line against false sharing")
sph_rung(padbox PadBox parallel static VII-C float,double naive "36-byte particles, every box starting on a cache line, box head pointer table")
sph_rung(chunk Chunk parallel padpart VIII-A float,double naive "schedule(static): one contiguous block of columns per thread")
sph_rung(dynamic Dynamic parallel padpart VIII-A float,double naive "schedule(dynamic): columns to the next free thread")
sph_rung(loadbal LoadBal parallel padpart VIII-B float,double naive "contiguous column ranges balanced by particle count each step (partitionJobs)")

# After the report (section IX, future work).
sph_rung(morton Morton serial nostate after-IX float,double naive "NoState with boxes numbered along a Z-order (Morton) curve instead of column-major")
sph_rung(hilbert Hilbert serial morton after-IX float,double naive "Morton with the boxes stored at their rank along a Hilbert curve (dense, from a table) instead of the Z-order interleave")
sph_rung(hilbertwalk HilbertWalk serial hilbert after-IX float,double naive "Hilbert with the pair loops visiting the boxes in curve order too, not column by column")
sph_rung(parbin ParBin parallel loadbal after-VI float,double naive "LoadBal with the rebin (a parallel stable counting sort) and the state check in parallel too")
sph_rung(workbal WorkBal parallel loadbal after-IX float,double naive "LoadBal with the column ranges balanced by their work in the half-shell traversal (candidate pairs), not by particle count")
sph_rung(bbox BBox serial nostate after-IX float,double naive "NoState with the grid fitted to the particles' bounding box at every rebin (boxes of side h + epsilon)")
sph_rung(kdtree KdTree serial nostate after-IX float,double naive "NoState with a k-d tree rebuilt every step: leaves of at most --leaf-size particles, each meeting the leaves within h + epsilon")
sph_rung(evict Evict serial nostate after-IX float,double naive "NoState re-gridded only every K steps, boxes of side (1 + M) h; a particle beyond M h / 2 of its box goes on an eviction list every box checks")

# Past the report: the neighbour-list family, toward this machine's limit (README "At the machine's limit").
sph_rung(verlet Verlet serial nostate after float,double naive "NoState with CSR half neighbour lists within (1 + skin) h, rebuilt when a particle has moved skin h / 2")
sph_rung(soa SoA serial verlet after float naive "Verlet's lists over nine float arrays (structure of arrays), particles sorted along a Z-order curve at each rebuild")
sph_rung(gather Gather serial soa after float naive "SoA with full lists: each particle sums its own list and writes only itself")
sph_rung(simd SIMD serial gather after float f64 "Gather vectorised with Google Highway over sliced-ELLPACK lists (16-bit offsets where they fit): one 16-byte record load per neighbour, rsqrt/rcp estimates and a Newton step, FMA; a vectorised list build")
sph_rung(simdpar SimdPar parallel simd after float f64 "SIMD on every core: one contiguous range of particles per thread, resized by its measured rate; the rebuild parallel too")
sph_rung(idorder IdOrder parallel simdpar after float f64 "SimdPar with every neighbour list sorted by the neighbours' original indices, so no sum depends on memory order")
sph_rung(rows Rows parallel simdpar after float f64 "SimdPar with the boxes numbered row by row instead of along a Z-order curve: every neighbour within three box rows of memory, a window one core's cache holds at a million particles")

# Past one machine: distributed memory (README "On many machines: MPI"). sph-mpi runs under mpirun.
sph_rung(mpi MPI parallel idorder after float f64 "IdOrder on slabs of grid columns, one per MPI rank: ghosts every step, migration at each rebuild, IdOrder's bits at any rank count")

# A second physics model (--physics wcsph, docs/wcsph.md): the model that converges, beside the starter's.
sph_rung(wcsph WCSPH parallel naive after float,double wcsph "another model, not an optimisation: Wendland C2 with support 2h, Tait, delta-SPH, artificial viscosity, wall particles; cell grid of 2h rebuilt every step, each particle sums its own neighbours")
sph_rung(wcsphsimd WcsphSimd serial wcsph after float wcsph "WCSPH on Rows' lists: sorted by box row, full lists within 2h + skin h in sliced ELLPACK, one fused Highway pass (momentum, continuity, diffusion) over two 16-byte records a particle; walls kept apart with lists of their own")
sph_rung(wcsphpar WcsphPar parallel wcsphsimd after float wcsph "WcsphSimd on every core: one contiguous range of particles per thread, resized by its measured rate; the rebuild and the wall pass parallel too")
