// WorkBal's work estimate (after the report, section IX), in a header so that bench/balance.cpp can weigh the
// columns the same way; see variants/workbal.cpp for the rung's delta.
#pragma once

#include <cstddef>

#include "variants/grids/box_pairs.hpp"
#include "variants/loadbal.hpp"

namespace sph {

/// Column c's work in the half-shell traversal: its candidate pair tests, n (n - 1) / 2 within each box and
/// n times the particles of the box's higher neighbours, plus one per particle for its own terms.
template <class Grid, class Boxes>
std::size_t column_work(const Grid& grid, const Boxes& boxes, int c) {
  std::size_t work = 0;
  for (int r = 0; r < grid.rows(); ++r) {
    const std::size_t n = boxes.count(grid.box_index(c, r));
    if (n == 0) continue;
    std::size_t others = 0;
    for_each_higher_neighbour(grid, c, r, [&](std::size_t q) { others += boxes.count(q); });
    work += n + n * (n - 1) / 2 + n * others;
  }
  return work;
}

/// LoadBal's column ranges, planned from the columns' work instead of their particle counts.
struct WorkBalancedColumnRanges : BalancedColumnRanges {
  template <class Layout, class Grid>
  static std::size_t column_weight(Layout& layout, const Grid& grid, int c) {
    return column_work(grid, layout.view(), c);
  }
};

}  // namespace sph
