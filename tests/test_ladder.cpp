// Every registered rung against Naive: exact neighbour sets, same-state densities and accelerations,
// a short-horizon trajectory and long-run statistics, and the core's state check and bad-input
// behaviour. The rungs come from the registry, so a rung added there is covered with no edit here.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include "common/grid.hpp"
#include "common/kernels.hpp"
#include "common/memory.hpp"
#include "common/reference.hpp"
#include "common/scene.hpp"
#include "common/sphview.hpp"
#include "common/validate.hpp"
#include "support.hpp"

namespace sph::test {
namespace {

using Pairs = std::vector<std::pair<std::uint32_t, std::uint32_t>>;

class Ladder : public ::testing::TestWithParam<std::string> {
 protected:
  [[nodiscard]] const RungEntry& entry() const { return rung_entry(GetParam()); }
};

// ---- neighbour sets ---------------------------------------------------------------------------------

ParticleState<float> from_points(const std::vector<std::pair<float, float>>& points) {
  ParticleState<float> s(points.size());
  s.mass = 0.05f;
  for (std::size_t i = 0; i < points.size(); ++i) s.x[2 * i] = points[i].first, s.x[2 * i + 1] = points[i].second;
  return s;
}

ParticleState<float> random_points(std::size_t n, unsigned seed, float lo, float hi) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(lo, hi);
  std::vector<std::pair<float, float>> points(n);
  for (auto& p : points) p = {u(rng), u(rng)};
  return from_points(points);
}

// Points exactly on box boundaries and walls (multiples of the box size, 0 and 1.0, and the corner
// defect's ~1e-6 outside), paired with points just under h away across each boundary.
ParticleState<float> boundary_points(float h) {
  const GridGeometry grid(h);
  const float box = static_cast<float>(grid.box_size());
  std::vector<std::pair<float, float>> points;
  for (int k = 0; k <= grid.columns(); ++k) {
    const float edge = std::min(1.0f, k * box);
    for (float y : {0.0f, 0.5f * box, 3 * box, 1.0f}) {
      points.push_back({edge, y});
      points.push_back({std::min(1.0f, edge + 0.999f * h), y});  // within h across the next boundary
      points.push_back({edge, std::min(1.0f, y + 0.9999f * h)});
    }
  }
  for (auto [x, y] : std::vector<std::pair<float, float>>{
           {-1e-6f, 0.2f}, {1.0f + 1e-6f, 0.7f}, {0.3f, -8e-7f}, {0.0f, 0.0f}, {1.0f, 1.0f}})
    points.push_back({x, y});
  return from_points(points);
}

void expect_pairs_equal_brute_force(const RungEntry& entry, const ParticleState<float>& s, float h, const char* what,
                                    float box_scale = 1) {
  Params p;
  p.h = h;
  p.box_scale = box_scale;
  auto sim = make_rung<float>(entry, p);
  sim->load(s);
  Pairs got = sim->interacting_pairs();
  std::sort(got.begin(), got.end());
  const Pairs want = brute_force_pairs(s, h);
  EXPECT_EQ(std::adjacent_find(got.begin(), got.end()), got.end()) << what << ": a pair was visited twice";
  EXPECT_EQ(got, want) << what << ": " << got.size() << " pairs found, brute force " << want.size();
}

TEST_P(Ladder, NeighbourSetsEqualBruteForce) {
  const RungEntry& e = entry();
  expect_pairs_equal_brute_force(e, random_points(600, 5, 0.0f, 1.0f), 0.05f, "random points");
  expect_pairs_equal_brute_force(e, random_points(300, 6, 0.0f, 1.0f), 0.13f, "random points, h = 0.13");
  expect_pairs_equal_brute_force(e, initial_state<float>(Params{}), 0.05f, "the starter's lattice");
  Params fine;
  fine.h = 0.02f;
  expect_pairs_equal_brute_force(e, initial_state<float>(fine), 0.02f, "the lattice at h = 0.02");
  expect_pairs_equal_brute_force(e, boundary_points(0.05f), 0.05f, "box boundaries and walls");
  expect_pairs_equal_brute_force(e, boundary_points(0.07f), 0.07f, "box boundaries and walls, h = 0.07");
  expect_pairs_equal_brute_force(e, random_points(60, 7, 0.30f, 0.34f), 0.05f, "all particles in one box");
  expect_pairs_equal_brute_force(e, random_points(1, 8, 0.0f, 1.0f), 0.05f, "a single particle");
  expect_pairs_equal_brute_force(e, random_points(200, 9, 0.0f, 1.0f), 0.6f, "h = 0.6: a grid of one box");
}

// Boxes larger than the search radius (--box-scale, the box-size study): more candidates per box, the same
// pairs. Scales that leave a partial box at the square's edge (2.5 at h = 0.05: 7 boxes of 0.143) and that
// make the grid a single box (4 at h = 0.3).
TEST_P(Ladder, NeighbourSetsEqualBruteForceWithLargerBoxes) {
  const RungEntry& e = entry();
  expect_pairs_equal_brute_force(e, random_points(600, 5, 0.0f, 1.0f), 0.05f, "random points, boxes 2.5 h", 2.5f);
  expect_pairs_equal_brute_force(e, boundary_points(0.05f), 0.05f, "box boundaries and walls, boxes 1.7 h", 1.7f);
  expect_pairs_equal_brute_force(e, random_points(300, 6, 0.0f, 1.0f), 0.3f, "one box of 4 h", 4.0f);
}

// ---- same state, one evaluation -----------------------------------------------------------------------

template <class Real>
std::map<std::string, ParticleState<Real>> same_state_cases() {
  std::map<std::string, ParticleState<Real>> cases;
  Params p;
  cases["lattice h=0.05"] = initial_state<Real>(p);
  p.h = 0.01f;
  cases["lattice h=0.01"] = initial_state<Real>(p);
  cases["fallen dam"] = fallen_dam<Real>(Params{});
  Params packed;  // about 28 neighbours within h (--spacing-ratio 3): long lists, full SIMD groups
  packed.spacing_ratio = 3;
  cases["lattice h=0.05 spacing ratio 3"] = initial_state<Real>(packed);
  return cases;
}

template <class Real>
void expect_same_state_agreement(const RungEntry& entry) {
  static const auto cases = same_state_cases<Real>();
  for (const auto& [name, state] : cases) {
    Params p;
    if (name == "lattice h=0.01") p.h = 0.01f;
    auto sim = make_rung<Real>(entry, p);
    const SameStateErrors e = gated_state_errors(entry.info->gate, *sim, state, p);
    EXPECT_LE(e.density, e.density_tolerance) << name;
    EXPECT_LE(e.acceleration, e.acceleration_tolerance) << name;
    EXPECT_TRUE(e.pass()) << name << ": " << e.describe();
  }
}

TEST_P(Ladder, SameStateDensitiesAndAccelerationsMatchNaive) {
  expect_same_state_agreement<float>(entry());
  if (entry().make_double) expect_same_state_agreement<double>(entry());
}

// The gate the sweep calls (gated_state_errors, bench/bench_ladder.cpp) must be able to reject the rung in
// front of it, not only hand-edited numbers: each rung built with h 1% too large (what sph_bench --fault
// does) is a wrong rung that still runs, and its own gate refuses it on the fallen dam.
TEST_P(Ladder, TheGateRejectsThisRungBuiltWrong) {
  static const ParticleState<float> dam = fallen_dam<float>(Params{});
  Params right;
  Params wrong = right;
  wrong.h *= 1.01f;
  auto sim = make_rung<float>(entry(), wrong);
  const SameStateErrors e = gated_state_errors(entry().info->gate, *sim, dam, right);
  EXPECT_FALSE(e.pass()) << "a rung with the wrong h passed its " << gate_name(entry().info->gate)
                         << " gate: " << e.describe();
  EXPECT_GT(e.density, 10 * e.density_tolerance) << e.describe();
}

TEST(LadderTolerances, TheSameStateComparisonRejectsSmallErrors) {
  // The comparison must be able to fail: Naive's own result passes, and one density off by 1e-5
  // relative, or one acceleration off by 1e-4 of its pair-force scale, is rejected.
  Params p;
  ParticleState<float> want = initial_state<float>(p);
  reference_forces(want, p);
  EXPECT_EQ(compare_same_state(want, want, p).density, 0.0);

  ParticleState<float> bad_density = want;
  bad_density.rho[17] *= 1.0f + 1e-5f;
  EXPECT_GT(compare_same_state(bad_density, want, p).density, 1e-6);

  ParticleState<float> bad_force = want;
  bad_force.a[2 * 17] += static_cast<float>(1e-4 * (pair_force_scale(want, p)[17] + p.g));
  EXPECT_GT(compare_same_state(bad_force, want, p).acceleration, 1e-5);
  EXPECT_FALSE(compare_same_state(bad_force, want, p).pass());

  ParticleState<float> nan_force = want;
  nan_force.a[2 * 17 + 1] = std::nanf("");
  EXPECT_FALSE(compare_same_state(nan_force, want, p).pass()) << "a NaN acceleration passed";
}

// ---- trajectories -------------------------------------------------------------------------------------

const SphViewFile& naive_default_run() {
  static const SphViewFile file = [] {
    TempDir dir;
    const CommandResult r = run_command(bin("sph-naive") + " -o " + dir.file("naive.out"));
    if (r.exit_status != 0) throw std::runtime_error("sph-naive failed: " + r.output);
    return read_sphview(dir.file("naive.out"));
  }();
  return file;
}

double mean_coordinate(const std::vector<float>& xy, int axis) {
  double sum = 0;
  for (std::size_t i = axis; i < xy.size(); i += 2) sum += xy[i];
  return sum / static_cast<double>(xy.size() / 2);
}

TEST_P(Ladder, DefaultSceneTrajectoryFollowsNaive) {
  TempDir dir;
  const CommandResult r = run_command(bin("sph-" + GetParam()) + " -o " + dir.file("run.out"));
  ASSERT_EQ(r.exit_status, 0) << r.output;
  const SphViewFile got = read_sphview(dir.file("run.out"));
  const SphViewFile& want = naive_default_run();
  ASSERT_EQ(got.n, want.n);
  ASSERT_EQ(got.frames.size(), want.frames.size());

  double frame1 = 0;
  for (std::size_t i = 0; i < got.frames[1].size(); ++i)
    frame1 = std::max(frame1, double(std::abs(got.frames[1][i] - want.frames[1][i])));
  EXPECT_LE(frame1, 1e-5) << "frame 1, max position difference";
  EXPECT_EQ(got.frames[0], want.frames[0]) << "frame 0 is the initial lattice";

  // Aggregates survive chaos (docs/physics.md: facts used for validation).
  EXPECT_NEAR(mean_coordinate(got.frames[399], 1), mean_coordinate(want.frames[399], 1), 0.002) << "frame 399 mean y";
  EXPECT_NEAR(mean_coordinate(got.frames[399], 0), mean_coordinate(want.frames[399], 0), 0.02) << "frame 399 mean x";
}

// ---- the core's check and bad-input behaviour hold for every rung ------------------------------------

TEST_P(Ladder, StateCheckNamesTheOriginalIndexOfABadParticle) {
  for (const char* field : {"x", "rho"}) {
    Params p;
    ParticleState<float> state = initial_state<float>(p);
    if (std::string(field) == "x")
      state.x[2 * 77] = 1.5f;
    else
      state.rho[77] = std::nanf("");
    auto sim = make_rung<float>(entry(), p);
    sim->load(state);
    const auto failure = sim->check();
    ASSERT_TRUE(failure) << field;
    EXPECT_EQ(failure->particle, 77u) << field;
    EXPECT_EQ(failure->field, field);
  }
}

TEST_P(Ladder, BlowUpIsReportedWithWholeFramesKept) {
  TempDir dir;
  const std::string out = dir.file("blow.out");
  const CommandResult r = run_command(bin("sph-" + GetParam()) + " -k 1e6 -f 10 -o " + out);
  EXPECT_EQ(r.exit_status, 3) << r.output;
  EXPECT_NE(r.output.find("state check failed at step"), std::string::npos) << r.output;
  const std::uintmax_t bytes = file_size(out);
  EXPECT_GE(bytes, 18u + 169 * 12) << "frame 0 at least";
  EXPECT_EQ((bytes - 18) % (169 * 12), 0u) << "only whole frames";
  EXPECT_NO_THROW(read_sphview(out));
}

TEST_P(Ladder, BadInputIsRefusedBeforeAnyWork) {
  TempDir dir;
  for (const char* args : {"-s 0", "-t -1", "-F 0", "-s 0.05x", "--bogus"}) {
    const CommandResult r = run_command(bin("sph-" + GetParam()) + " -o " + dir.file("x.out") + " " + args);
    EXPECT_EQ(r.exit_status, 2) << args << ": " << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir.file("x.out"))) << args;
  }
}

