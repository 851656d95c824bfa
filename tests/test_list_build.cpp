// SIMD's list build (ChunkedRuns::collect_full_vectorised, variants/lists/simd_kernels.cpp's simd_select_near) against
// the scalar build (ChunkedRuns::collect with keep = t != s, Gather's): every particle's run must hold the same
// slots in the same order, since the SIMD rungs' sums run in list order and their bits are claimed unchanged.
// The states push the vector build's edges: crowded boxes whose candidate ranges span several vectors, ranges
// ending within a vector of the streams' end (the element-by-element copy), coincident particles, pairs at
// exactly the list radius, and a single particle.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "variants/lists/boxes.hpp"
#include "variants/lists/candidates.hpp"
#include "variants/lists/sell.hpp"
#include "variants/lists/serial.hpp"
#include "variants/simdpar.hpp"

namespace sph::test {
namespace {

struct BuildFixture {
  SoaParticles particles;
  BoxRanks boxes;
  std::vector<std::uint32_t> box_start;
  std::vector<std::int32_t> column, row;
  float r2;

  // Sorts the positions by box rank (as ListRung::rebuild does) and keeps what a Traversal is given.
  BuildFixture(const std::vector<float>& xs, const std::vector<float>& ys, float radius,
               BoxOrder box_order = BoxOrder::z_order)
      : boxes(radius, box_order), r2(radius * radius) {
    const std::size_t n = xs.size();
    std::vector<std::size_t> order(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = i;
    auto rank_of = [&](std::size_t i) { return boxes.rank(boxes.column_of(xs[i]), boxes.column_of(ys[i])); };
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return rank_of(a) < rank_of(b); });
    particles.resize(n, 1000.0f);
    column.resize(n), row.resize(n);
    box_start.assign(boxes.boxes() + 1, 0);
    for (std::size_t s = 0; s < n; ++s) {
      particles.x[s] = xs[order[s]], particles.y[s] = ys[order[s]];
      column[s] = boxes.column_of(particles.x[s]), row[s] = boxes.column_of(particles.y[s]);
      ++box_start[boxes.rank(column[s], row[s]) + 1];
    }
    for (std::size_t b = 0; b < boxes.boxes(); ++b) box_start[b + 1] += box_start[b];
  }
  [[nodiscard]] ListBuildInput input() const { return {particles, boxes, box_start, column, row, r2}; }
};

// `count` particles uniformly at random in [0, 0.2]^2, lists within 0.02 (about 10 candidates a box).
BuildFixture random_square(unsigned seed, int count) {
  std::vector<float> x, y;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  for (int i = 0; i < count; ++i) x.push_back(0.2f * unit(rng)), y.push_back(0.2f * unit(rng));
  return BuildFixture(x, y, 0.02f);
}

// Both builds on the same sorted state: the runs must be equal, entry by entry.
void expect_same_runs(const BuildFixture& f, const char* what) {
  ChunkedRuns scalar, vectorised;
  const std::size_t chunk = 16 * kSimdGroup;
  scalar.collect<Serial>(f.input(), chunk, [](std::size_t s, std::uint32_t t) { return t != s; });
  vectorised.collect_full_vectorised<Serial>(f.input(), chunk);
  std::size_t entries = 0;
  for (std::size_t s = 0; s < f.particles.n; ++s) {
    ASSERT_EQ(scalar.length[s], vectorised.length[s]) << what << ": slot " << s;
    for (std::int32_t k = 0; k < scalar.length[s]; ++k)
      ASSERT_EQ(scalar.run(s)[k], vectorised.run(s)[k]) << what << ": slot " << s << ", entry " << k;
    entries += static_cast<std::size_t>(scalar.length[s]);
  }
  if (f.particles.n > 1) {
    EXPECT_GT(entries, 0u) << what << ": a state with no pairs tests nothing";
  }
  // The threaded build hands the same chunks to the threads: the same runs again.
  ChunkedRuns threaded;
  threaded.collect_full_vectorised<Threads>(f.input(), chunk);
  for (std::size_t s = 0; s < f.particles.n; ++s) {
    ASSERT_EQ(threaded.length[s], vectorised.length[s]) << what << ": slot " << s;
    for (std::int32_t k = 0; k < threaded.length[s]; ++k) ASSERT_EQ(threaded.run(s)[k], vectorised.run(s)[k]);
  }
}

TEST(ListBuild, VectorisedBuildGivesTheScalarBuildsListsInOrder) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  const float radius = 0.013f;
  {  // random, and crowded: about 34 particles a box, candidate ranges of several vectors
    std::vector<float> x, y;
    for (int i = 0; i < 3000; ++i) x.push_back(0.15f * unit(rng)), y.push_back(0.1f * unit(rng));
    expect_same_runs(BuildFixture(x, y, radius), "crowded random");
  }
  {  // a lattice at spacing radius / 1.3, the starter's, with pairs at exactly the list radius
    std::vector<float> x, y;
    for (int i = 0; i < 40; ++i)
      for (int j = 0; j < 40; ++j)
        x.push_back(0.1f + radius * static_cast<float>(i)), y.push_back(0.1f + radius * static_cast<float>(j));
    expect_same_runs(BuildFixture(x, y, radius), "lattice at the radius");
  }
  {  // coincident particles, many in one box, and the last slots near the streams' end
    std::vector<float> x(37, 0.5f), y(37, 0.5f);
    x.push_back(0.505f), y.push_back(0.5f);
    expect_same_runs(BuildFixture(x, y, radius), "coincident");
  }
  {  // 32 particles (whole groups), the last two alone in the last box along the curve: their range starts
     // within a vector of the streams' end, so it is copied element by element
    std::vector<float> x, y;
    for (int i = 0; i < 30; ++i) x.push_back(0.2f + 0.02f * unit(rng)), y.push_back(0.2f + 0.02f * unit(rng));
    x.push_back(0.99f), y.push_back(0.99f);
    x.push_back(0.985f), y.push_back(0.99f);
    expect_same_runs(BuildFixture(x, y, radius), "last box at the streams' end");
  }
  {  // one particle: no candidates but itself
    expect_same_runs(BuildFixture({0.5f}, {0.5f}, radius), "single");
  }
}

