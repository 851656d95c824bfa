// The grid of boxes over the unit square that binned rungs (and the O(n) reference) use (report IV).
//
// Boxes are numbered column-major, i = column * rows + row (report Eq. 2): the starter generates particles
// x-major, and the report found row-major numbering drifted further from the reference.
//
// Box size. A pair within h must lie in the same or in adjacent boxes, so boxes must be at least h wide
// after rounding (report IV-B). The grid has columns = floor(1 / (h + epsilon)) boxes per axis, of side
// 1/columns >= h + epsilon, and a particle's column is floor(x * columns) in float. Rounding budget,
// in units of length, for a pair that the float test r2 < h2 accepts:
//   - x * columns rounds by at most half an ulp of a number <= columns, i.e. <= 2^-24 * columns box
//     widths = 2^-24 (6e-8) in length, for each of the two particles: 1.2e-7;
//   - dx = x_i - x_j and r2 = dx^2 + dy^2 < h2 in float accept true distances up to h (1 + ~2^-22): < 3e-8
//     for h <= 0.1, < 3e-7 for h <= 1.
// So a true gap of up to h + ~4e-7 must never span two box boundaries. epsilon = 1e-6 covers that
// with a margin of more than 2x at every h <= 1, and costs nothing measurable (at h = 0.05 the grid has
// 19 instead of 20 columns either way, since 1/0.05 is exactly 20).
// Clamping. Positions of exactly 1.0 occur (column = columns), and the starter's corner defect leaves
// particles ~1e-6 outside the square; box indices are clamped to the grid. Clamping is monotone and never
// separates two positions by more boxes than before, so neighbours stay adjacent.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace sph {

inline constexpr double kBoxEpsilon = 1e-6;

class GridGeometry {
 public:
  /// Boxes of side >= h (1 + margin) + epsilon. Margin 0 is every binned rung's grid; Evict
  /// (variants/evict.hpp) asks for wider boxes, so particles may wander margin h / 2 out of theirs.
  /// h (1 + 0) is h exactly in double, so margin 0 gives the grid this class always gave.
  explicit GridGeometry(float h, double margin = 0)
      : per_axis_(
            std::max(1, static_cast<int>(std::floor(1.0 / (static_cast<double>(h) * (1.0 + margin) + kBoxEpsilon))))),
        scale_(static_cast<float>(per_axis_)) {}

  [[nodiscard]] int columns() const { return per_axis_; }
  [[nodiscard]] int rows() const { return per_axis_; }
  [[nodiscard]] std::size_t boxes() const { return static_cast<std::size_t>(per_axis_) * per_axis_; }
  [[nodiscard]] double box_size() const { return 1.0 / per_axis_; }

  template <class Real>
  [[nodiscard]] int column_of(Real x) const {
    return clamp_index(static_cast<float>(x) * scale_);
  }
  template <class Real>
  [[nodiscard]] int row_of(Real y) const {
    return clamp_index(static_cast<float>(y) * scale_);
  }
  [[nodiscard]] std::size_t box_index(int column, int row) const {
    return static_cast<std::size_t>(column) * per_axis_ + static_cast<std::size_t>(row);
  }
  template <class Real>
  [[nodiscard]] std::size_t box_of(Real x, Real y) const {
    return box_index(column_of(x), row_of(y));
  }

 private:
  [[nodiscard]] int clamp_index(float scaled) const {
    // NaN compares false everywhere and lands in box 0; the state check reports it after the step.
    if (!(scaled >= 1)) return 0;
    if (scaled >= static_cast<float>(per_axis_ - 1)) return per_axis_ - 1;
    return static_cast<int>(scaled);
  }

  int per_axis_;
  float scale_;
};

/// GridGeometry's boxes stored in another order (Morton's, Hilbert's): sizes, clamping and the epsilon
/// argument are GridGeometry's; the derived class numbers the boxes (boxes, box_index, box_of).
class RenumberedGrid {
 public:
  explicit RenumberedGrid(float h) : columns_(h) {}
  [[nodiscard]] int columns() const { return columns_.columns(); }
  [[nodiscard]] int rows() const { return columns_.rows(); }
  [[nodiscard]] double box_size() const { return columns_.box_size(); }
  template <class Real>
  [[nodiscard]] int column_of(Real x) const {
    return columns_.column_of(x);
  }
  template <class Real>
  [[nodiscard]] int row_of(Real y) const {
    return columns_.row_of(y);
  }

 protected:
  GridGeometry columns_;
};

}  // namespace sph
