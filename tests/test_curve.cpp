// The space-filling curves (variants/curves/curve.hpp) and the box-size option (--box-scale): the Hilbert curve is
// a path of edge-adjacent cells and Z-order is not (so the adjacency check can fail), every grid's ranks
// are a permutation in curve order, and a scaled box side reaches the rungs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <set>

#include "common/params.hpp"
#include "support.hpp"
#include "variants/curves/curve.hpp"
#include "variants/curves/hilbert_grid.hpp"
#include "variants/curves/morton_grid.hpp"

namespace sph::test {
namespace {

using Cell = std::pair<std::uint32_t, std::uint32_t>;

std::vector<Cell> walk(int bits, Cell (*cell)(int, std::uint64_t)) {
  std::vector<Cell> cells;
  for (std::uint64_t d = 0; d < (std::uint64_t{1} << (2 * bits)); ++d) cells.push_back(cell(bits, d));
  return cells;
}

int jumps(const std::vector<Cell>& cells) {  // consecutive cells that do not share an edge
  int count = 0;
  for (std::size_t k = 1; k < cells.size(); ++k) {
    const long dc = std::labs(static_cast<long>(cells[k].first) - static_cast<long>(cells[k - 1].first));
    const long dr = std::labs(static_cast<long>(cells[k].second) - static_cast<long>(cells[k - 1].second));
    if (dc + dr != 1) ++count;
  }
  return count;
}

TEST(Curve, HilbertVisitsEveryCellOnceThroughEdgeAdjacentSteps) {
  for (int bits = 0; bits <= 7; ++bits) {
    const std::vector<Cell> cells = walk(bits, hilbert_cell);
    const std::set<Cell> distinct(cells.begin(), cells.end());
    const std::uint32_t side = std::uint32_t{1} << bits;
    EXPECT_EQ(distinct.size(), cells.size()) << "order " << bits;
    EXPECT_TRUE(std::all_of(cells.begin(), cells.end(), [&](Cell c) { return c.first < side && c.second < side; }));
    EXPECT_EQ(jumps(cells), 0) << "order " << bits;
    EXPECT_EQ(cells.front(), (Cell{0, 0}));
    EXPECT_EQ(cells.back(), (Cell{side - 1, 0})) << "order " << bits;
  }
}

TEST(Curve, ZOrderVisitsEveryCellOnceButJumps) {
  // The negative control of the adjacency count: Z-order is a bijection too, and jumps between quadrants.
  const std::vector<Cell> cells = walk(4, morton_cell);
  EXPECT_EQ(std::set<Cell>(cells.begin(), cells.end()).size(), cells.size());
  EXPECT_GT(jumps(cells), 50);
  // Position 2 of order 1 is the upper-right cell after the upper-left (row bit even, column bit odd).
  EXPECT_EQ(morton_cell(1, 1), (Cell{0, 1}));
  EXPECT_EQ(morton_cell(1, 2), (Cell{1, 0}));
}

TEST(Curve, RanksNumberAnyGridDenselyInCurveOrder) {
  for (auto [columns, rows] : std::vector<std::pair<int, int>>{{1, 1}, {5, 3}, {3, 5}, {8, 8}, {9, 9}, {199, 199}}) {
    const std::vector<std::uint32_t> rank = rank_along_curve(columns, rows, hilbert_cell);
    std::vector<std::uint32_t> sorted = rank;
    std::sort(sorted.begin(), sorted.end());
    for (std::size_t k = 0; k < sorted.size(); ++k) ASSERT_EQ(sorted[k], k) << columns << " x " << rows;
    // Curve order: a cell's rank is below every cell the curve reaches later.
    const int bits = curve_order(std::max(columns, rows));
    std::uint32_t previous = 0;
    bool first = true;
    for (std::uint64_t d = 0; d < (std::uint64_t{1} << (2 * bits)); ++d) {
      const auto [c, r] = hilbert_cell(bits, d);
      if (c >= static_cast<std::uint32_t>(columns) || r >= static_cast<std::uint32_t>(rows)) continue;
      const std::uint32_t now = rank[static_cast<std::size_t>(c) * rows + r];
      if (!first) {
        ASSERT_EQ(now, previous + 1);
      }
      previous = now, first = false;
    }
  }
}

TEST(Curve, HilbertGeometryIsDenseWhereMortonPads) {
  const HilbertGeometry hilbert(0.005f);
  const MortonGeometry morton(0.005f);
  EXPECT_EQ(hilbert.columns(), 199);
  EXPECT_EQ(hilbert.boxes(), 199u * 199u);
  EXPECT_EQ(morton.boxes(), 256u * 256u);
  std::set<std::size_t> seen;
  for (int c = 0; c < hilbert.columns(); ++c)
    for (int r = 0; r < hilbert.rows(); ++r) seen.insert(hilbert.box_index(c, r));
  EXPECT_EQ(seen.size(), hilbert.boxes());
  EXPECT_EQ(*seen.rbegin(), hilbert.boxes() - 1);
}

// The traversal order (HilbertWalk): the serial passes meet the boxes in rank order along the curve; the same
// passes over Hilbert's geometry go column by column (the control that the order check can fail).
struct OnePerBox {
  [[nodiscard]] std::size_t count(std::size_t) const { return 1; }
};

template <class Geometry>
std::vector<std::size_t> boxes_in_visit_order(const Geometry& grid) {
  std::vector<std::size_t> order;
  visit_all(
      grid, OnePerBox{}, [&](std::size_t b, std::size_t) { order.push_back(b); },
      [](std::size_t, std::size_t, std::size_t, std::size_t) {});
  return order;
}

TEST(Curve, HilbertWalkVisitsTheBoxesAlongTheCurve) {
  const HilbertWalkGeometry walk(0.05f);
  const std::vector<std::size_t> order = boxes_in_visit_order(walk);
  ASSERT_EQ(order.size(), walk.boxes());
  for (std::size_t k = 0; k < order.size(); ++k) ASSERT_EQ(order[k], k);
  const std::vector<std::size_t> columns = boxes_in_visit_order(HilbertGeometry(0.05f));
  ASSERT_EQ(columns.size(), walk.boxes());
  EXPECT_FALSE(std::is_sorted(columns.begin(), columns.end()));
}

// ---- --box-scale -----------------------------------------------------------------------------------

TEST(BoxScale, TheCommandLineRefusesScalesOutsideOneToFour) {
  for (const char* bad : {"0.5", "0.999", "4.01", "nan", "-2", "x"}) {
    const char* argv[] = {"sph", "--box-scale", bad};
    EXPECT_THROW(parse_command_line(3, argv), BadInput) << bad;
  }
  const char* argv[] = {"sph", "--box-scale", "2.5"};
  EXPECT_EQ(parse_command_line(3, argv).params.box_scale, 2.5f);
  EXPECT_EQ(Params{}.grid_box_side(), Params{}.h);  // the default is the report's boxes, exactly h
}

// The option must reach the rungs: a grid rung and a list rung sum in another order with larger boxes
// (different bits after one evaluation on the fallen dam), and stay within their gate of the same state.
TEST(BoxScale, LargerBoxesChangeTheSummationOrderNotTheResult) {
  Params p;
  const ParticleState<float> state = fallen_dam<float>(p, 1000);
  for (const char* ident : {"nostate", "hilbert", "verlet", "simd"}) {
    auto evaluate = [&](float scale) {
      Params q = p;
      q.box_scale = scale;
      auto sim = make_rung<float>(rung_entry(ident), q);
      sim->load(state);
      PhaseTimes times;
      sim->compute_forces(times);
      ParticleState<float> out;
      sim->store(out);
      return out;
    };
    const ParticleState<float> one = evaluate(1), larger = evaluate(2.5f);
    EXPECT_NE(one.a, larger.a) << ident << ": --box-scale 2.5 changed nothing";
    double worst = 0, scale = 0;
    for (std::size_t k = 0; k < one.a.size(); ++k) {
      worst = std::max(worst, std::abs(static_cast<double>(one.a[k]) - larger.a[k]));
      scale = std::max(scale, std::abs(static_cast<double>(one.a[k])));
    }
    EXPECT_LT(worst, 1e-4 * scale) << ident;
  }
}

}  // namespace
}  // namespace sph::test