// The check itself: a build that drops one kept candidate (here: the scalar build with a narrower radius) must be
// told apart.
TEST(ListBuild, EquivalenceCheckRejectsADifferentBuild) {
  const BuildFixture f = random_square(3, 500);
  ChunkedRuns wide, narrow;
  wide.collect_full_vectorised<Serial>(f.input(), 16 * kSimdGroup);
  ListBuildInput smaller = f.input();
  smaller.r2_list = 0.9f * f.r2;
  narrow.collect<Serial>(smaller, 16 * kSimdGroup, [](std::size_t s, std::uint32_t t) { return t != s; });
  bool differs = false;
  for (std::size_t s = 0; s < f.particles.n && !differs; ++s) differs = wide.length[s] != narrow.length[s];
  EXPECT_TRUE(differs);
}

// Whether `lists` holds each particle's run, entry by entry in order, through SellLists::neighbour.
bool lists_hold_runs(const SellLists& lists, const ChunkedRuns& runs, std::size_t n) {
  for (std::size_t s = 0; s < n; ++s) {
    if (lists.length[s] != runs.length[s]) return false;
    for (std::int32_t k = 0; k < runs.length[s]; ++k)
      if (lists.neighbour(s / kSimdGroup, s % kSimdGroup, static_cast<std::size_t>(k)) != runs.run(s)[k]) return false;
  }
  return true;
}

std::size_t wide_groups(const SellLists& lists) {
  std::size_t wide = 0;
  for (const SellLists::Group& g : lists.group) wide += g.wide ? 1 : 0;
  return wide;
}

