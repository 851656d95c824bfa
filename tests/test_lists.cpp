// The neighbour-list rungs' skin rule (variants/lists/skin.hpp) under its worst case, and the f64 gate
// (common/validate.hpp) against inputs it must reject. Every registered rung runs the skin cases: for the
// rungs without lists they are one more neighbour-set test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "common/reference.hpp"
#include "common/validate.hpp"
#include "support.hpp"

namespace sph::test {
namespace {

using Pairs = std::vector<std::pair<std::uint32_t, std::uint32_t>>;

// Pairs of particles that start just outside the list radius (1 + skin) h, or just inside it, and race
// head-on toward each other, each moving `step_fraction` h per step: 0.99 is the largest speed the state
// check allows (|v| dt <= h), 0.149 just under the skin rule's trigger of skin h / 2 per particle (two
// particles then close 0.298 h between two looks at the rule), 0.074 half that. No pressure, no
// viscosity, no gravity, no walls: the motion is ballistic, so the pairs sweep through every distance.
ParticleState<float> racing_pairs(const Params& p, double step_fraction) {
  const double h = p.h, R = h * (1.0 + p.skin), v = step_fraction * h / p.dt;
  const double starts[] = {R + 1e-5, R + 0.3 * h, R - 1e-5, 0.5 * (R + h), h + 1e-5};
  const double directions[][2] = {{1, 0}, {0, 1}, {0.6, 0.8}, {-0.8, 0.6}};
  std::vector<std::array<double, 4>> particles;  // x, y, vx, vy
  int k = 0;
  for (double d : starts) {
    for (const auto& e : directions) {
      const double cx = 0.15 + 0.14 * (k % 5), cy = 0.15 + 0.14 * (k / 5);
      ++k;
      particles.push_back({cx - 0.5 * d * e[0], cy - 0.5 * d * e[1], v * e[0], v * e[1]});
      particles.push_back({cx + 0.5 * d * e[0], cy + 0.5 * d * e[1], -v * e[0], -v * e[1]});
    }
  }
  ParticleState<float> s(particles.size());
  s.mass = 1e-3f;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    s.x[2 * i] = static_cast<float>(particles[i][0]);
    s.x[2 * i + 1] = static_cast<float>(particles[i][1]);
    s.v[2 * i] = s.vh[2 * i] = static_cast<float>(particles[i][2]);
    s.v[2 * i + 1] = s.vh[2 * i + 1] = static_cast<float>(particles[i][3]);
  }
  return s;
}

Params ballistic_params() {
  Params p;
  p.scene = Scene::blob;  // no gravity, no walls
  p.k = 0;
  p.mu = 0;
  p.h = 0.02f;
  p.dt = 1e-4f;
  return p;
}

class Lists : public ::testing::TestWithParam<std::string> {};

TEST_P(Lists, NoPairWithinHIsMissedWhenParticlesRaceTowardEachOther) {
  const RungEntry& entry = rung_entry(GetParam());
  for (double step_fraction : {0.99, 0.149, 0.074}) {
    const Params p = ballistic_params();
    auto sim = make_rung<float>(entry, p);
    sim->load(racing_pairs(p, step_fraction));
    PhaseTimes times;
    std::set<std::pair<std::uint32_t, std::uint32_t>> met;
    // Long enough for every pair to close from its start through contact and apart again (3 h each way),
    // short enough to stay inside the box (the scene has no walls).
    const int steps = static_cast<int>(3.0 / step_fraction) + 2;
    for (int step = 0; step < steps; ++step) {
      ParticleState<float> now;
      sim->store(now);
      Pairs got = sim->interacting_pairs();
      std::sort(got.begin(), got.end());
      const Pairs want = brute_force_pairs(now, p.h);
      met.insert(want.begin(), want.end());
      ASSERT_EQ(got, want) << "step " << step << ", " << step_fraction << " h per step";
      const auto failure = timed_step(*sim, step == 0, p.dt, times);
      ASSERT_FALSE(failure) << failure->describe();
    }
    EXPECT_EQ(met.size(), 20u) << "every racing pair must come within h at some step";
  }
}

INSTANTIATE_TEST_SUITE_P(Registry, Lists, ::testing::ValuesIn(rung_idents()), rung_param_name);

TEST(ListsScenario, ListsBuiltOnceWouldMissPairs) {
  // The scenario above must be able to fail: a list built at t = 0 with radius (1 + skin) h and never
  // rebuilt misses pairs that brute force finds within a few steps.
  const Params p = ballistic_params();
  const ParticleState<float> start = racing_pairs(p, 0.149);
  const Pairs listed = brute_force_pairs(start, p.h * (1 + p.skin));
  ParticleState<float> now = start;
  std::size_t missed = 0;
  for (int step = 1; step <= 22; ++step) {
    for (std::size_t i = 0; i < now.x.size(); ++i) now.x[i] = start.x[i] + start.v[i] * p.dt * step;
    for (const auto& pair : brute_force_pairs(now, p.h))
      missed += !std::binary_search(listed.begin(), listed.end(), pair);
  }
  EXPECT_GT(missed, 0u);
}

TEST(ListsScenario, ListsAreRebuiltOnlyWhenTheSkinRuleFires) {
  // At rest nothing moves, so a list rung builds once (at load) however many steps it takes. Moving at
  // 0.149 h per step, the displacement is 0.149 h at the second force pass (under the trigger of 0.15 h)
  // and 0.298 h at the third: the rule fires at force passes 3, 5, ..., 19 of 20, nine times.
  for (const RungEntry& entry : rungs_of(Model::starter)) {
    const Params p = ballistic_params();
    auto sim = make_rung<float>(entry, p);
    ParticleState<float> still = racing_pairs(p, 0.0);
    sim->load(still);
    PhaseTimes times;
    for (int step = 0; step < 20; ++step) ASSERT_FALSE(timed_step(*sim, step == 0, p.dt, times));
    const Counters at_rest = sim->counters();
    if (at_rest.count("rebuilds_total") == 0) continue;  // not a list rung
    EXPECT_EQ(at_rest.at("rebuilds_total"), 1) << entry.info->ident;
    EXPECT_EQ(at_rest.at("force_passes_total"), 20) << entry.info->ident;
    auto moving = make_rung<float>(entry, p);
    moving->load(racing_pairs(p, 0.149));
    for (int step = 0; step < 20; ++step) ASSERT_FALSE(timed_step(*moving, step == 0, p.dt, times));
    EXPECT_EQ(moving->counters().at("rebuilds_total"), 1 + 9) << entry.info->ident;
  }
}

// ---- the f64 gate rejects what it must ----------------------------------------------------------------

/// Naive with one output disturbed: what a wrong rung would hand the gate.
class Disturbed final : public Simulation<float> {
 public:
  Disturbed(const Params& p, int field, float factor)
      : inner_(make_rung<float>(rung_entry("naive"), p)), field_(field), factor_(factor) {}
  void load(const ParticleState<float>& s) override { inner_->load(s); }
  void compute_forces(PhaseTimes& t) override { inner_->compute_forces(t); }
  void integrate(bool first, double dt, PhaseTimes& t) override { inner_->integrate(first, dt, t); }
  [[nodiscard]] std::optional<CheckFailure> check() const override { return inner_->check(); }
  void store(ParticleState<float>& out) const override {
    inner_->store(out);
    if (field_ == 0) out.rho[17] *= factor_;
    if (field_ == 1) out.a[2 * 17] += factor_;
    if (field_ == 2) out.a[2 * 17 + 1] = std::nanf("");
  }
  void positions(std::vector<float>& xy) const override { inner_->positions(xy); }
  [[nodiscard]] Pairs interacting_pairs() override { return inner_->interacting_pairs(); }

