// WcsphSimd (ours): the second physics model on the list family's machinery, one core.
//
// Delta against WCSPH: the cell grid rebuilt every step becomes Rows' lists (variants/rows.cpp): particles sorted
// box row by box row at a rebuild, full lists within R = 2h + skin h in sliced ELLPACK, rebuilt when a particle has
// moved skin h / 2, walked by a Highway kernel that sums momentum, continuity and diffusion in one pass
// (variants/lists/wcsph_kernels.cpp) over two 16-byte records a particle, written once a step by the equation of
// state's pass; the walls are kept apart from the fluid, with lists of their own (variants/lists/wcsph_list_rung.hpp).
// Float, with estimates refined by a Newton step and fused multiply-adds: validated by the wcsph gate against the
// model's double reference (common/validate.hpp), within 1e-4 of each particle's pair-term scale.
//
// Expect: the step's cost in the one fluid pass, about 24 neighbours a particle and some 30 list slots with the
// skin; the reference's 3 x 3 cells of side 2h test about 3x as many candidates and in scalar.
// Measured: 36.6, 36.3 and 34.5 M particle-steps/s at 67,600, 270,400 and 1,081,600 fluid particles, one thread,
// 9.4-12.5x WCSPH; 81% of a step in the fluid pass at 0.6 ns per list slot (docs/wcsph_limit.md,
// results/wcsph_limit.csv, make sweep-wcsph).

#include "variants/lists/serial.hpp"
#include "variants/lists/wcsph_list_rung.hpp"

namespace sph {
using WcsphSimd = WcsphListRung<Serial>;
}  // namespace sph

SPH_RUNG_FLOAT_TYPE(wcsphsimd, sph::WcsphSimd)
