// LoadBal (report section VIII-B, Code Block 6, Eq. 3): contiguous column ranges balanced by particle count.
//
// Delta against PadPart (and against Chunk's idea): each step, after rebinning, the per-column particle
// counts are summed into contiguous column ranges of about n / p particles each (partitionJobs,
// variants/loadbal.hpp), recomputing the target share after every thread so that rounding does not pile up
// on the last one; each thread then works on its range, even columns, barrier, odd columns. Chunk's single
// boundary between threads, without its blindness to where the particles are. Race-free as Static is
// (any partition works: within a phase, the columns that run concurrently never write the same column).
// A thread may get no columns (more threads than columns, all particles in one column); it just waits.
//
// Report: slightly ahead of PadPart across the board (Fig. 7); its final version.
// Expect: the best of the parallel ladder on the dam break, ahead of Chunk, close to PadPart.
// Measured: docs/ladder.md's tables (results/sweep.csv, make sweep).

#include "variants/loadbal.hpp"

#include "variants/padpart.hpp"
#include "variants/parallel_rung.hpp"

namespace sph {
template <class Real>
using LoadBal = ParallelNoState<Real, ContiguousLayout<PaddedParticle<Real>>, BalancedColumnRanges>;
}  // namespace sph

SPH_RUNG_FLOAT_AND_DOUBLE(loadbal, sph::LoadBal)