 private:
  std::unique_ptr<Simulation<float>> inner_;
  int field_;
  float factor_;
};

TEST(F64Gate, AcceptsFloatNaiveAndRejectsSmallErrors) {
  const Params p;
  const ParticleState<float> fallen = fallen_dam<float>(p);
  Disturbed exact(p, -1, 1);
  const SameStateErrors own = f64_state_errors(exact, fallen, p);
  EXPECT_TRUE(own.pass()) << own.describe();
  EXPECT_GT(own.baseline_acceleration, 0.0) << "float Naive is not double";
  EXPECT_EQ(own.acceleration, own.baseline_acceleration) << "float Naive's error is the baseline itself";

  Disturbed density(p, 0, 1 + 3e-5f);
  EXPECT_FALSE(f64_state_errors(density, fallen, p).pass()) << "a density 3e-5 off passed";

  // An acceleration error of 3x the baseline (relative to the particle's pair-force scale) is rejected.
  const double scale = pair_force_scale(fallen, p)[17] + p.g;
  Disturbed force(p, 1, static_cast<float>(3 * std::max(own.baseline_acceleration, 1e-4) * scale));
  const SameStateErrors f = f64_state_errors(force, fallen, p);
  EXPECT_FALSE(f.pass()) << f.describe();

  Disturbed nan(p, 2, 0);
  EXPECT_FALSE(f64_state_errors(nan, fallen, p).pass()) << "a NaN acceleration passed";
}

}  // namespace
}  // namespace sph::test
