// The wcsph model (common/wcsph.hpp): its operators on lattices, a still column, the float rung against the double
// reference with controls that must fail, the neighbour set, and the command line's refusals.
#include <omp.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <optional>

#include "common/observables.hpp"
#include "common/validate.hpp"
#include "common/wcsph.hpp"
#include "support.hpp"
#include "variants/lists/wcsph_kernels.hpp"

namespace sph::test {
namespace {

Params wcsph_params(Scene scene, float h) {
  Params p;
  p.scene = scene;
  p.h = h;
  p.use_wcsph();
  return p;
}

// ---- the operators -------------------------------------------------------------------------------------------

TEST(WcsphKernel, WendlandC2IntegratesToOne) {
  const WendlandC2<double> kernel(0.1);
  // The integral of W over its disc, by the midpoint rule in r: 2 pi r W(r) dr.
  double integral = 0;
  const int steps = 100000;
  const double dr = 2 * kernel.h / steps;
  for (int k = 0; k < steps; ++k) {
    const double r = (k + 0.5) * dr;
    integral += 2 * std::numbers::pi * r * kernel.w(r) * dr;
  }
  EXPECT_NEAR(integral, 1.0, 1e-9);
  EXPECT_EQ(kernel.w(0.2), 0.0);  // support 2h
  EXPECT_EQ(kernel.f(0.2), 0.0);
  // f = -W'/r, checked by a central difference at q = 0.7.
  const double r = 0.07, e = 1e-7;
  EXPECT_NEAR(kernel.f(r), -(kernel.w(r + e) - kernel.w(r - e)) / (2 * e) / r, 1e-6 * kernel.f(r));
}

/// The acceleration the model's momentum equation gives the particle at the centre of a lattice patch whose
/// pressure rises linearly with y (gradient G, no gravity, no walls, at rest), over the exact -G / rho.
double lattice_gradient_ratio(bool hexagonal, double ratio) {
  Params p = wcsph_params(Scene::blob, 0.03f);
  p.spacing_ratio = ratio;
  WcsphConstants c = wcsph_constants(p);
  c.c0 = 50;  // a stiff fluid (the blob's own c0 is 5 m/s), so that the pressures below barely change the density
  c.B = c.c0 * c.c0 * c.rho0 / kTaitExponent;
  const double dp = c.dp;
  const double a = hexagonal ? dp * std::sqrt(2 / std::sqrt(3.0)) : dp;  // the same area per particle
  const double row = hexagonal ? a * std::sqrt(3.0) / 2 : a;
  // Pa/m: p from 60 to 540 Pa over the patch, positive (the model clips negative pressure) and within 0.03% of rho0 in
  // density (so that the particles' volumes m / rho are their lattice cells, as the lattice sums assume)
  const double gradient = 1e3, base = 300;
  std::vector<double> xy;
  const int half = 12;
  for (int j = -half; j <= half; ++j)
    for (int i = -half; i <= half; ++i)
      xy.push_back(0.5 + (i + (hexagonal && (j & 1) ? 0.5 : 0.0)) * a), xy.push_back(0.5 + j * row);
  ParticleState<double> s(xy.size() / 2);
  s.mass = c.mass;
  s.x = xy;
  std::size_t centre = 0;
  for (std::size_t i = 0; i < s.n; ++i) {
    const double y = s.x[2 * i + 1] - 0.5;
    s.rho[i] = tait_density(base + gradient * y, c);
    if (std::hypot(s.x[2 * i] - 0.5, y) < 1e-12) centre = i;
  }
  WcsphRates<double> rates;
  wcsph_forces(s, {}, c, rates);
  return rates.a[2 * centre + 1] / (-gradient / s.rho[centre]);
}

// The list rungs' float equation of state (variants/lists/wcsph_kernels.hpp) against the double formula, from rho0 to
// 5% above it, where the free surface's densities sit within 1e-5 of rho0; the plain float formula is the control.
TEST(WcsphKernel, FloatTaitKeepsItsDigitsAtTheSurface) {
  Params p;
  p.scene = Scene::dam;
  p.use_wcsph();
  const WcsphConstants c = wcsph_constants(p);
  const auto rho0 = static_cast<float>(c.rho0), B = static_cast<float>(c.B);
  const auto inv_rho0 = static_cast<float>(1 / c.rho0);
  double worst = 0, worst_plain = 0;
  for (float rho = std::nextafter(rho0, 2 * rho0); rho < 1.05f * rho0; rho = std::nextafter(rho * 1.0001f, rho0 * 2)) {
    const double want = tait_pressure(rho, c);
    worst = std::max(worst, std::abs(tait_pressure_float(rho, rho0, inv_rho0, B) - want) / want);
    const float ratio = rho * inv_rho0, r2 = ratio * ratio;
    worst_plain = std::max(worst_plain, std::abs(double(B * (r2 * r2 * r2 * ratio - 1)) - want) / want);
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_GT(worst_plain, 1e-3) << "the plain float formula was expected to lose digits near rho0";
  EXPECT_EQ(tait_pressure_float(rho0, rho0, inv_rho0, B), 0.0f);
  EXPECT_EQ(tait_pressure_float(0.99f * rho0, rho0, inv_rho0, B), 0.0f) << "clipped below rho0";
}

TEST(WcsphKernel, PressureGradientIsWithinOnePercentOnBothLatticesAtTheDefaultRatio) {
  for (bool hexagonal : {false, true}) {
    const double ratio = lattice_gradient_ratio(hexagonal, kWcsphSpacingRatio);
    EXPECT_GE(ratio, 0.99) << (hexagonal ? "hexagonal" : "square");
    EXPECT_LE(ratio, 1.01) << (hexagonal ? "hexagonal" : "square");
  }
  // ... and across the accepted range, while below it (R = 1.3) the square lattice sees less than 0.98 of it.
  for (double ratio : {kWcsphMinSpacingRatio, kWcsphMaxSpacingRatio})
    for (bool hexagonal : {false, true})
      EXPECT_GE(lattice_gradient_ratio(hexagonal, ratio), 0.99) << ratio << (hexagonal ? " hexagonal" : " square");
  EXPECT_LT(lattice_gradient_ratio(false, 1.3), 0.98);
}

// ---- a still column ------------------------------------------------------------------------------------------

// H / dp = 20, 0.3 s (about 2,000 steps): the column keeps hydrostatic pressure within a few %, its volume and
// height, and no particle reaches a wall face (the safety-net reflection never fires).
// Every rung of the model (the reference and the list rungs whose runs the limit page times) holds still water.
class WcsphStillRung : public ::testing::TestWithParam<std::string> {};

TEST_P(WcsphStillRung, ColumnStaysHydrostaticAndInsideTheWalls) {
  const Params p = wcsph_params(Scene::still, 0.03f);
  const RungEntry& entry = rung_entry(GetParam());
  const long long steps = static_cast<long long>(0.3 / p.dt);
  const ObservedRun<float> run = run_observed<float>(entry, p, steps, steps);
  ASSERT_FALSE(run.failure) << run.failure->describe();
  const Observables& start = run.frames.front();
  const Observables& end = run.frames.back();
  EXPECT_NEAR(end.volume / start.volume, 1, 5e-3);
  EXPECT_NEAR(end.y_mean / start.y_mean, 1, 5e-3);
  // Pressure against rho0 g (H - y): the least-squares slope and the mean absolute deviation.
  const ParticleState<float>& s = run.last;
  const double rho0g = double(p.rho0) * double(p.g);
  double sy = 0, sp = 0, syy = 0, syp = 0, deviation = 0;
  for (std::size_t i = 0; i < s.n; ++i) {
    const double y = s.x[2 * i + 1], pressure = particle_pressure(s.rho[i], p);
    sy += y, sp += pressure, syy += y * y, syp += y * pressure;
    deviation += std::abs(pressure - rho0g * (kStillDepth - y));
    EXPECT_GT(s.x[2 * i], 0.0f);
    EXPECT_LT(s.x[2 * i], 1.0f);
    EXPECT_GT(s.x[2 * i + 1], 0.0f);
  }
  const double n = static_cast<double>(s.n);
  const double slope = (n * syp - sy * sp) / (n * syy - sy * sy);
  EXPECT_NEAR(-slope / rho0g, 1, 0.03);
  EXPECT_LT(deviation / n / (rho0g * kStillDepth), 0.03);
  auto sim = make_rung<float>(entry, p);
  sim->load(initial_state<float>(p));
  PhaseTimes times;
  for (int step = 0; step < 200; ++step) ASSERT_FALSE(timed_step(*sim, step == 0, p.dt, times));
  const Counters counters = sim->counters();  // the rungs that count reflections (the reference) report none
  if (counters.count("wall_reflections_total")) {
    EXPECT_EQ(counters.at("wall_reflections_total"), 0);
  }
}

INSTANTIATE_TEST_SUITE_P(Wcsph, WcsphStillRung, ::testing::Values("wcsph", "wcsphsimd", "wcsphpar"));

// The starter's model in the same tank settles at several times the hydrostatic slope: the known defect, asserted
// so that a change to it is seen (docs/wcsph.md).
TEST(WcsphStill, TheStartersModelSeesAboutAQuarterOfTheGradient) {
  Params p;
  p.scene = Scene::still;
  p.h = 0.04f;
  const RungEntry& entry = rung_entry("nostate");
  const ObservedRun<float> run = run_observed<float>(entry, p, 6000, 6000);
  ASSERT_FALSE(run.failure) << run.failure->describe();
  const ParticleState<float>& s = run.last;
  double sy = 0, sp = 0, syy = 0, syp = 0;
  for (std::size_t i = 0; i < s.n; ++i) {
    const double y = s.x[2 * i + 1], pressure = particle_pressure(s.rho[i], p);
    sy += y, sp += pressure, syy += y * y, syp += y * pressure;
  }
  const double n = static_cast<double>(s.n);
  const double slope = -(n * syp - sy * sp) / (n * syy - sy * sy) / (double(p.rho0) * double(p.g));
  EXPECT_GT(slope, 1.8);
  EXPECT_LT(slope, 5.5);
}

// ---- the float rung against the double reference -------------------------------------------------------------

/// A dam-mm column after its release: moving, splashing, every term active, walls loaded.
ParticleState<float> released_column(const Params& p, int steps) {
  auto sim = make_rung<double>(rung_entry("wcsph"), p);
  sim->load(initial_state<double>(p));
  PhaseTimes times;
  for (int step = 0; step < steps; ++step) {
    sim->compute_forces(times);
    sim->integrate(step == 0, p.dt, times);
  }
  ParticleState<double> state;
  sim->store(state);
  return convert_state<float>(state);
}

/// Every float rung of the model: the reference's float build and the list rungs (variants/wcsphsimd.cpp, ...).
std::vector<std::string> wcsph_idents() {
  std::vector<std::string> idents;
  for (const RungEntry& entry : rungs_of(Model::wcsph)) idents.push_back(entry.info->ident);
  return idents;
}

class WcsphRung : public ::testing::TestWithParam<std::string> {
 protected:
  [[nodiscard]] const RungEntry& entry() const { return rung_entry(GetParam()); }
};

TEST_P(WcsphRung, AgreesWithTheDoubleReferenceOnAReleasedColumn) {
  const Params p = wcsph_params(Scene::dam_mm, 0.02f);
  const ParticleState<float> moving = released_column(p, 1500);
  auto sim = make_rung<float>(entry(), p);
  const SameStateErrors errors = gated_state_errors(Gate::wcsph, *sim, moving, p);
  EXPECT_TRUE(errors.pass()) << errors.describe();
  EXPECT_LT(errors.acceleration, 1e-5) << errors.describe();  // the margin the page states
  EXPECT_LT(errors.density, 1e-5) << errors.describe();
}

TEST_P(WcsphRung, FindsEveryPairWithinTheSupport) {
  const Params p = wcsph_params(Scene::dam_mm, 0.03f);
  const ParticleState<float> moving = released_column(p, 800);
  auto sim = make_rung<float>(entry(), p);
  sim->load(moving);
  EXPECT_EQ(sim->interacting_pairs(), brute_force_pairs(moving, 2 * p.h));
}

// The dam-mm column for 400 steps (the lists rebuilt on the way: the rebuild count is asserted where reported), with
// the state compared bit for bit at 1-4 threads, and the step's rates gated against the reference at the end.
TEST_P(WcsphRung, SameBitsAtOneToFourThreadsThroughRebuilds) {
  const ThreadCount threads;
  const Params p = wcsph_params(Scene::dam_mm, 0.03f);
  std::optional<ParticleState<float>> first;
  for (int t = 1; t <= 4; ++t) {
    threads.set(t);
    auto sim = make_rung<float>(entry(), p);
    sim->load(initial_state<float>(p));
    PhaseTimes times;
    for (int step = 0; step < 400; ++step) ASSERT_FALSE(timed_step(*sim, step == 0, p.dt, times)) << step;
    const Counters counters = sim->counters();
    if (counters.count("rebuilds_total")) {
      EXPECT_GT(counters.at("rebuilds_total"), 3) << "the lists were rebuilt";
    }
    ParticleState<float> state;
    sim->store(state);
    if (!first) {
      first = state;
      continue;
    }
    EXPECT_EQ(state.x, first->x) << t << " threads";
    EXPECT_EQ(state.v, first->v) << t << " threads";
    EXPECT_EQ(state.rho, first->rho) << t << " threads";
    EXPECT_EQ(state.drho, first->drho) << t << " threads";
    if (entry().info->kind == RungKind::serial) break;
  }
  auto sim = make_rung<float>(entry(), p);
  const SameStateErrors errors = gated_state_errors(Gate::wcsph, *sim, *first, p);
  EXPECT_TRUE(errors.pass()) << errors.describe();
}

INSTANTIATE_TEST_SUITE_P(Wcsph, WcsphRung, ::testing::ValuesIn(wcsph_idents()));

// Negative controls: the same state through a wrong model must fail the gate.
TEST(WcsphGate, WrongTermsFail) {
  const Params p = wcsph_params(Scene::dam_mm, 0.02f);
  const ParticleState<float> moving = released_column(p, 1500);
  auto rates_with = [&](const Params& wrong, bool walls) {
    ParticleState<float> got = moving;
    std::vector<float> wall_xy;
    if (walls)
      for (double w : wcsph_wall_positions(p)) wall_xy.push_back(static_cast<float>(w));
    WcsphRates<float> rates;
    wcsph_forces(moving, wall_xy, wcsph_constants(wrong), rates);
    got.a = rates.a;
    got.drho = rates.drho;
    return wcsph_rate_errors(got, moving, p);
  };
  EXPECT_TRUE(rates_with(p, true).pass()) << "the control's own plumbing";
  Params no_diffusion = p;
  no_diffusion.delta = 0;
  EXPECT_FALSE(rates_with(no_diffusion, true).pass()) << "delta-SPH left out";
  Params no_viscosity = p;
  no_viscosity.alpha = 0;
  EXPECT_FALSE(rates_with(no_viscosity, true).pass()) << "artificial viscosity left out";
  EXPECT_FALSE(rates_with(p, false).pass()) << "walls left out";
}

// ---- the command line ----------------------------------------------------------------------------------------

struct Refusal {
  const char* rung;
  const char* args;
  const char* must_mention;
};

void PrintTo(const Refusal& c, std::ostream* os) { *os << c.rung << " '" << c.args << "'"; }

class WcsphBadInput : public ::testing::TestWithParam<Refusal> {};

TEST_P(WcsphBadInput, ExitTwoWithAMessageAndNoOutputFile) {
  TempDir dir;
  const std::string out = dir.file("never.out"), observed = dir.file("never.csv");
  const CommandResult r =
      run_command(bin(GetParam().rung) + " -o " + out + " --observables " + observed + " " + GetParam().args);
  EXPECT_EQ(r.exit_status, 2) << r.output;
  EXPECT_NE(r.output.find(GetParam().must_mention), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 2) << "one line, and the --help hint: " << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(observed));
}

INSTANTIATE_TEST_SUITE_P(Wcsph, WcsphBadInput,
                         ::testing::Values(Refusal{"sph-naive", "--physics modern", "--physics got 'modern'"},
                                           Refusal{"sph-wcsph", "--spacing-ratio 1.3", "1.4 <= R <= 2.5"},
                                           Refusal{"sph-wcsph", "--spacing-ratio 3", "1.4 <= R <= 2.5"},
                                           Refusal{"sph-wcsph", "--alpha 2", "0 <= alpha <= 1"},
                                           Refusal{"sph-wcsph", "--alpha -0.1", "0 <= alpha <= 1"},
                                           Refusal{"sph-wcsph", "--delta 1.5", "0 <= delta <= 1"},
                                           Refusal{"sph-wcsph", "--scene drop", "a scene the wcsph model runs"},
                                           Refusal{"sph-wcsph", "-k 2000", "-k is the starter's"},
                                           Refusal{"sph-wcsph", "-v 0.1", "-v is the starter's"},
                                           Refusal{"sph-wcsph", "-t 2e-3", "c0 dt / h <= 1"},
                                           Refusal{"sph-wcsph", "--scene still -g 0", "g > 0 under --physics wcsph"},
                                           Refusal{"sph-naive", "--alpha 0.1", "--alpha belongs to --physics wcsph"}));

// A rung given the other model's name refuses before any work: the message says where that model runs.
TEST(WcsphCommandLine, ARungRefusesTheOtherModel) {
  TempDir dir;
  const std::string out = dir.file("never.out");
  for (const auto& [rung, args, where] : {std::tuple{"sph-naive", "--physics wcsph", "sph-wcsph"},
                                          std::tuple{"sph-wcsph", "--physics starter", "sph-naive"}}) {
    const CommandResult r = run_command(bin(rung) + " -o " + out + " " + args);
    EXPECT_EQ(r.exit_status, 2) << r.output;
    EXPECT_NE(r.output.find(where), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(out));
  }
}

TEST(WcsphCommandLine, DefaultsFollowTheModel) {
  std::vector<const char*> argv = {"sph-wcsph", "--scene", "still"};
  const Params p = parse_command_line(static_cast<int>(argv.size()), argv.data(), Model::wcsph).params;
  EXPECT_EQ(p.model, Model::wcsph);
  EXPECT_EQ(p.spacing_ratio, kWcsphSpacingRatio);
  EXPECT_NEAR(wcsph_courant_number(p), kWcsphDefaultCourant, 1e-6);
  std::vector<const char*> starter = {"sph-naive"};
  const Params q = parse_command_line(1, starter.data()).params;
  EXPECT_EQ(q.model, Model::starter);
  EXPECT_EQ(q.spacing_ratio, kStarterSpacingRatio);
  EXPECT_EQ(q.dt, 1e-4f);
}

}  // namespace
}  // namespace sph::test
