// Space-filling curves over a grid of boxes: the Z-order (Morton) and Hilbert orders, and the dense rank
// of every box along one of them; and the plain row-by-row order they are compared against.
//
// A curve of order `bits` visits every cell of the 2^bits x 2^bits square once; position d along it
// decodes to a cell (column, row). A grid of columns x rows boxes sits in the smallest such square, and
// its boxes' ranks along the curve (0 .. columns * rows - 1, skipping the square's cells outside the
// grid) number them densely: no empty padded slots, unlike the Morton rung's raw interleaved index.
//
// The two curves differ in what "near on the curve" means. Z-order jumps: consecutive positions can be
// far apart in space (from the top of one quadrant to the bottom of the next). Hilbert never jumps:
// consecutive positions are always edge-adjacent cells, so a run of boxes in memory is always a
// connected patch of the square (tests/test_curve.cpp checks both properties).
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace sph {

/// The cell at position d of the Z-order curve: the bits of d alternate row (even) and column (odd).
inline std::pair<std::uint32_t, std::uint32_t> morton_cell(int bits, std::uint64_t d) {
  std::uint32_t column = 0, row = 0;
  for (int b = 0; b < bits; ++b) {
    row |= static_cast<std::uint32_t>((d >> (2 * b)) & 1) << b;
    column |= static_cast<std::uint32_t>((d >> (2 * b + 1)) & 1) << b;
  }
  return {column, row};
}

/// The cell at position d of the Hilbert curve of order `bits`, starting at cell (0, 0) and ending at
/// (2^bits - 1, 0). Built from the finest level up: at each level the two bits of d pick the quadrant
/// (in the order lower-left, upper-left, upper-right, lower-right), and the cell found so far inside the
/// quadrant is reflected so that the sub-curves join end to start (transposed in the first quadrant,
/// anti-transposed in the last).
inline std::pair<std::uint32_t, std::uint32_t> hilbert_cell(int bits, std::uint64_t d) {
  std::uint32_t column = 0, row = 0;
  for (int level = 0; level < bits; ++level, d >>= 2) {
    const std::uint32_t side = std::uint32_t{1} << level;  // cells per axis of the quadrant at this level
    const std::uint32_t right = static_cast<std::uint32_t>((d >> 1) & 1);
    const std::uint32_t upper = static_cast<std::uint32_t>((d ^ right) & 1);
    if (upper == 0) {
      if (right == 1) column = side - 1 - column, row = side - 1 - row;
      std::swap(column, row);
    }
    column += side * right;
    row += side * upper;
  }
  return {column, row};
}

/// The smallest order whose square covers `cells` cells per axis.
inline int curve_order(int cells) {
  int bits = 0;
  while ((1 << bits) < cells) ++bits;
  return bits;
}

/// rank[column * rows + row]: the box's position along the curve among the grid's boxes. cell(bits, d) is
/// morton_cell or hilbert_cell.
template <class Cell>
std::vector<std::uint32_t> rank_along_curve(int columns, int rows, Cell&& cell) {
  const int bits = curve_order(columns > rows ? columns : rows);
  std::vector<std::uint32_t> rank(static_cast<std::size_t>(columns) * static_cast<std::size_t>(rows), 0);
  std::uint32_t next = 0;
  for (std::uint64_t d = 0; d < (std::uint64_t{1} << (2 * bits)); ++d) {
    const auto [c, r] = cell(bits, d);
    if (c < static_cast<std::uint32_t>(columns) && r < static_cast<std::uint32_t>(rows))
      rank[static_cast<std::size_t>(c) * rows + r] = next++;
  }
  return rank;
}

}  // namespace sph
