// The KdTree rung's partition (variants/kdtree.hpp, variants/kdtree.cpp) beyond the registry suites: leaves
// never exceed their capacity and split the particles evenly, crowded and degenerate states (a tiny corner,
// one x for all, particles exactly on the split coordinates, coincident particles) still give the
// brute-force pair set at every leaf size from 1 to one leaf, and the neighbour-leaf test's rounding margin
// is shown to matter: without it, or with a wrong adjacency, the same comparison loses pairs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <random>

#include "common/validate.hpp"
#include "support.hpp"
#include "variants/grids/struct_grid.hpp"
#include "variants/kdtree.hpp"

namespace sph::test {
namespace {

using Pairs = std::vector<std::pair<std::uint32_t, std::uint32_t>>;
using Points = std::vector<std::pair<float, float>>;

ParticleState<float> state_of(const Points& points) {
  ParticleState<float> s(points.size());
  s.mass = 0.05f;
  for (std::size_t i = 0; i < points.size(); ++i) s.x[2 * i] = points[i].first, s.x[2 * i + 1] = points[i].second;
  return s;
}

Points uniform(std::size_t n, unsigned seed, float lo, float hi) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(lo, hi);
  Points p(n);
  for (auto& q : p) q = {u(rng), u(rng)};
  return p;
}

// The states the tree could get wrong, each with the h it is tested at.
std::map<std::string, std::pair<Points, float>> hard_states() {
  std::map<std::string, std::pair<Points, float>> states;
  states["uniform"] = {uniform(500, 1, 0, 1), 0.05f};
  // 400 particles in a 0.01-wide corner: at h = 0.002 some pairs are neighbours and most are not.
  states["crowded corner"] = {uniform(400, 2, 0, 0.01f), 0.002f};
  Points same_x = uniform(300, 3, 0, 1);
  for (auto& q : same_x) q.first = 0.5f;  // every x split is a tie
  states["one x for all"] = {same_x, 0.01f};
  // A lattice of spacing h / 2, every point repeated twice: medians fall exactly on lattice coordinates, and
  // pairs lie exactly h apart (not within h) as well as h / 2 apart (within).
  Points lattice;
  for (int i = 0; i <= 20; ++i)
    for (int j = 0; j <= 20; ++j)
      for (int copy = 0; copy < 2; ++copy) lattice.push_back({0.2f + 0.025f * i, 0.2f + 0.025f * j});
  states["on the split coordinates"] = {lattice, 0.05f};
  Points coincident(60, {0.3f, 0.7f});
  for (const auto& q : uniform(60, 4, 0.28f, 0.32f)) coincident.push_back(q);
  states["coincident"] = {coincident, 0.05f};
  return states;
}

const std::vector<std::size_t> kLeafSizes = {1, 2, 3, 8, 16, 1000000};

std::unique_ptr<Simulation<float>> kdtree_rung(float h, std::size_t leaf_size) {
  Params p;
  p.h = h;
  p.leaf_size = static_cast<int>(leaf_size);
  return make_rung<float>(rung_entry("kdtree"), p);
}

TEST(KdTree, LeavesNeverExceedTheCapacityAndSplitTheParticlesEvenly) {
  for (const auto& [name, state] : hard_states()) {
    const auto& [points, h] = state;
    for (std::size_t capacity : kLeafSizes) {
      KdTree tree(h, capacity);
      tree.build(points.size(), [&](std::size_t i) { return points[i]; });
      const auto& start = tree.leaf_start();
      ASSERT_EQ(start.size(), tree.leaves() + 1);
      EXPECT_EQ(start.front(), 0u);
      EXPECT_EQ(start.back(), points.size()) << name;
      std::size_t smallest = points.size(), largest = 0;
      for (std::size_t leaf = 0; leaf < tree.leaves(); ++leaf) {
        const std::size_t count = start[leaf + 1] - start[leaf];
        smallest = std::min(smallest, count), largest = std::max(largest, count);
        // The leaf's rectangle holds its particles.
        const LeafRect& r = tree.leaf_rect(leaf);
        for (std::uint32_t k = start[leaf]; k < start[leaf + 1]; ++k) {
          const auto [x, y] = points[tree.order()[k]];
          EXPECT_TRUE(x >= r.x_lo && x <= r.x_hi && y >= r.y_lo && y <= r.y_hi) << name << ", leaf " << leaf;
        }
        // Higher neighbours only, ascending, each once.
        for (const std::uint32_t* q = tree.neighbours_begin(leaf); q != tree.neighbours_end(leaf); ++q) {
          EXPECT_GT(*q, leaf);
          if (q != tree.neighbours_begin(leaf)) {
            EXPECT_GT(*q, *(q - 1));
          }
        }
      }
      EXPECT_LE(largest, capacity) << name << ", capacity " << capacity;
      // Median splits: a node over the capacity halves, so no leaf is under half of it (rounded down).
      if (points.size() > capacity) {
        EXPECT_GE(smallest, (capacity + 1) / 2) << name << ", capacity " << capacity;
      }
      if (capacity == 1) {
        EXPECT_EQ(tree.leaves(), points.size());
      }
      if (capacity >= points.size()) {
        EXPECT_EQ(tree.leaves(), 1u) << name;
      }
      // Every particle stored exactly once.
      std::vector<std::uint32_t> sorted = tree.order();
      std::sort(sorted.begin(), sorted.end());
      std::vector<std::uint32_t> all(points.size());
      std::iota(all.begin(), all.end(), 0u);
      EXPECT_EQ(sorted, all) << name;
    }
  }
}

TEST(KdTree, HardStatesGiveTheBruteForcePairsAtEveryLeafSize) {
  for (const auto& [name, state] : hard_states()) {
    const auto& [points, h] = state;
    const ParticleState<float> s = state_of(points);
    const Pairs want = brute_force_pairs(s, h);
    ASSERT_FALSE(want.empty()) << name;
    for (std::size_t leaf_size : kLeafSizes) {
      auto sim = kdtree_rung(h, leaf_size);
      sim->load(s);
      Pairs got = sim->interacting_pairs();
      std::sort(got.begin(), got.end());
      EXPECT_EQ(std::adjacent_find(got.begin(), got.end()), got.end()) << name << ": a pair was visited twice";
      EXPECT_EQ(got, want) << name << ", leaf size " << leaf_size << ": " << got.size() << " pairs, brute force "
                           << want.size();
    }
  }
}

TEST(KdTree, LeafSizeOneAndOneLeafPassTheGateAndCountTheirCandidates) {
  Params p;  // the starter's lattice and a fallen dam, at the extremes of the leaf size
  const std::map<std::string, ParticleState<float>> cases = {{"lattice", initial_state<float>(p)},
                                                             {"fallen dam", fallen_dam<float>(p, 1500)}};
  for (const auto& [name, s] : cases) {
    const double within_h = static_cast<double>(brute_force_pairs(s, p.h).size());
    const double all_pairs = static_cast<double>(s.n) * static_cast<double>(s.n - 1) / 2;
    for (int leaf_size : {1, kMaxLeafSize}) {
      p.leaf_size = leaf_size;
      auto sim = make_rung<float>(rung_entry("kdtree"), p);
      const SameStateErrors e = gated_state_errors(Gate::naive, *sim, s, p);
      EXPECT_TRUE(e.pass()) << name << ", leaf size " << leaf_size << ": " << e.describe();
      sim->load(s);
      const double candidates = sim->counters().at("candidate_pairs");
      if (leaf_size == 1) {
        // Point-sized leaves meet only the leaves within h + 1e-6: the candidates are the pairs within h
        // (none of the lattice's or the dam's pairs lies in the 1e-6 band beyond h).
        EXPECT_EQ(candidates, within_h) << name;
      } else {
        EXPECT_EQ(candidates, all_pairs) << name << ": one leaf tests every pair";
      }
    }
  }
}

// The tree's own pairs within h for positions `points` (what the rung's interacting_pairs does, without the
// rung, so that the tree can be built with another margin).
Pairs tree_pairs(const Points& points, float h, std::size_t capacity, double margin) {
  KdTree tree(h, capacity, margin);
  tree.build(points.size(), [&](std::size_t i) { return points[i]; });
  ParticleGrid<Particle<float>> g;
  g.particles.resize(points.size());
  g.ids = tree.order();
  g.box_start = tree.leaf_start();
  for (std::size_t k = 0; k < points.size(); ++k)
    g.particles[k].x = points[g.ids[k]].first, g.particles[k].y = points[g.ids[k]].second;
  Pairs got = collect_pairs(tree, ContiguousBoxes<Particle<float>>(g), h * h);
  std::sort(got.begin(), got.end());
  return got;
}

// Two particles whose float distance test r2 < h2 accepts them although their true distance is at least h:
// the case the margin exists for. Searched along a circle of radius h around (0.5, 0.5).
Points pair_accepted_beyond_h(float h) {
  const float x0 = 0.5f, y0 = 0.5f;
  const float h2 = h * h;
  for (int step = 1; step < 100000; ++step) {
    const double angle = 1.5 * step / 100000.0;
    const float x1 = static_cast<float>(x0 + h * std::cos(angle));
    float y1 = static_cast<float>(y0 + h * std::sin(angle));
    for (int k = 0; k < 6; ++k, y1 = std::nextafter(y1, 1.0f)) {
      const float dx = x1 - x0, dy = y1 - y0;  // exact (Sterbenz), in float as the rung computes them
      const double true_r2 = static_cast<double>(dx) * dx + static_cast<double>(dy) * dy;
      const double hh = static_cast<double>(h) * static_cast<double>(h);
      if (dx * dx + dy * dy < h2 && true_r2 > hh * (1 + 1e-12)) return {{x0, y0}, {x1, y1}};
    }
  }
  return {};
}

TEST(KdTree, WithoutTheRoundingMarginOrWithAWrongAdjacencyPairsAreLost) {
  const float h = 0.05f;
  const Points crafted = pair_accepted_beyond_h(h);
  ASSERT_EQ(crafted.size(), 2u) << "no float pair accepted beyond h was found";
  ASSERT_EQ(brute_force_pairs(state_of(crafted), h).size(), 1u);
  // Leaves of one particle: the rectangles are the points, so the leaf gap is the pair's true distance.
  EXPECT_EQ(tree_pairs(crafted, h, 1, kBoxEpsilon).size(), 1u) << "with the margin, the pair is found";
  EXPECT_TRUE(tree_pairs(crafted, h, 1, 0.0).empty()) << "without the margin, the float-accepted pair must be lost";
  // The rung itself (the default margin) finds it too.
  auto sim = kdtree_rung(h, 1);
  sim->load(state_of(crafted));
  EXPECT_EQ(sim->interacting_pairs().size(), 1u);

  // A wrong adjacency (leaves within h / 2 only) on an ordinary state: the brute-force comparison catches it.
  const Points points = uniform(500, 9, 0, 1);
  const Pairs want = brute_force_pairs(state_of(points), h);
  EXPECT_EQ(tree_pairs(points, h, 8, kBoxEpsilon), want);
  const Pairs wrong = tree_pairs(points, h, 8, -0.5 * h);
  EXPECT_LT(wrong.size(), want.size());
  EXPECT_TRUE(std::includes(want.begin(), want.end(), wrong.begin(), wrong.end()));
}

TEST(KdTree, BadLeafSizesAreRefusedBeforeAnyWork) {
  TempDir dir;
  const std::string out = dir.file("run.out");
  for (const std::string bad : {"0", "-3", "1073741825", "abc", "4.5", ""}) {
    const CommandResult r = run_command(bin("sph-kdtree") + " -F 2 -o " + out + " --leaf-size '" + bad + "'");
    EXPECT_EQ(r.exit_status, 2) << bad << ": " << r.output;
    EXPECT_NE(r.output.find("--leaf-size"), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(out)) << bad;
  }
  EXPECT_NE(run_command(bin("sph-kdtree") + " --help").output.find("--leaf-size L"), std::string::npos);
  const CommandResult ok = run_command(bin("sph-kdtree") + " -F 2 -f 5 -o " + out + " --leaf-size 1");
  EXPECT_EQ(ok.exit_status, 0) << ok.output;
  const CommandResult bench = run_command(bin("sph_bench") + " --rungs=kdtree --leaf-size=0 --sizes=0.05");
  EXPECT_EQ(bench.exit_status, 2) << bench.output;
  EXPECT_NE(bench.output.find("--leaf-size"), std::string::npos) << bench.output;
}

}  // namespace
}  // namespace sph::test
