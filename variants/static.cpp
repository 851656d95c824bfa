// Static (report sections VII-A/B): NoState parallelised with OpenMP over grid columns.
//
// Delta against NoState: the density, acceleration and leapfrog loops run in OpenMP parallel regions over
// grid columns, schedule(static, 1): columns are dealt to threads alternately (Fig. 8a). Race-free by
// column striping: a column's half-shell writes only itself and its right neighbour, so all even columns
// run in one parallel loop and, after its implicit barrier, all odd ones (variants/parallel_rung.hpp).
// Rebinning and the state check stay serial. Threads: OMP_NUM_THREADS, or --threads N.
// Thread-count independent: the phase order fixes every particle's summation order, so the output is
// the same at 1, 2, 3 or 4 threads (tested).
//
// Report: linear but well below ideal speedup over NoState at h = 1e-2 (Fig. 5), ~1.2x at 169 particles;
// run time linear in n at 2 threads (Fig. 6); blamed on barriers, coherence traffic and work distribution.
// Expect: on 2 cores, ~1.6-1.8x over NoState at n >= 4225 (the serial rebin and check bound it), ~1x at 169.
// Measured: docs/ladder.md's tables (results/sweep.csv, make sweep). On one thread it trails NoState: the
// even-then-odd column order revisits each odd column after its cache lines are gone.

#include "variants/parallel_rung.hpp"

namespace sph {
template <class Real>
using Static = ParallelNoState<Real, ContiguousLayout<Particle<Real>>, StripedColumns>;
}  // namespace sph

SPH_RUNG_FLOAT_AND_DOUBLE(static, sph::Static)
