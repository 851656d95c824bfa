// SoA (after the report): Verlet's lists over a structure of arrays in float, sorted along a Z-order curve.
//
// Delta against Verlet: the 36-byte particle records become nine float streams (x, y, vx, vy, vxh, vyh, ax,
// ay, rho; variants/lists/particles.hpp), and a rebuild sorts the particles by box along a Z-order curve
// (boxes of side R ranked along the curve, a stable counting sort) instead of column-major, so that a
// list's neighbours are near its particle in memory at every scale. The lists are still half lists (each
// pair once, both particles updated) walked with the shared kernels, and the step's last pass integrates,
// measures displacements and filters the state check in one sweep over the streams.
//
// Why: the density pass reads only x, y (8 of 36 bytes) and the force pass 20 of 36; records drag the
// rest through the cache with them. Z-order keeps the 3 x 3 boxes of a list within a few cache lines'
// reach once the particles outgrow L2 (about 70,000 at 36 bytes).
// Expect: little change at 16,900 (all in L2), a gain from 67,600 on, growing to 1e6.
// Measured: docs/limit.md's tables (results/limit.csv, make sweep SWEEP=large).

#include "variants/lists/half_lists.hpp"
#include "variants/lists/list_rung.hpp"
#include "variants/lists/serial.hpp"

namespace sph {
using SoA = ListRung<HalfListTraversal, Serial>;
}  // namespace sph

SPH_RUNG_FLOAT_TYPE(soa, sph::SoA)