INSTANTIATE_TEST_SUITE_P(Registry, Ladder, ::testing::ValuesIn(rung_idents()), rung_param_name);

// ---- rung-specific ----------------------------------------------------------------------------------

TEST(SingleAlloc, RefusesAReservationBeyondItsBudgetBeforeAnyWork) {
  TempDir dir;
  const CommandResult r = run_command(bin("sph-singlealloc") + " -s 5e-3 -o " + dir.file("x.out"));
  EXPECT_EQ(r.exit_status, 2) << r.output;
  EXPECT_NE(r.output.find("SingleAlloc reserves room for all 16900 particles in each of its 39601 boxes"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.out")));
}

// The threshold itself: at h = 0.01 (9801 boxes) the largest n whose reservation (an id and nine reals per
// slot, in every box) fits the budget is accepted, one particle more is refused. The rung only reserves on
// load, so constructing it at these counts costs nothing.
TEST(SingleAlloc, TheBudgetIsExactlyWhereTheReservationStopsFitting) {
  Params p;
  p.h = 0.01f;
  const double boxes = static_cast<double>(GridGeometry(p.h).boxes());
  const double budget = std::min(4.0 * (1 << 30), memory_budget_bytes());
  auto check = [&](auto real, const char* precision) {
    const double slot = sizeof(std::uint32_t) + 9 * sizeof(real);
    const auto largest = static_cast<std::size_t>(std::floor(budget / (boxes * slot)));
    const RungEntry& entry = find_rung_entry("singlealloc");
    auto make = [&](std::size_t n) {
      if constexpr (sizeof(real) == sizeof(float))
        return entry.make_float(RungConfig{p, n});
      else
        return entry.make_double(RungConfig{p, n});
    };
    EXPECT_NO_THROW(make(largest)) << precision << ": n = " << largest << " fits " << budget << " bytes";
    EXPECT_THROW(make(largest + 1), BadInput) << precision << ": n = " << largest + 1 << " does not";
  };
  check(float{}, "float");
  check(double{}, "double");
}

}  // namespace
}  // namespace sph::test
