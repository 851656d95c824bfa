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
//
// It is also the worked example of README.md's "Adding a rung": one file, one registry line.

#include <cstdint>

#include "variants/nostate.hpp"

namespace sph {

/// GridGeometry's boxes, numbered along a Z-order curve.
class MortonGeometry {
 public:
  explicit MortonGeometry(float h) : columns_(h), bits_(0) {
    while ((1 << bits_) < columns_.columns()) ++bits_;
  }
  [[nodiscard]] int columns() const { return columns_.columns(); }
  [[nodiscard]] int rows() const { return columns_.rows(); }
  /// The Morton index space: every (c, r) with c, r < 2^bits, most of it empty at the edges.
  [[nodiscard]] std::size_t boxes() const { return std::size_t{1} << (2 * bits_); }
  [[nodiscard]] double box_size() const { return columns_.box_size(); }
  template <class Real>
  [[nodiscard]] int column_of(Real x) const {
    return columns_.column_of(x);
  }
  template <class Real>
  [[nodiscard]] int row_of(Real y) const {
    return columns_.row_of(y);
  }
  [[nodiscard]] std::size_t box_index(int column, int row) const {
    return spread(static_cast<std::uint32_t>(row)) | (spread(static_cast<std::uint32_t>(column)) << 1);
  }
  template <class Real>
  [[nodiscard]] std::size_t box_of(Real x, Real y) const {
    return box_index(column_of(x), row_of(y));
  }

 private:
  /// Spreads the low 16 bits of v to the even bit positions (the classic interleave by masks).
  static std::size_t spread(std::uint32_t v) {
    std::uint64_t x = v & 0xffffu;
    x = (x | (x << 8)) & 0x00ff00ffu;
    x = (x | (x << 4)) & 0x0f0f0f0fu;
    x = (x | (x << 2)) & 0x33333333u;
    x = (x | (x << 1)) & 0x55555555u;
    return static_cast<std::size_t>(x);
  }

  GridGeometry columns_;  // sizes, clamping and the epsilon argument are GridGeometry's (common/grid.hpp)
  int bits_;
};

template <class Real>
using Morton = NoStateRung<Real, MortonGeometry>;

}  // namespace sph

SPH_RUNG_FLOAT_AND_DOUBLE(morton, sph::Morton)
