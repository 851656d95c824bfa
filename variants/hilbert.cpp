// Hilbert (after the report: section IX, "quadtrees or Hilbert curves to bring neighboring data into
// contiguous memory locations"): NoState with its boxes stored along a Hilbert curve.
//
// Delta against Morton: box (c, r) is stored at its rank along a Hilbert curve (variants/curves/curve.hpp), read
// from a table built once, instead of at its Z-order interleave. Two things change. The curve: Z-order
// jumps between quadrants (box 2^k - 1 and box 2^k of a column can be half the square apart), Hilbert
// never does (consecutive boxes always share an edge), so the boxes a column's traversal touches are
// spread over fewer separate runs of memory. The index space: the ranks are dense (columns * rows boxes),
// where Morton pads to a power-of-two square (256^2 slots for 199^2 boxes at h = 0.005) whose empty slots
// the reshuffle's count and prefix sum still walk. Everything else is NoState (variants/nostate.hpp): the
// same traversal by column and row, the same reshuffle, so results agree with NoState's to rounding.
//
// Report: proposed, not built. Expect: like Morton, nothing while the grid fits the caches (16,900
// particles are 600 KB); the question is whether either curve pays once the particles outgrow the last
// level (Table I's 4 MB LL: about 110,000 particles), and Cachegrind's miss counts against NoState's are
// the direct measure.
// Measured: docs/future.md's curves table (results/curves.csv, make bench-curves).

#include "variants/curves/hilbert_grid.hpp"
#include "variants/nostate.hpp"

namespace sph {

template <class Real>
using Hilbert = NoStateRung<Real, HilbertGeometry>;

}  // namespace sph

SPH_RUNG_FLOAT_AND_DOUBLE(hilbert, sph::Hilbert)
