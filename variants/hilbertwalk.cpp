// HilbertWalk (after the report: section IX, what a Hilbert curve needs before it can pay): Hilbert with the
// pair loops walking the curve too.
//
// Delta against Hilbert: the density and force passes visit the boxes in their order along the curve
// (rank 0, 1, 2, ... in memory order), each box with its usual half-shell (itself and its neighbours of
// higher column-major position, variants/grids/box_pairs.hpp's visit_box), instead of column by column. The
// storage, the reshuffle and the set of candidate pairs are Hilbert's; every pair is still met once, in
// another order, so the results agree with NoState's to rounding.
//
// Why: Hilbert and Morton keep NoState's column-by-column traversal, so their walk hops across the curve's
// memory and loses to NoState's streaming column-major order (docs/future.md, "Curves past the caches").
// Walking the curve makes consecutive boxes adjacent in memory again, and the pair loops' working set a
// compact patch of the square rather than two whole columns. Report: not built (its section IX asks for the
// curve; the traversal is ours). Expect: Hilbert's losses at large n mostly recovered; whether it beats
// NoState depends on whether a patch's neighbours (the higher neighbours of a box can sit far along the curve
// at a quadrant's edge) cost less than NoState's two streamed columns.
// Measured: docs/future.md's curves table (results/curves.csv, make bench-curves).

#include "variants/curves/hilbert_grid.hpp"
#include "variants/nostate.hpp"

namespace sph {

template <class Real>
using HilbertWalk = NoStateRung<Real, HilbertWalkGeometry>;

}  // namespace sph

SPH_RUNG_FLOAT_AND_DOUBLE(hilbertwalk, sph::HilbertWalk)
