// SimdPar (after the report): SIMD on every core.
//
// Delta against SIMD: every pass runs on the threads of one team. The step's passes (density, force, the
// integrate-and-check sweep) give each thread one contiguous range, resized before each force pass in proportion
// to the rate each thread measured, so that a core that delivers less (this VM's two cores differ, and which is
// slower changes: results/limit_cores.json) gets less and neither waits for the other at the barrier; a fixed split
// of equal halves would be capped by the slower core. The rebuild (the counting sort with per-thread histograms,
// the permutation, the list build) follows the same ranges, each core rebuilding what it last wrote (equal static
// blocks until 779e1bf). With full lists
// every thread writes only its own particles: no colouring, no atomics, and the same bits at 1, 2, 3 or 4 threads
// (tests/test_parallel.cpp).
//
// Expect: close to the machine's capacity (the sum of the cores' one-thread rates) at n >= 67,600; below
// it at 16,900, where a step is a few hundred microseconds and the barriers' cost shows.
// Measured (results/limit.csv at 9593836): on 2 threads 80% of the machine's capacity at 16,900, 91% / 100% / 110%
// at 67,600 / 270,400 / 1.08e6 (capacity measured next to each timing; at b39e716 73% and 87% / 93% / 98%; at 1984d71,
// before the rebuild followed the partition, 77% and 85% / 100% / 145%, the last because its one-thread point ran slow;
// at b164c7e 65% and 84% / 101% / 103%: the reading moves with the machine); side by side with 8b7a341's code,
// results/limit_ab/ (docs/limit.md).

#include "variants/soa_lists.hpp"

namespace sph {
using SimdPar = SoaListRung<SellTraversal, true>;
}  // namespace sph

SPH_RUNG_FLOAT_TYPE(simdpar, sph::SimdPar)
