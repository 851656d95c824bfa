// NoState (report section VI): no state vector after the first grid; two grids, swapped every step.
//
// Delta against BinnedLF: the grid is the state. After the first build from the initial state, every step
// reshuffles the particles from the current grid into the other one (a counting sort: counting pass,
// offsets, scatter with incremented end pointers, each particle_t moved whole with its original index),
// swaps the two, then computes forces and integrates in place. The state check and the frames read the
// grid, naming particles by their carried index. The copy into and out of the state vector each step is
// gone; one grid-to-grid copy remains. This is the serial baseline of the parallel ladder.
//
// Report: slightly behind BinnedLF, "much to our surprise", attributed to noise (Fig. 4); the copy saved
// was judged negligible.
// Expect: a little faster than BinnedLF (one copy per step instead of two, no scattered state writes).
// Measured: docs/ladder.md's tables (results/sweep.csv, make sweep).

#include "variants/nostate.hpp"

namespace sph {
template <class Real>
using NoState = NoStateRung<Real>;
}  // namespace sph

SPH_RUNG_FLOAT_AND_DOUBLE(nostate, sph::NoState)
