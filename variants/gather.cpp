// Gather (after the report): SoA with full lists and gathered sums.
//
// Delta against SoA: every particle's list holds all of its neighbours (each pair is listed twice, once
// under each particle), and a particle's density and acceleration are summed from its own list into
// registers and stored once: no writes to neighbours. Twice the pair arithmetic of the half lists; in
// exchange the inner loop has no scattered read-modify-writes, no dependence between iterations of the
// outer loop (so it can run on threads with no colouring, and vectorise), and the same bits at any
// thread count by construction. Each pair is evaluated with particle i as the outer particle, so a pair
// force is not exactly antisymmetric any more (the shared kernel divides by rho_i first): validated by
// the naive gate like the other rungs that keep the starter's arithmetic.
//
// Expect: serial, slower than SoA or equal (twice the kernels, fewer stores); the base that SIMD vectorises.
// Measured: docs/limit.md's tables (results/limit.csv, make sweep SWEEP=large).

#include "variants/lists/full_lists.hpp"
#include "variants/lists/list_rung.hpp"
#include "variants/lists/serial.hpp"

namespace sph {
using Gather = ListRung<FullListTraversal, Serial>;
}  // namespace sph

SPH_RUNG_FLOAT_TYPE(gather, sph::Gather)