// The pair passes read a narrow group's 16-bit offsets and a wide group's 32-bit slots: the same lists must give
// the same densities and accelerations, bit for bit, however many groups are narrow (reach: the default, a reach
// that splits the groups between the streams, and one that leaves none narrow).
TEST(ListBuild, NarrowAndWideGroupsGiveTheSameListsAndSums) {
  std::vector<float> x, y;
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  for (int i = 0; i < 1500; ++i) x.push_back(0.1f + 0.3f * unit(rng)), y.push_back(0.1f + 0.3f * unit(rng));
  BuildFixture f(x, y, 0.02f);
  const std::size_t n = f.particles.n, padded = f.particles.padded(), chunk = 4 * kSimdGroup;
  for (std::size_t s = 0; s < n; ++s) f.particles.vx[s] = unit(rng) - 0.5f, f.particles.vy[s] = unit(rng) - 0.5f;
  ChunkedRuns runs;
  runs.collect_full_vectorised<Serial>(f.input(), chunk);
  std::vector<float> records(4 * padded);
  fill_records(f.particles.x.data(), f.particles.y.data(), f.particles.vx.data(), f.particles.vy.data(), 0, padded,
               records.data());
  SimdConstants K;
  K.h2 = 0.015f * 0.015f, K.inv_h = 1 / 0.015f, K.density_scale = 2e9f, K.self_density = 300.0f;
  K.force_scale = 1e4f, K.pressure_scale = 15000.0f, K.viscosity_scale = -4.0f, K.twice_rest_density = 2000.0f;
  K.gravity = 9.8f;
  struct Sums {
    std::vector<float> rho, ax, ay;
  };
  auto sums = [&](std::int32_t reach, std::size_t& wide) {
    SellLists lists;
    lay_out_sell<Serial>(runs, n, padded, chunk, lists, reach);
    EXPECT_TRUE(lists_hold_runs(lists, runs, n)) << "reach " << reach;
    wide = wide_groups(lists);
    Sums out{std::vector<float>(padded), std::vector<float>(padded), std::vector<float>(padded)};
    simd_density(lists, records.data(), out.rho.data(), 0, lists.groups(), K);
    simd_forces(lists, records.data(), out.rho.data(), out.ax.data(), out.ay.data(), 0, lists.groups(), K);
    return out;
  };
  std::size_t wide_default = 0, wide_split = 0, wide_all = 0;
  const Sums narrow = sums(kNarrowReach, wide_default), split = sums(200, wide_split), wide = sums(-1, wide_all);
  const std::size_t groups = padded / kSimdGroup;
  EXPECT_EQ(wide_default, 0u) << "1500 slots: every neighbour is within the 16-bit reach";
  EXPECT_GT(wide_split, 0u) << "a reach of 200 slots must send some groups to the wide stream";
  EXPECT_LT(wide_split, groups) << "and keep some narrow";
  EXPECT_EQ(wide_all, groups);
  bool any_force = false;
  for (std::size_t s = 0; s < n; ++s) {
    for (const Sums* other : {&split, &wide}) {
      ASSERT_EQ(narrow.rho[s], other->rho[s]) << "slot " << s;
      ASSERT_EQ(narrow.ax[s], other->ax[s]) << "slot " << s;
      ASSERT_EQ(narrow.ay[s], other->ay[s]) << "slot " << s;
    }
    any_force |= narrow.ax[s] != 0.0f;
  }
  EXPECT_TRUE(any_force) << "a state with no pair forces tests nothing";
}

// The layout check itself: a narrow entry moved to another slot must be told apart.
TEST(ListBuild, LayoutCheckRejectsAWrongEntry) {
  const BuildFixture f = random_square(5, 300);
  ChunkedRuns runs;
  runs.collect_full_vectorised<Serial>(f.input(), 4 * kSimdGroup);
  SellLists lists;
  lay_out_sell<Serial>(runs, f.particles.n, f.particles.padded(), 4 * kSimdGroup, lists);
  ASSERT_TRUE(lists_hold_runs(lists, runs, f.particles.n));
  std::size_t s = 0;
  while (runs.length[s] == 0) ++s;
  lists.narrow[lists.group[s / kSimdGroup].start + s % kSimdGroup] += 1;  // its first entry, one slot on
  EXPECT_FALSE(lists_hold_runs(lists, runs, f.particles.n));
}

