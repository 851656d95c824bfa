// SimdPar (after the report): SIMD on every core.
//
// Delta against SIMD: the execution policy, Serial -> Threads (variants/simdpar.hpp, SimdPar's idea). Every pass
// runs on the threads of one team. The step's passes (density, force, the integrate-and-check sweep) give each
// thread one contiguous range, resized before each force pass in proportion to the rate each thread measured, so
// that a core that delivers less gets less and neither waits for the other at the barrier; a fixed split of equal
// halves would be capped by the slower core. The rebuild (the counting sort with per-thread histograms, the
// permutation, the list build) follows the same ranges, each core rebuilding what it last wrote. With full lists
// every thread writes only its own particles: no colouring, no atomics, and the same bits at 1, 2, 3 or 4 threads
// (tests/test_parallel.cpp).
//
// Expect: close to the machine's capacity (the sum of the cores' one-thread rates) at n >= 67,600; below it at
// 16,900, where a step is a few hundred microseconds and the barriers' cost shows.
// Measured: docs/limit.md's tables (results/limit.csv, make sweep SWEEP=large), "% of capacity" per size.

#include "variants/simdpar.hpp"

#include "variants/lists/list_rung.hpp"
#include "variants/lists/sell.hpp"

namespace sph {
using SimdPar = ListRung<SellTraversal<MemoryOrder>, Threads>;
}  // namespace sph

SPH_RUNG_FLOAT_TYPE(simdpar, sph::SimdPar)
