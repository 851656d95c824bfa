// IdOrder's idea (variants/idorder.cpp): every particle's list sorted by its neighbours' original indices before it
// is laid out, so that a particle's sums add the same terms in the same order however the particles are arranged in
// memory. A policy of the SELL traversal (SellTraversal<ByIdentity>, variants/lists/sell.hpp); the MPI rung
// (variants/mpi.cpp), whose slabs hold the particles in another order, uses it too.
#pragma once

#include <cstddef>
#include <cstdint>

#include "variants/lists/candidates.hpp"

namespace sph {

/// Sorts every particle's run by its neighbours' original indices (insertion sort: runs are a few to a few dozen
/// entries), on the policy's team.
struct ByIdentity {
  template <class Exec>
  static void arrange(ChunkedRuns& runs, const std::uint32_t* ids, std::size_t n, std::size_t chunk) {
    Exec::region(Exec::team(), [&] {
      Exec::for_chunks(n, chunk, [&](std::size_t lo, std::size_t hi) {
        for (std::size_t s = lo; s < hi; ++s) {
          std::uint32_t* run = runs.run(s);
          for (std::int32_t k = 1; k < runs.length[s]; ++k) {
            const std::uint32_t t = run[k];
            std::int32_t m = k;
            for (; m > 0 && ids[run[m - 1]] > ids[t]; --m) run[m] = run[m - 1];
            run[m] = t;
          }
        }
      });
    });
  }
};

}  // namespace sph
