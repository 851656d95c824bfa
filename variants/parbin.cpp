// ParBin (after the report: section VI names "parallelizing the state checking function" and "further
// thread-based parallelization" as what NoState's two grids make possible): LoadBal with the rebin and
// the state check run in parallel too.
//
// Delta against LoadBal: the two loops the report's parallel rungs leave on one thread, whose share of
// NoState's step bounds every report rung's 2-core speedup (plots/phases.png, docs/ladder.md):
//   - rebin: a parallel stable counting sort. Each thread counts the boxes of its contiguous slice of the
//     old grid into its own histogram; the threads then scan disjoint ranges of boxes to turn the
//     histograms into per-thread start slots (two-level prefix sum); each thread scatters its slice. Slot
//     order within a box is thread 0's particles first, then thread 1's, each in storage order: exactly the
//     serial reshuffle's order, so the results are the other parallel rungs' bits, at any thread count.
//   - check: each thread checks its slice; the failure with the smallest storage index wins, which is the
//     one the serial check would have reported.
// The cost: a boxes x threads histogram, zeroed every step (boxes ~ 2.3 n at these sizes).
//
// Report: not built. Expect: closer to the 2-core bound than LoadBal at n >= 16,900; the even/odd
// column order's cache penalty at one thread (Static's) remains.
// Measured: docs/ladder.md's tables (results/sweep.csv, make sweep). Why the parallel rebin gains little: at
// 2.3 boxes per particle, zeroing and scanning the boxes x threads histogram costs about as much as the sort.

#include <omp.h>

#include "variants/loadbal.hpp"
#include "variants/padpart.hpp"
#include "variants/parallel_rung.hpp"

namespace sph {

/// ContiguousLayout with a parallel reshuffle and a parallel state check.
template <class P>
class ParallelRebinLayout : public ContiguousLayout<P> {
  using Base = ContiguousLayout<P>;
  using Base::current_;
  using Base::next_;

 public:
  template <class Grid>
  void reshuffle(const Grid& grid) {
    const std::size_t n = current_.particles.size();
    const std::size_t boxes = grid.boxes();
    const int threads = omp_get_max_threads();
    next_.resize(n, boxes);
    slots_.resize(static_cast<std::size_t>(threads) * boxes);
    box_of_.resize(n);
    totals_.assign(static_cast<std::size_t>(threads) + 1, 0);
#pragma omp parallel num_threads(threads)
    {
      const int team = omp_get_num_threads();
      const int t = omp_get_thread_num();
      const std::size_t lo = n * t / team, hi = n * (t + 1) / team;                  // my particles
      const std::size_t box_lo = boxes * t / team, box_hi = boxes * (t + 1) / team;  // my boxes
      std::uint32_t* mine = slots_.data() + static_cast<std::size_t>(t) * boxes;
      std::fill(mine, mine + boxes, 0u);
      for (std::size_t k = lo; k < hi; ++k) {
        const auto b = static_cast<std::uint32_t>(grid.box_of(current_.particles[k].x, current_.particles[k].y));
        box_of_[k] = b;
        ++mine[b];
      }
#pragma omp barrier
      std::uint32_t total = 0;
      for (std::size_t b = box_lo; b < box_hi; ++b)
        for (int u = 0; u < team; ++u) total += slots_[static_cast<std::size_t>(u) * boxes + b];
      totals_[t + 1] = total;
#pragma omp barrier
#pragma omp single
      for (int u = 0; u < team; ++u) totals_[u + 1] += totals_[u];
      std::uint32_t running = totals_[t];
      for (std::size_t b = box_lo; b < box_hi; ++b) {
        next_.box_start[b] = running;
        for (int u = 0; u < team; ++u) {
          std::uint32_t& slot = slots_[static_cast<std::size_t>(u) * boxes + b];
          const std::uint32_t count = slot;
          slot = running;  // thread u's first slot in box b
          running += count;
        }
      }
#pragma omp barrier
      for (std::size_t k = lo; k < hi; ++k) {
        const std::uint32_t slot = mine[box_of_[k]]++;
        next_.particles[slot] = current_.particles[k];
        next_.ids[slot] = current_.ids[k];
      }
    }
    next_.box_start[boxes] = static_cast<std::uint32_t>(n);
    std::swap(current_, next_);
  }

  std::optional<CheckFailure> first_failure(const CheckLimits& limits) const {
    const std::size_t n = current_.particles.size();
    std::optional<CheckFailure> first;
    std::size_t first_at = n;
#pragma omp parallel
    {
      const int team = omp_get_num_threads();
      const int t = omp_get_thread_num();
      const std::size_t lo = n * t / team, hi = n * (t + 1) / team;
      for (std::size_t k = lo; k < hi; ++k) {
        if (auto failure = check_struct_particle(current_.ids[k], current_.particles[k], limits)) {
#pragma omp critical(sph_parbin_check)
          if (k < first_at) first_at = k, first = std::move(failure);
          break;
        }
      }
    }
    return first;
  }

 private:
  std::vector<std::uint32_t> slots_;   // threads x boxes: counts, then each thread's next slot per box
  std::vector<std::uint32_t> box_of_;  // n: the box of each old slot, computed once
  std::vector<std::uint32_t> totals_;  // threads + 1: particles in each thread's box range, then prefix
};

template <class Real>
using ParBin = ParallelNoState<Real, ParallelRebinLayout<PaddedParticle<Real>>, BalancedColumnRanges>;

}  // namespace sph

SPH_RUNG_FLOAT_AND_DOUBLE(parbin, sph::ParBin)
