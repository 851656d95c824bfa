// The stability matrix: hard cases run against every registered rung, each with its expected outcome.
//  - coincident particles (r = 0): a defined result (no pressure term for the pair), the same in every rung;
//  - particles exactly on box boundaries and on the walls (x = 1.0, y = 0);
//  - all particles in one box; one particle; h >= 0.5 (a grid of one or two boxes);
//  - very small h (n >= 1e5, dt scaled);
//  - the walls' corner-reflection escape (docs/physics.md, the model; allowed by the check, identical in every rung);
//  - a time step beyond the stability limit: reported by the check at the step it happens.
// The largest stable c0*dt/h per scene and rung is measured by study.stability (bench/study/stability.py) (README
// "Stability").
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "bench/workload.hpp"
#include "common/grid.hpp"
#include "common/reference.hpp"
#include "common/sphview.hpp"
#include "common/validate.hpp"
#include "support.hpp"

namespace sph::test {
namespace {

class Stability : public ::testing::TestWithParam<std::string> {
 protected:
  [[nodiscard]] const RungEntry& entry() const { return rung_entry(GetParam()); }
  [[nodiscard]] bool is(const char* ident) const { return GetParam() == ident; }
};

// Steps `sim` from its loaded state, as the driver does; returns the first failed check, if any.
std::optional<CheckFailure> run_steps(Simulation<float>& sim, const Params& p, int steps, bool first = true) {
  PhaseTimes times;
  for (int step = 0; step < steps; ++step)
    if (auto failure = timed_step(sim, first && step == 0, p.dt, times)) return failure;
  return std::nullopt;
}

ParticleState<float> stored(const Simulation<float>& sim) {
  ParticleState<float> s;
  sim.store(s);
  return s;
}

double max_position_difference(const ParticleState<float>& a, const ParticleState<float>& b) {
  double largest = 0;
  for (std::size_t i = 0; i < a.x.size(); ++i) largest = std::max(largest, double(std::abs(a.x[i] - b.x[i])));
  return largest;
}

// ---- coincident particles ------------------------------------------------------------------------------

// A fallen dam with particle 1 put exactly on particle 0 (same position and velocity). The starter would
// divide by q = 0 and fill the state with NaN; here the pair's pressure term is defined as zero
// (common/kernels.hpp), so both particles get the same, finite force, and every rung matches the
// reference. Once rounding separates them by any r > 0 the ordinary pressure term acts (and pushes an
// overpressured pair apart); the run goes on cleanly.
TEST_P(Stability, CoincidentParticlesGetTheDefinedResultInEveryRung) {
  const Params p;
  ParticleState<float> s = fallen_dam<float>(p, 1000);
  for (int d = 0; d < 2; ++d) {
    s.x[2 + d] = s.x[d];
    s.v[2 + d] = s.v[d];
    s.vh[2 + d] = s.vh[d];
  }
  auto sim = make_rung<float>(entry(), p);
  const SameStateErrors errors = gated_state_errors(entry().info->gate, *sim, s, p);
  EXPECT_TRUE(errors.pass()) << errors.describe();
  const ParticleState<float> forces = stored(*sim);
  for (float a : forces.a) ASSERT_TRUE(std::isfinite(a));
  const double scale = std::hypot(forces.a[0], forces.a[1]) + p.g;
  EXPECT_NEAR(forces.a[0], forces.a[2], 1e-5 * scale);
  EXPECT_NEAR(forces.a[1], forces.a[3], 1e-5 * scale);

  sim->load(s);
  const auto failure = run_steps(*sim, p, 200, false);
  EXPECT_FALSE(failure) << failure->describe();
  for (float x : stored(*sim).x) ASSERT_TRUE(std::isfinite(x));
}

// ---- box boundaries and walls --------------------------------------------------------------------------

// A fallen dam whose particles near a box boundary or a wall are moved exactly onto it (x = k * box,
// x = 1.0, y = 0): the rung's forces match the reference, and 50 steps follow Naive's to 1e-5.
TEST_P(Stability, ParticlesExactlyOnBoxBoundariesAndWallsRunLikeNaive) {
  const Params p;
  ParticleState<float> s = fallen_dam<float>(p, 3000);
  const GridGeometry grid(p.h);
  const double box = grid.box_size();
  int snapped = 0;
  for (std::size_t i = 0; i < s.n; ++i) {
    for (int d = 0; d < 2; ++d) {
      float& x = s.x[2 * i + d];
      const double nearest = std::min(1.0, std::round(x / box) * box);
      if (std::abs(x - nearest) < 2e-3) x = static_cast<float>(nearest), ++snapped;
      if (x > 1 - 2e-3f) x = 1.0f, ++snapped;
    }
  }
  ASSERT_GT(snapped, 10);
  auto sim = make_rung<float>(entry(), p);
  const SameStateErrors errors = gated_state_errors(entry().info->gate, *sim, s, p);
  EXPECT_TRUE(errors.pass()) << errors.describe();
  auto naive = make_rung<float>(rung_entry("naive"), p);
  sim->load(s);
  naive->load(s);
  const auto failure = run_steps(*sim, p, 50, false);
  ASSERT_FALSE(failure) << failure->describe();
  ASSERT_FALSE(run_steps(*naive, p, 50, false));
  EXPECT_LE(max_position_difference(stored(*sim), stored(*naive)), 1e-5);
}

// ---- all in one box, one particle, h >= 0.5 -------------------------------------------------------------

TEST_P(Stability, AllParticlesInOneBoxMatchTheReference) {
  const Params p;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.40f, 0.40f + p.h / 3);  // every pair within h
  ParticleState<float> s(40);
  s.mass = 0.05f;
  for (float& x : s.x) x = u(rng);
  auto sim = make_rung<float>(entry(), p);
  const SameStateErrors errors = gated_state_errors(entry().info->gate, *sim, s, p);
  EXPECT_TRUE(errors.pass()) << errors.describe();
  EXPECT_EQ(sim->interacting_pairs().size(), 40u * 39 / 2);
}

// One particle in free fall: nothing but gravity and leapfrog, bit for bit as Naive, and within
// rounding of y0 - g t^2 / 2.
TEST_P(Stability, OneParticleFallsFreelyAsNaiveDoes) {
  const Params p;
  ParticleState<float> s(1);
  s.mass = 1;
  s.x = {0.3f, 0.9f};
  auto sim = make_rung<float>(entry(), p);
  auto naive = make_rung<float>(rung_entry("naive"), p);
  sim->load(s);
  naive->load(s);
  ASSERT_FALSE(run_steps(*sim, p, 1000));
  ASSERT_FALSE(run_steps(*naive, p, 1000));
  const ParticleState<float> got = stored(*sim);
  EXPECT_EQ(got.x, stored(*naive).x);
  const double t = 1000 * static_cast<double>(p.dt);
  EXPECT_NEAR(got.x[1], 0.9 - 0.5 * p.g * t * t, 1e-4);
  EXPECT_EQ(got.x[0], 0.3f);
}

// h = 0.5 to 1: the grid is one or two boxes a side, every particle sees every other. 200 steps of the
// dam follow Naive to 1e-5.
TEST_P(Stability, LargeHGridsOfOneOrTwoBoxesRunLikeNaive) {
  for (float h : {0.5f, 0.6f, 1.0f}) {
    Params p;
    p.h = h;
    const ParticleState<float> s = initial_state<float>(p);
    ASSERT_GE(s.n, 1u) << h;
    auto sim = make_rung<float>(entry(), p);
    auto naive = make_rung<float>(rung_entry("naive"), p);
    sim->load(s);
    naive->load(s);
    const auto failure = run_steps(*sim, p, 200);
    ASSERT_FALSE(failure) << "h = " << h << ": " << failure->describe();
    ASSERT_FALSE(run_steps(*naive, p, 200));
    EXPECT_LE(max_position_difference(stored(*sim), stored(*naive)), 1e-5) << "h = " << h;
  }
}

// ---- very small h ------------------------------------------------------------------------------------

// h = 2e-3: n = 105,625, dt scaled to 2e-5 (c0 dt / h = 0.32). SingleAlloc's reservation (n slots in each
// of its boxes) must be refused before any work; every other rung matches the reference on the lattice
// and steps cleanly. Naive's O(n^2) pass and Binned's O(n x boxes) assignment take 15-40 s here, too
// long under the sanitizers.
TEST_P(Stability, VerySmallHWithOverAHundredThousandParticles) {
  const Params p = workload_params(2e-3f);
  const std::size_t n = place_particles<float>(p.scene, p.h).n;
  ASSERT_GE(n, 100000u);
  if (is("singlealloc")) {
    EXPECT_THROW(entry().make_float(RungConfig{p, n}), BadInput);
    return;
  }
#if defined(__SANITIZE_ADDRESS__)
  if (is("naive") || is("binned"))
    GTEST_SKIP() << "O(n^2) (Naive) or O(n boxes) (Binned) at n = 1e5 under AddressSanitizer; the plain build runs it";
#endif
  auto sim = entry().make_float(RungConfig{p, n});
  const ParticleState<float> s = initial_state<float>(p);
  const SameStateErrors errors = gated_state_errors(entry().info->gate, *sim, s, p);
  EXPECT_TRUE(errors.pass()) << errors.describe();
  PhaseTimes times;
  sim->load(s);
  sim->compute_forces(times);
  sim->integrate(true, p.dt, times);
  const auto failure = sim->check();
  EXPECT_FALSE(failure) << failure->describe();
}

// ---- the corner escape -------------------------------------------------------------------------------

// The starter's walls (docs/physics.md, the model): a particle that hits the left wall late in a step and the floor
// early in it ends outside: the floor's scale-back moves x along the already reversed vx, by about 0.19 |vx_before| dt
// (2.4e-5 with vx = -1, 1.2e-4 with vx = -5 at dt = 1e-4). Every rung must produce Naive's bits, keep
// binning the particle (the grid clamps) and pass the check, whose allowance grows with |v| dt for
// exactly this defect. A particle put 1e-3 outside, moving slowly, is an escape and is reported.
TEST_P(Stability, CornerReflectionEscapeIsTheStartersAndIsAllowed) {
  const Params p;
  for (float vx : {-1.0f, -5.0f}) {
    ParticleState<float> s(1);
    s.mass = 1;
    s.x = {-vx * 0.99e-4f, 1e-6f};  // reaches the left wall just before the end of the step
    s.v = {vx, -10.0f};
    s.vh = s.v;
    auto naive = make_rung<float>(rung_entry("naive"), p);
    auto sim = make_rung<float>(entry(), p);
    naive->load(s);
    sim->load(s);
    ASSERT_FALSE(run_steps(*naive, p, 1, false));
    const auto failure = run_steps(*sim, p, 1, false);
    EXPECT_FALSE(failure) << failure->describe();
    const ParticleState<float> want = stored(*naive), got = stored(*sim);
    EXPECT_EQ(got.x, want.x) << "vx = " << vx;
    EXPECT_LT(want.x[0], 0.0f) << "the starter's corner defect";
    EXPECT_LT(want.x[0], vx == -1.0f ? -2e-5f : -1.1e-4f) << "vx = " << vx;
    EXPECT_FALSE(run_steps(*sim, p, 20, false)) << "binning a particle just outside must work";
  }
  ParticleState<float> out(1);
  out.mass = 1;
  out.x = {-1e-3f, 0.5f};
  out.v = {-0.1f, 0.0f};
  out.vh = out.v;
  auto sim = make_rung<float>(entry(), p);
  sim->load(out);
  const auto failure = sim->check();
  ASSERT_TRUE(failure);
  EXPECT_EQ(failure->field, "x");
  EXPECT_EQ(failure->reason, "outside the box");
}

// ---- beyond the stability limit ---------------------------------------------------------------------------

// dt = 2e-3 at h = 0.05: c0 dt / h = 1.26, four times docs/physics.md's acoustic limit and above the largest stable
// value measured for every scene and rung (docs/stability.md). The run must end with a failed check (exit
// 3) whose message names the step, the particle, the field and its value, the acoustic diagnosis on stderr,
// exactly the whole frames written before that step, all finite, and a --final-state file that holds the
// state the check refused: the named particle with the named value. Each of these is read from the
// executable's own output and checked against an independent count or file, so each can fail.
struct ReportedFailure {
  long long step = 0;
  std::size_t particle = 0;
  std::string field;
  double value = 0;
};

/// "state check failed at step S (t = T): particle P, FIELD = VALUE (reason)" -> its parts, or nothing.
/// (Parsed by hand: GCC 12 warns inside <regex> under the sanitizers, and CI builds with -Werror.)
std::optional<ReportedFailure> parse_failure(const std::string& output) {
  const std::string lead = "state check failed at step ";
  const std::size_t at = output.find(lead);
  if (at == std::string::npos) return std::nullopt;
  std::istringstream in(output.substr(at + lead.size()));
  ReportedFailure f;
  std::string skip, field, equals, value;
  if (!(in >> f.step)) return std::nullopt;
  std::getline(in, skip, ':');  // " (t = T)"
  if (!(in >> skip >> f.particle) || skip != "particle") return std::nullopt;
  in.ignore(1);  // the comma after the particle
  if (!(in >> f.field >> equals >> value) || equals != "=") return std::nullopt;
  try {
    f.value = std::stod(value);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  return f;
}

TEST_P(Stability, TimeStepBeyondTheLimitIsReportedAtTheStepItHappens) {
  TempDir dir;
  const std::string out = dir.file("unstable.out"), state = dir.file("refused.csv");
  const int steps_per_frame = 5;
  const CommandResult r = run_command(bin("sph-" + GetParam()) + " -t 2e-3 -f " + std::to_string(steps_per_frame) +
                                      " -F 200 -o " + out + " --final-state " + state);
  ASSERT_EQ(r.exit_status, 3) << r.output;
  const auto reported = parse_failure(r.output);
  ASSERT_TRUE(reported) << "no step, particle, field and value in: " << r.output;
  EXPECT_NE(r.output.find("beyond the acoustic stability limit: c0*dt/h = 1.26"), std::string::npos) << r.output;

  // The frames: frame 0, then (after the starter's separate first step) one after every steps_per_frame
  // steps, frame f after step 1 + f steps_per_frame; so a failure at step S >= 2 leaves
  // 1 + (S - 2) / steps_per_frame of them, all finite and in the box.
  const SphViewFile file = read_sphview(out);
  ASSERT_GE(reported->step, 2);
  EXPECT_EQ(static_cast<long long>(file.frames.size()), 1 + (reported->step - 2) / steps_per_frame)
      << "failure at step " << reported->step;
  for (const auto& frame : file.frames)
    for (float x : frame) ASSERT_TRUE(std::isfinite(x) && x > -0.01f && x < 1.01f);
  EXPECT_NE(r.output.find(std::to_string(file.frames.size()) + " whole frames were written"), std::string::npos)
      << r.output;

  // The refused state: the reported particle's row holds the reported value (to the message's 9 digits).
  std::ifstream csv(state);
  std::string line;
  ASSERT_TRUE(std::getline(csv, line)) << "empty --final-state";
  ASSERT_EQ(line, "id,x,y,vx,vy,rho,p");
  std::vector<double> row;
  while (std::getline(csv, line)) {
    if (std::stoul(line) != reported->particle) continue;
    std::stringstream fields(line);
    for (std::string f; std::getline(fields, f, ',');) row.push_back(std::stod(f));
  }
  ASSERT_EQ(row.size(), 7u) << "particle " << reported->particle << " not in " << state;
  const std::map<std::string, double> value_of = {{"x", row[1]},   {"y", row[2]},
                                                  {"vx", row[3]},  {"vy", row[4]},
                                                  {"rho", row[5]}, {"speed", std::hypot(row[3], row[4])}};
  ASSERT_TRUE(value_of.count(reported->field)) << "field " << reported->field << " is not in the CSV";
  EXPECT_NEAR(value_of.at(reported->field), reported->value, 1e-6 * std::abs(reported->value) + 1e-12)
      << "the --final-state file is not the state the check refused";

  // In-process, the same rung fails at the same step, and the step before it passed the check.
  Params p;
  p.dt = 2e-3f;
  const auto run = run_observed<float>(entry(), p, 1000, 1);
  ASSERT_TRUE(run.failure);
  EXPECT_EQ(run.failure->step, reported->step);
  EXPECT_EQ(run.failure->particle, reported->particle);
}

INSTANTIATE_TEST_SUITE_P(Registry, Stability, ::testing::ValuesIn(rung_idents()), rung_param_name);

}  // namespace
}  // namespace sph::test
