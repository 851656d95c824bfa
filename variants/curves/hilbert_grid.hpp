// GridGeometry's boxes numbered by their rank along a Hilbert curve: the box numbering of the Hilbert rung
// (variants/hilbert.cpp), and with the traversal along the curve too, HilbertWalk's (variants/hilbertwalk.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "common/grid.hpp"
#include "variants/curves/curve.hpp"
#include "variants/grids/box_pairs.hpp"

namespace sph {

/// GridGeometry's columns and rows, stored in Hilbert order: box (c, r) has index rank[c * rows + r], its
/// position along the curve among the grid's boxes (dense, 0 .. columns * rows - 1). The ranks are
/// computed once, in the constructor; a box index is then one table read (4 bytes per box: 160 KB at
/// h = 0.005, 2.5 MB at h = 0.00125), where Morton's interleave is a few shifts and masks.
class HilbertGeometry : public RenumberedGrid {
 public:
  explicit HilbertGeometry(float h)
      : RenumberedGrid(h), rank_(rank_along_curve(columns_.columns(), columns_.rows(), hilbert_cell)) {}
  [[nodiscard]] std::size_t boxes() const { return rank_.size(); }
  [[nodiscard]] std::size_t box_index(int column, int row) const { return rank_[columns_.box_index(column, row)]; }
  template <class Real>
  [[nodiscard]] std::size_t box_of(Real x, Real y) const {
    return box_index(column_of(x), row_of(y));
  }

 private:
  std::vector<std::uint32_t> rank_;
};

/// HilbertGeometry whose pair passes visit the boxes in curve order (rank 0, 1, ...), each with its half-shell
/// (variants/grids/box_pairs.hpp, visit_box), instead of column by column: the serial passes (visit_all) call
/// visit_pairs. The candidate pairs are the same; only the order in which boxes are met changes.
class HilbertWalkGeometry : public HilbertGeometry {
 public:
  explicit HilbertWalkGeometry(float h) : HilbertGeometry(h), cells_(boxes()) {
    for (int c = 0; c < columns(); ++c)
      for (int r = 0; r < rows(); ++r) cells_[box_index(c, r)] = {c, r};
  }

  template <class Boxes, class Self, class Pair>
  void visit_pairs(const Boxes& boxes, Self&& self, Pair&& pair) const {
    for (const auto& [c, r] : cells_) visit_box(*this, boxes, c, r, self, pair);
  }

 private:
  std::vector<std::pair<int, int>> cells_;  // rank -> (column, row)
};

}  // namespace sph
