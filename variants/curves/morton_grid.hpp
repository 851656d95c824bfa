// GridGeometry's boxes numbered along a Z-order (Morton) curve: the box numbering of the Morton rung
// (variants/morton.cpp).
#pragma once

#include <cstddef>
#include <cstdint>

#include "common/grid.hpp"

namespace sph {

/// GridGeometry's boxes, numbered along a Z-order curve.
class MortonGeometry : public RenumberedGrid {
 public:
  explicit MortonGeometry(float h) : RenumberedGrid(h), bits_(0) {
    while ((1 << bits_) < columns_.columns()) ++bits_;
  }
  /// The Morton index space: every (c, r) with c, r < 2^bits, most of it empty at the edges.
  [[nodiscard]] std::size_t boxes() const { return std::size_t{1} << (2 * bits_); }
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

  int bits_;
};

}  // namespace sph