// The farthest any listed neighbour sits from its particle in slots, and the most particles in three consecutive box
// rows: Rows' claim (variants/rows.cpp) is that the first never exceeds the second.
std::pair<std::size_t, std::size_t> reach_and_three_rows(const BuildFixture& f, const ChunkedRuns& runs) {
  std::size_t reach = 0;
  for (std::size_t s = 0; s < f.particles.n; ++s)
    for (std::int32_t k = 0; k < runs.length[s]; ++k) {
      const std::size_t t = runs.run(s)[k];
      reach = std::max(reach, t > s ? t - s : s - t);
    }
  std::vector<std::size_t> in_row(static_cast<std::size_t>(f.boxes.columns()) + 2, 0);
  for (std::size_t s = 0; s < f.particles.n; ++s) ++in_row[static_cast<std::size_t>(f.row[s]) + 1];
  std::size_t three = 0;
  for (std::size_t r = 1; r + 1 < in_row.size(); ++r)
    three = std::max(three, in_row[r - 1] + in_row[r] + in_row[r + 1]);
  return {reach, three};
}

// Both orders number every box exactly once, 0 .. boxes - 1; the row order (arithmetic, no table) numbers each
// row left to right and starts a row where the one below it ends.
TEST(ListBuild, BoxRanksNumberEveryBoxOnceAndRowOrderRowByRow) {
  for (float radius : {0.3f, 0.05f, 0.013f}) {
    for (BoxOrder order : {BoxOrder::z_order, BoxOrder::rows}) {
      const BoxRanks boxes(radius, order);
      const int columns = boxes.columns();
      ASSERT_EQ(boxes.boxes(), static_cast<std::size_t>(columns) * static_cast<std::size_t>(columns));
      std::vector<int> seen(boxes.boxes(), 0);
      for (int c = 0; c < columns; ++c)
        for (int r = 0; r < columns; ++r) {
          const std::uint32_t rank = boxes.rank(c, r);
          ASSERT_LT(rank, boxes.boxes()) << radius;
          ++seen[rank];
        }
      for (std::size_t k = 0; k < seen.size(); ++k) ASSERT_EQ(seen[k], 1) << "box rank " << k << ", radius " << radius;
      if (order != BoxOrder::rows) continue;
      for (int r = 0; r < columns; ++r)
        for (int c = 0; c < columns; ++c) {
          if (c + 1 < columns) {
            ASSERT_EQ(boxes.rank(c + 1, r), boxes.rank(c, r) + 1);
          }
          if (c == 0 && r > 0) {
            ASSERT_EQ(boxes.rank(0, r), boxes.rank(columns - 1, r - 1) + 1);
          }
        }
    }
  }
}

// Rows sorts box row by box row, so a particle's neighbours are within three box rows of slots of it; along the
// Z-order curve (the other rungs) the quadrant boundaries put some neighbours much farther, so the same bound must
// fail there (the check can fail).
TEST(ListBuild, RowOrderKeepsEveryNeighbourWithinThreeBoxRowsOfSlots) {
  std::vector<float> x, y;
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  for (int i = 0; i < 20000; ++i) x.push_back(unit(rng)), y.push_back(unit(rng));  // 50 x 50 boxes, 8 a box
  for (BoxOrder order : {BoxOrder::rows, BoxOrder::z_order}) {
    const BuildFixture f(x, y, 0.02f, order);
    ChunkedRuns runs;
    runs.collect_full_vectorised<Serial>(f.input(), 16 * kSimdGroup);
    const auto [reach, three_rows] = reach_and_three_rows(f, runs);
    if (order == BoxOrder::rows) {
      EXPECT_LE(reach, three_rows);
    } else {
      EXPECT_GT(reach, 4 * three_rows) << "Z-order should put some neighbours far apart in memory";
    }
  }
}

}  // namespace
}  // namespace sph::test
