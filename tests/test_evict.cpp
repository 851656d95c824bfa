// Evict (variants/evict.hpp): between re-grids particles cross box edges, get evicted, and every pair within h
// must still be found exactly once; the same checks must fail for a broken Evict (no list check, no margin
// test); K = 1 is NoState's pairs; the forces with a non-empty list are Naive's (the naive gate's tolerances);
// the parameters are range-checked on every command line that takes them. (The registry suites run Evict at
// its defaults, K = 10, M = 0.2, like every rung.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>

#include "common/reference.hpp"
#include "common/validate.hpp"
#include "support.hpp"
#include "variants/evict.hpp"

namespace sph::test {
namespace {

using Pairs = std::vector<std::pair<std::uint32_t, std::uint32_t>>;

// No pressure, viscosity, gravity or walls: the motion is ballistic.
Params ballistic(int every, float margin) {
  Params p;
  p.scene = Scene::blob;
  p.k = 0;
  p.mu = 0;
  p.h = 0.02f;
  p.dt = 1e-4f;
  p.evict_every = every;
  p.evict_margin = margin;
  return p;
}

// 400 particles on a jittered lattice of spacing 0.6 h around the centre: half of them slow (under 0.03 h per
// step, so they mostly stay live), half fast (0.2 to 0.45 h per step in random directions: they cross box
// edges every few steps and meet each other and the slow ones). 40 steps keep every particle in the square.
ParticleState<float> crossing_particles(const Params& p) {
  const int side = 20;
  const double h = p.h, spacing = 0.6 * h, step = h / p.dt;
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(0, 1);
  ParticleState<float> s(side * side);
  s.mass = 1e-3f;
  for (int i = 0; i < side * side; ++i) {
    const double x = 0.5 + (i % side - side / 2 + 0.4 * (unit(random) - 0.5)) * spacing;
    const double y = 0.5 + (i / side - side / 2 + 0.4 * (unit(random) - 0.5)) * spacing;
    const double speed = (i % 2 ? 0.2 + 0.25 * unit(random) : 0.03 * unit(random)) * step;
    const double angle = 2 * M_PI * unit(random);
    s.x[2 * i] = static_cast<float>(x);
    s.x[2 * i + 1] = static_cast<float>(y);
    s.v[2 * i] = s.vh[2 * i] = static_cast<float>(speed * std::cos(angle));
    s.v[2 * i + 1] = s.vh[2 * i + 1] = static_cast<float>(speed * std::sin(angle));
  }
  return s;
}

struct PairCheck {
  std::size_t steps = 0, missing = 0, extra = 0;  // extra: pairs not within h, and pairs reported twice
  std::size_t longest_list = 0;
  std::string first_difference;
};

// Each step, the rung's pairs against brute force on the same positions, then one step.
PairCheck check_pairs(EvictRung<float>& sim, const Params& p, const ParticleState<float>& start, int steps) {
  PairCheck c;
  sim.load(start);
  PhaseTimes times;
  for (int step = 0; step < steps; ++step, ++c.steps) {
    ParticleState<float> now;
    sim.store(now);
    Pairs got = sim.interacting_pairs();
    std::sort(got.begin(), got.end());
    const Pairs want = brute_force_pairs(now, p.h);
    c.longest_list = std::max(c.longest_list, sim.eviction_list_length());
    Pairs missing, extra;
    std::set_difference(want.begin(), want.end(), got.begin(), got.end(), std::back_inserter(missing));
    std::set_difference(got.begin(), got.end(), want.begin(), want.end(), std::back_inserter(extra));
    c.missing += missing.size();
    c.extra += extra.size();
    if (c.first_difference.empty() && (!missing.empty() || !extra.empty()))
      c.first_difference = "step " + std::to_string(step) + ": " + std::to_string(missing.size()) + " missing, " +
                           std::to_string(extra.size()) + " extra";
    const auto failure = timed_step(sim, step == 0, p.dt, times);
    if (failure) {
      c.first_difference += " state check failed: " + failure->describe();
      break;
    }
  }
  return c;
}

TEST(Evict, EveryPairWithinHIsFoundOnceWhileParticlesCrossBoxEdges) {
  struct Case {
    int every;
    float margin;
  };
  for (const Case k :
       {Case{1000, 0.2f}, Case{1000, 0.0f}, Case{1000, 1.0f}, Case{7, 0.2f}, Case{3, 0.5f}, Case{2, 2.0f}}) {
    const Params p = ballistic(k.every, k.margin);
    EvictRung<float> sim(RungConfig{p});
    const PairCheck c = check_pairs(sim, p, crossing_particles(p), 40);
    const std::string where = "K = " + std::to_string(k.every) + ", M = " + std::to_string(k.margin);
    EXPECT_EQ(c.steps, 40u) << where << ": " << c.first_difference;
    EXPECT_EQ(c.missing, 0u) << where << ": " << c.first_difference;
    EXPECT_EQ(c.extra, 0u) << where << ": " << c.first_difference;
    // The case must exercise the list: with no re-grid in 40 steps, fast particles leave their boxes.
    if (k.every >= 40) {
      EXPECT_GT(c.longest_list, 20u) << where;
      EXPECT_LT(c.longest_list, 400u) << where << ": some particles must stay live";
    }
  }
}

TEST(Evict, ABrokenEvictMissesPairs) {
  // The negative controls: the same scenario with the list never checked, with the margin test skipped
  // (every particle counted as inside its box until the re-grid), or with a reach one margin too wide (M h
  // instead of M h / 2: live particles in non-adjacent boxes may then be h (1 - M) apart) loses pairs within h.
  const Params p = ballistic(1000, 0.2f);
  for (const EvictFault fault : {EvictFault::skip_queue, EvictFault::never_evict, EvictFault::double_reach}) {
    EvictRung<float> sim(RungConfig{p}, fault);
    const PairCheck c = check_pairs(sim, p, crossing_particles(p), 40);
    EXPECT_GT(c.missing, fault == EvictFault::double_reach ? 0u : 1000u) << "fault " << static_cast<int>(fault);
    EXPECT_EQ(c.extra, 0u) << "fault " << static_cast<int>(fault);
  }
}

/// The default dam after `steps` NoState steps: moving, splashing, touching the walls.
ParticleState<float> moving_dam(const Params& p, int steps) {
  auto sim = make_rung<float>(rung_entry("nostate"), p);
  sim->load(initial_state<float>(p));
  PhaseTimes times;
  for (int step = 0; step < steps; ++step) EXPECT_FALSE(timed_step(*sim, step == 0, p.dt, times));
  ParticleState<float> s;
  sim->store(s);
  return s;
}

TEST(Evict, OneStepBetweenReGridsFindsNoStatesPairsAndEvictsNobody) {
  Params p;
  p.h = 0.02f;
  p.evict_every = 1;
  const ParticleState<float> start = moving_dam(p, 1200);
  EvictRung<float> evict(RungConfig{p});
  auto nostate = make_rung<float>(rung_entry("nostate"), p);
  evict.load(start);
  nostate->load(start);
  PhaseTimes times;
  for (int step = 0; step < 40; ++step) {
    Pairs a = evict.interacting_pairs(), b = nostate->interacting_pairs();
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    ASSERT_EQ(a, b) << "step " << step;
    ASSERT_EQ(evict.eviction_list_length(), 0u) << "step " << step;
    ASSERT_FALSE(timed_step(evict, false, p.dt, times));
    ASSERT_FALSE(timed_step(*nostate, false, p.dt, times));
  }
}

// Evict's densities and accelerations on its current state against Naive's (the naive gate's measure:
// accelerations for the rung's own densities).
SameStateErrors errors_now(Simulation<float>& sim, const Params& p) {
  PhaseTimes times;
  sim.compute_forces(times);
  ParticleState<float> got;
  sim.store(got);
  ParticleState<float> want = got;
  reference_density(want, p);
  SameStateErrors e;
  e.density = compare_same_state(got, want, p).density;
  want.rho = got.rho;
  reference_accelerations(want, p);
  e.acceleration = compare_same_state(got, want, p).acceleration;
  return e;
}

TEST(Evict, ForcesWithANonEmptyListAreNaives) {
  Params p;
  p.h = 0.02f;
  p.evict_every = 1000;
  p.evict_margin = 0.02f;
  const ParticleState<float> start = moving_dam(p, 1200);
  for (const EvictFault fault : {EvictFault::none, EvictFault::skip_queue}) {
    EvictRung<float> sim(RungConfig{p}, fault);
    sim.load(start);
    PhaseTimes times;
    for (int step = 0; step < 30; ++step) ASSERT_FALSE(timed_step(sim, false, p.dt, times));
    const SameStateErrors e = errors_now(sim, p);
    ASSERT_GT(sim.eviction_list_length(), 10u) << "the dam must have evicted particles by now";
    if (fault == EvictFault::none) {
      EXPECT_TRUE(e.pass()) << e.describe();
    } else {
      EXPECT_FALSE(e.pass()) << "a list no box checks must fail the gate: " << e.describe();
    }
  }
}

TEST(Evict, ReGridsEveryKStepsAndCountsItsList) {
  Params p;
  p.h = 0.05f;
  for (const int every : {1, 10}) {
    p.evict_every = every;
    EvictRung<float> sim(RungConfig{p});
    sim.load(initial_state<float>(p));
    PhaseTimes times;
    for (int step = 0; step < 30; ++step) ASSERT_FALSE(timed_step(sim, step == 0, p.dt, times));
    Counters t = sim.counters();
    EXPECT_EQ(t["force_passes_total"], 30);
    // the first pass follows the load; the pass after every K-th step re-grids
    EXPECT_EQ(t["regrids_total"], every == 1 ? 29 : 2) << "K = " << every;
    if (every == 1) {
      EXPECT_EQ(t["evicted_total"], 0);
    }
  }
}

TEST(Evict, ParametersAreRangeChecked) {
  for (const auto& [every, margin] : std::vector<std::pair<int, float>>{
           {0, 0.2f}, {-3, 0.2f}, {100001, 0.2f}, {10, -0.01f}, {10, 2.01f}, {10, NAN}}) {
    Params p;
    p.evict_every = every;
    p.evict_margin = margin;
    EXPECT_THROW(validate(p), BadInput) << every << ", " << margin;
  }
  Params edges;
  edges.evict_every = 1;
  edges.evict_margin = 0;
  EXPECT_NO_THROW(validate(edges));
  edges.evict_every = 100000;
  edges.evict_margin = 2;
  EXPECT_NO_THROW(validate(edges));

  const CommandResult bench = run_command(bin("sph_bench") + " --evict-every=0 --rungs=evict");
  EXPECT_EQ(bench.exit_status, 2) << bench.output;
  EXPECT_NE(bench.output.find("--evict-every got '0'"), std::string::npos) << bench.output;
  const CommandResult margin = run_command(bin("sph_bench") + " --evict-margin=-1 --rungs=evict");
  EXPECT_EQ(margin.exit_status, 2) << margin.output;
  EXPECT_NE(margin.output.find("0 <= M <= 2"), std::string::npos) << margin.output;

  // a run reports its re-grids and list in --json
  const CommandResult run =
      run_command(bin("sph-evict") + " -F 3 -f 10 --no-output --json --evict-every 4 --evict-margin 0.1");
  EXPECT_EQ(run.exit_status, 0) << run.output;
  EXPECT_NE(run.output.find("\"counters\":{\"evict_every\":4,\"evict_margin\":0.1"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("\"regrids_total\":5"), std::string::npos) << run.output;
}

}  // namespace
}  // namespace sph::test
