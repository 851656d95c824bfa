// WcsphPar (ours): WcsphSimd on every core.
//
// Delta against WcsphSimd: the execution policy, Serial -> Threads (variants/simdpar.hpp, SimdPar's idea): each
// thread one contiguous range of particles, resized by its measured rate; the rebuild's sort and list build on the
// team; the wall pass on a partition of the walls of its own, resized the same way. Every pass writes only its own
// particles or walls, so the same bits at 1, 2, 3 or 4 threads.
//
// Expect: close to the machine's capacity (the sum of the cores' one-thread rates) at n >= 67,600.
// Measured: 89%, 93% and 97% of the capacity on 2 threads at 67,600, 270,400 and 1,081,600 fluid particles
// (docs/wcsph_limit.md, results/wcsph_limit.csv, make sweep-wcsph).

#include "variants/lists/wcsph_list_rung.hpp"
#include "variants/simdpar.hpp"

namespace sph {
using WcsphPar = WcsphListRung<Threads>;
}  // namespace sph

SPH_RUNG_FLOAT_TYPE(wcsphpar, sph::WcsphPar)
