// SIMD (after the report): Gather's full lists vectorised with Google Highway.
//
// Delta against Gather: the lists are stored in slices of 16 consecutive particles, column by column
// (sliced ELLPACK, variants/lists/simd_kernels.hpp; 16-bit offsets from the slice's first slot where they fit), so that
// a vector of particles takes its k-th neighbours' (x, y, vx, vy) records with one load each; the pair kernels run 16
// particles at a time on AVX-512 (8 on AVX2), chosen at run time. The list build tests a box's candidates a vector at a
// time (the same lists as Gather's scalar build, in the same order). The arithmetic changes: float square root, one
// division where the starter has two, the poly6 scale applied once to the sum, fused multiply-adds. So this rung is not
// Naive to rounding but validated against the double-precision reference (the f64 gate: density 1e-5,
// acceleration 1e-4 relative), and its place on the work-precision diagram says whether that costs
// accuracy measurably (README).
//
// Expect: the pair passes 4-8x faster than Gather's; integrate and the rebuild unchanged, so they become
// the larger share of the step.
// Measured: docs/limit.md's tables (results/limit.csv, make sweep SWEEP=large); its errors on the work-precision
// diagram, docs/accuracy.md (results/accuracy_limit_t0.03.csv).

#include "variants/lists/list_rung.hpp"
#include "variants/lists/sell.hpp"
#include "variants/lists/serial.hpp"

namespace sph {
using Simd = ListRung<SellTraversal<MemoryOrder>, Serial>;
}  // namespace sph

SPH_RUNG_FLOAT_TYPE(simd, sph::Simd)
