// Chunk (report section VIII-A): each thread gets one contiguous block of columns.
//
// Delta against PadPart: schedule(static) with its default chunk instead of schedule(static, 1), so each
// phase's columns are split into one contiguous block per thread (about c/p columns, Fig. 8c) and threads
// meet at one boundary instead of at every column. Even and odd phases are kept, so it is race-free as
// Static is. The cost: the blocks ignore where the particles are; a dam break piles them up on the left.
//
// Report: a notable dip below PadPart (Fig. 7): the imbalance outweighs the saved communication.
// Expect: slower than PadPart while the column leans left; load imbalance shows as idle time at barriers.
// Measured: docs/ladder.md's tables (results/sweep.csv, make sweep).

#include "variants/padpart.hpp"
#include "variants/parallel_rung.hpp"

namespace sph {

/// Fig. 8c: contiguous blocks of columns, one per thread.
struct ChunkedColumns {
  static constexpr bool kNeedsColumnCounts = false;
  template <class F>
  void for_parity(int parity, int columns, F&& f) const {
#pragma omp for schedule(static)
    for (int c = parity; c < columns; c += 2) f(c);
  }
  template <class F>
  void for_all(int columns, F&& f) const {
#pragma omp for schedule(static)
    for (int c = 0; c < columns; ++c) f(c);
  }
};

template <class Real>
using Chunk = ParallelNoState<Real, ContiguousLayout<PaddedParticle<Real>>, ChunkedColumns>;

}  // namespace sph

SPH_RUNG_FLOAT_AND_DOUBLE(chunk, sph::Chunk)
