// Morton (after the report: section IX, "quadtrees or Hilbert curves to bring neighboring data into
// contiguous memory locations"): NoState with its boxes numbered along a Z-order curve.
//
// Delta against NoState: box (c, r) is stored at the Morton index that interleaves the bits of c and r,
// instead of at c * rows + r. Everything else is NoState (variants/nostate.hpp): the same half-shell
// traversal by column and row, the same reshuffle, now sorting particles into Z-order. Column-major
// storage keeps a box's upper and lower neighbours adjacent but puts its right-hand neighbours a whole
// column (rows boxes) away; Z-order keeps all eight within a small, mostly cache-resident block at every
// scale, at the price of a power-of-two padded index space (256^2 slots for 199^2 boxes at h = 0.005) and a
// bit-interleave per binned particle. The traversal is unchanged; only the order of particles within a
// box can change (a reshuffle keeps the storage order of where they came from), so the results agree
// with NoState's to rounding, and are often the same bits.
//
// Report: proposed, not built. Expect: equal to NoState while the particles fit in L2 (16,900 particles are
// 600 KB); a gain only once a column of particles outgrows the cache, beyond the default sweep; the
// Cachegrind D1/LL miss rates against NoState's are the direct measure.
// Measured: docs/future.md's curves table (results/curves.csv, make bench-curves).
//
// It is also the worked example of docs/adding-a-rung.md (README.md's "Add a rung"): one file, one registry line.

#include "variants/curves/morton_grid.hpp"
#include "variants/nostate.hpp"

namespace sph {

template <class Real>
using Morton = NoStateRung<Real, MortonGeometry>;

}  // namespace sph

SPH_RUNG_FLOAT_AND_DOUBLE(morton, sph::Morton)
