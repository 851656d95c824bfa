// SimdPar (after the report): SIMD on every core.
//
// Delta against SIMD: each pass (density, force, the integrate-and-check sweep, and the rebuild's sort,
// permutation and list build) is an OpenMP loop over chunks of particles handed out dynamically, so that a
// core that delivers less (this VM's two cores differ, and which is slower changes: results/limit_cores.json) takes
// fewer chunks and neither waits for the other at the barrier; a static split of equal halves would be capped by the
// slower core. With full lists every chunk writes only its own particles: no colouring, no atomics, and the same bits
// at 1, 2, 3 or 4 threads (tests/test_parallel.cpp). The sort's counting pass and prefix sums remain serial (O(n +
// boxes), once per rebuild).
//
// Expect: close to the machine's capacity (the sum of the cores' one-thread rates) at n >= 67,600; below
// it at 16,900, where a step is a few hundred microseconds and the barriers' cost shows.
// Measured (results/limit.csv at 3b09b9a): on 2 threads 78% of the machine's capacity at 16,900, 92% / 104% / 91%
// at 67,600 / 270,400 / 1.08e6 (capacity measured next to each timing; 104% is that measurement's noise).

#include "variants/soa_lists.hpp"

namespace sph {
using SimdPar = SoaListRung<SellTraversal, true>;
}  // namespace sph

SPH_RUNG_FLOAT_TYPE(simdpar, sph::SimdPar)
