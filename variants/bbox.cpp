// BBox (after the report: section IX asks for less work per step; this removes work on empty space):
// NoState with a grid that covers only the particles' bounding box, refitted at every rebin.
//
// Delta against NoState: before each reshuffle, one O(n) pass finds the particles' bounding box, and the
// grid becomes ceil(width / s) x ceil(height / s) boxes of side s = h + epsilon with its origin at the
// lower-left particle, instead of floor(1 / (h + epsilon))^2 boxes over the whole unit square. The
// traversal, reshuffle and kernels are NoState's (variants/nostate.hpp); the box of a particle is
// computed in double from its offset to the origin, so the rounding budget of common/grid.hpp only has
// the float distance test left in it (< 3e-7 of the 1e-6 epsilon).
//
// What it saves: every per-box cost of a step (the counting sort's count array and prefix sum, the
// traversal's visit of each box and its four higher neighbours) scales with the number of boxes, and
// the unit-square grid has 99^2 boxes at h = 0.01 whatever the fluid occupies. Boxes of exactly h + epsilon
// are also a little tighter than 1/floor(1/(h + epsilon)) (0.05 against 0.0526 at h = 0.05), so each
// particle meets slightly fewer candidates. What it costs: the min/max pass, and a grid whose shape changes
// from step to step (the box arrays are resized, rarely reallocated).
//
// Expect: a gain on a small fluid body in a big box (dam-mm, the early dam), little once the fluid
// spreads over the whole floor; results equal to NoState's to rounding (the box order, and with it the
// summation order, differs).
// Measured: docs/ladder.md's BBox table (results/bbox.csv, make bench-bbox).

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "variants/nostate.hpp"

namespace sph {

/// Boxes of side h + kBoxEpsilon over the bounding box of the particles (clipped to the unit square, so
/// an escaped or NaN particle cannot make the grid huge; such a particle lands in an edge box, clamped as
/// in GridGeometry, and the state check reports it).
class BoundingBoxGeometry {
 public:
  explicit BoundingBoxGeometry(float h) : side_(static_cast<double>(h) + kBoxEpsilon), inverse_side_(1.0 / side_) {}

  template <class Position>
  void fit(std::size_t n, Position&& position) {
    double x_lo = 1, y_lo = 1, x_hi = 0, y_hi = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const auto [x, y] = position(i);
      // fmin/fmax ignore a NaN operand, so a NaN particle does not spoil the box.
      x_lo = std::fmin(x_lo, static_cast<double>(x)), x_hi = std::fmax(x_hi, static_cast<double>(x));
      y_lo = std::fmin(y_lo, static_cast<double>(y)), y_hi = std::fmax(y_hi, static_cast<double>(y));
    }
    x_lo = std::clamp(x_lo, 0.0, 1.0), x_hi = std::clamp(x_hi, x_lo, 1.0);
    y_lo = std::clamp(y_lo, 0.0, 1.0), y_hi = std::clamp(y_hi, y_lo, 1.0);
    x0_ = x_lo, y0_ = y_lo;
    columns_ = count_for(x_hi - x_lo);
    rows_ = count_for(y_hi - y_lo);
  }

  [[nodiscard]] int columns() const { return columns_; }
  [[nodiscard]] int rows() const { return rows_; }
  [[nodiscard]] std::size_t boxes() const { return static_cast<std::size_t>(columns_) * rows_; }
  [[nodiscard]] double box_size() const { return side_; }

  template <class Real>
  [[nodiscard]] int column_of(Real x) const {
    return clamp_index((static_cast<double>(x) - x0_) * inverse_side_, columns_);
  }
  template <class Real>
  [[nodiscard]] int row_of(Real y) const {
    return clamp_index((static_cast<double>(y) - y0_) * inverse_side_, rows_);
  }
  [[nodiscard]] std::size_t box_index(int column, int row) const {
    return static_cast<std::size_t>(column) * rows_ + static_cast<std::size_t>(row);
  }
  template <class Real>
  [[nodiscard]] std::size_t box_of(Real x, Real y) const {
    return box_index(column_of(x), row_of(y));
  }

 private:
  // Boxes needed so that [0, extent] lies in [0, count * side): floor(extent / side) + 1.
  [[nodiscard]] int count_for(double extent) const { return static_cast<int>(std::floor(extent * inverse_side_)) + 1; }

  static int clamp_index(double scaled, int count) {
    if (!(scaled >= 1)) return 0;  // NaN too
    if (scaled >= count - 1) return count - 1;
    return static_cast<int>(scaled);
  }

  double side_;
  double inverse_side_;
  double x0_ = 0, y0_ = 0;
  int columns_ = 1, rows_ = 1;
};

template <class Real>
using BBox = NoStateRung<Real, BoundingBoxGeometry>;

}  // namespace sph

SPH_RUNG_FLOAT_AND_DOUBLE(bbox, sph::BBox)
