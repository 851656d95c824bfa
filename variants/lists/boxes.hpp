// The list family's boxes (variants/lists/): the grid of boxes of side >= R = h (1 + skin) that a rebuild sorts
// the particles by, and the order it numbers them in. The order is a rung's choice: a Z-order curve (SoA ..
// SimdPar), or row by row (Rows, variants/rows.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "common/grid.hpp"
#include "variants/curves/curve.hpp"

namespace sph {

/// How the family numbers its boxes, and so sorts its particles: along a Z-order curve (SoA .. SimdPar), or
/// row by row (Rows: a particle's neighbours then lie in three runs of memory one box row apart, a window of
/// three box rows that stays in one core's cache however many rows there are).
enum class BoxOrder { z_order, rows };

/// Boxes of side >= R numbered densely, 0 .. columns * rows - 1, in the given order: along the Z-order curve from
/// a table computed once per grid (no power-of-two padding, unlike the Morton rung's index space), or row by row
/// as arithmetic, row * columns + column, with no table: the rebuild looks a rank up for every particle and for
/// every box's 3 x 3 neighbours, and a table indexed column by column, read along rows, is a cache miss per
/// lookup once the passes have evicted it (a development run: the sort's rank pass took 4.4 ns per particle).
class BoxRanks {
 public:
  explicit BoxRanks(float radius, BoxOrder order = BoxOrder::z_order)
      : grid_(radius),
        order_(order),
        rank_(order == BoxOrder::rows ? std::vector<std::uint32_t>{}
                                      : rank_along_curve(grid_.columns(), grid_.rows(), morton_cell)) {}
  [[nodiscard]] int columns() const { return grid_.columns(); }
  [[nodiscard]] std::size_t boxes() const {
    return static_cast<std::size_t>(grid_.columns()) * static_cast<std::size_t>(grid_.rows());
  }
  [[nodiscard]] int column_of(float x) const { return grid_.column_of(x); }
  [[nodiscard]] std::uint32_t rank(int column, int row) const {
    if (order_ == BoxOrder::rows)
      return static_cast<std::uint32_t>(row) * static_cast<std::uint32_t>(grid_.columns()) +
             static_cast<std::uint32_t>(column);
    return rank_[static_cast<std::size_t>(column) * grid_.columns() + static_cast<std::size_t>(row)];
  }
  [[nodiscard]] std::size_t bytes() const { return rank_.size() * sizeof(std::uint32_t); }

 private:
  GridGeometry grid_;  // sizes, clamping and the rounding budget (common/grid.hpp)
  BoxOrder order_;
  std::vector<std::uint32_t> rank_;  // Z-order: column * rows + row -> rank along the curve (rows: empty)
};

}  // namespace sph
