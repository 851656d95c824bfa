// Dynamic (report section VIII-A): OpenMP's dynamic schedule over columns.
//
// Delta against PadPart: schedule(dynamic) (chunks of one column) instead of schedule(static, 1): a
// column goes to whichever thread is free next (Fig. 8b), so uneven columns even out, at the price of a
// shared work counter touched once per column and an assignment that changes from step to step (the
// results do not: the phase order fixes every sum, see variants/parallel_rung.hpp).
//
// Report: "does not perform very well"; no final numbers, the cluster misbehaved. We measure it.
// Expect: between Chunk and PadPart; per-column dispatch costs show at small n.
// Measured: docs/ladder.md's tables (results/sweep.csv, make sweep).

#include "variants/padpart.hpp"
#include "variants/parallel_rung.hpp"

namespace sph {

/// Fig. 8b: columns handed out one at a time to the next free thread.
struct DynamicColumns {
  static constexpr bool kNeedsColumnCounts = false;
  template <class F>
  void for_parity(int parity, int columns, F&& f) const {
#pragma omp for schedule(dynamic)
    for (int c = parity; c < columns; c += 2) f(c);
  }
  template <class F>
  void for_all(int columns, F&& f) const {
#pragma omp for schedule(dynamic)
    for (int c = 0; c < columns; ++c) f(c);
  }
};

template <class Real>
using Dynamic = ParallelNoState<Real, ContiguousLayout<PaddedParticle<Real>>, DynamicColumns>;

}  // namespace sph

SPH_RUNG_FLOAT_AND_DOUBLE(dynamic, sph::Dynamic)
