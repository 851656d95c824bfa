// Scenes and the physics they declare: each scene's terms, the compiled-apart inviscid kernel, the
// weightless and wall-less cases, and validation against experiment and hydrostatics (docs/physics.md, facts used for
// validation).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "common/kernels.hpp"
#include "common/reference.hpp"
#include "common/validate.hpp"
#include "support.hpp"

namespace sph::test {
namespace {

Params scene_params(Scene scene, float h = 5e-2f) {
  Params p;
  p.scene = scene;
  p.h = h;
  return p;
}

// ---- declarations ---------------------------------------------------------------------------------

TEST(ScenePhysics, EachSceneDeclaresItsTermsAndZeroCoefficientsDropThem) {
  for (Scene scene : {Scene::dam, Scene::drop, Scene::dam_mm, Scene::still}) {
    const Physics p = scene_params(scene).physics();
    EXPECT_TRUE(p.gravity && p.viscosity && p.walls) << scene_name(scene);
  }
  const Physics blob = scene_params(Scene::blob).physics();
  EXPECT_FALSE(blob.gravity);
  EXPECT_TRUE(blob.viscosity);
  EXPECT_FALSE(blob.walls);

  Params inviscid = scene_params(Scene::dam);
  inviscid.mu = 0;
  EXPECT_FALSE(inviscid.physics().viscosity);
  EXPECT_FALSE(KernelConstants<float>(1.0f, inviscid).viscous);
  Params weightless = scene_params(Scene::dam);
  weightless.g = 0;
  EXPECT_FALSE(weightless.physics().gravity);
  // A scene without gravity has no gravity in its constants, whatever g holds.
  EXPECT_EQ(KernelConstants<float>(1.0f, scene_params(Scene::blob)).gravity, 0.0f);
}

TEST(ScenePhysics, EverySceneHasParticlesAndAnHonestCountEstimate) {
  for (Scene scene : all_scenes()) {
    for (float h : {5e-2f, 1e-2f, 2e-3f}) {
      const double placed = static_cast<double>(place_particles<float>(scene, h).n);
      EXPECT_GT(placed, 0) << scene_name(scene);
      EXPECT_GE(estimate_particle_count(scene, h), placed) << scene_name(scene) << " h=" << h;
      EXPECT_LE(estimate_particle_count(scene, h), 1.3 * placed + 50) << scene_name(scene) << " h=" << h;
    }
    ASSERT_TRUE(find_scene(scene_name(scene)).has_value());
    EXPECT_EQ(*find_scene(scene_name(scene)), scene);
  }
  EXPECT_FALSE(find_scene("lake").has_value());
}

// ---- the kernel-to-spacing ratio -----------------------------------------------------------------------

// --spacing-ratio R places the lattice at h / R: the starter's 1.3 gives its own bits (the reference test
// holds the sha256), a larger ratio packs more particles into every kernel. The count grows as R^2 and the
// neighbours within h as about pi R^2 (4, 12, 28 at 1.3, 2, 3 on the lattice, inside the fluid), the mass is
// normalised so the start is at rest density, and the estimate used to refuse too large runs still bounds it.
TEST(SpacingRatio, MoreParticlesPerKernelAtRestDensity) {
  const double starter_count = static_cast<double>(place_particles<float>(Scene::dam, 0.02f).n);
  EXPECT_EQ(place_particles<float>(Scene::dam, 0.02f, 1.3).x, place_particles<float>(Scene::dam, 0.02f).x);
  struct Expectation {
    double ratio, neighbours_lo, neighbours_hi;
  };
  for (const Expectation e : {Expectation{1.3, 3, 5}, Expectation{2, 10, 14}, Expectation{3, 24, 30}}) {
    Params p = scene_params(Scene::dam);
    p.h = 0.02f;
    p.spacing_ratio = e.ratio;
    const ParticleState<float> s = initial_state<float>(p);
    const double n = static_cast<double>(s.n);
    EXPECT_NEAR(n / starter_count, (e.ratio / 1.3) * (e.ratio / 1.3), 0.1 * (e.ratio / 1.3) * (e.ratio / 1.3))
        << "R = " << e.ratio;
    EXPECT_GE(estimate_particle_count(Scene::dam, p.h, e.ratio), n) << "R = " << e.ratio;
    // Neighbours of the particles away from the fluid's edges (x, y in [0.2, 0.3]).
    const auto pairs = brute_force_pairs(s, p.h);
    std::vector<int> count(s.n, 0);
    for (const auto& [i, j] : pairs) ++count[i], ++count[j];
    double inner = 0, inner_sum = 0;
    for (std::size_t i = 0; i < s.n; ++i) {
      const float x = s.x[2 * i], y = s.x[2 * i + 1];
      if (x > 0.2f && x < 0.3f && y > 0.2f && y < 0.3f) inner += 1, inner_sum += count[i];
    }
    ASSERT_GT(inner, 0);
    EXPECT_GE(inner_sum / inner, e.neighbours_lo) << "R = " << e.ratio;
    EXPECT_LE(inner_sum / inner, e.neighbours_hi) << "R = " << e.ratio;
    ParticleState<float> rho = s;
    reference_density(rho, p);
    double mean = 0;
    for (float r : rho.rho) mean += r;
    mean /= n;
    EXPECT_NEAR(mean, p.rho0, 0.05 * p.rho0) << "R = " << e.ratio << ": the mass normalisation";
  }
}

// ---- the inviscid kernel ----------------------------------------------------------------------------

// Random pairs within h with random velocities and densities: the kernel without the viscosity term
// must equal the full kernel run with mu = 0 (value equality: only the sign of a zero may differ), and
// must differ from it when mu != 0 (so the comparison can fail).
TEST(ScenePhysics, InviscidKernelEqualsTheViscousKernelWithZeroViscosity) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> offset(-0.05f, 0.05f), velocity(-2, 2), density(900, 1100);
  const KernelConstants<float> zero_mu(0.5f, 0.05f, 1000, 1e3f, 0.0f, 9.8f);
  const KernelConstants<float> with_mu(0.5f, 0.05f, 1000, 1e3f, 0.1f, 9.8f);
  int pairs = 0, differing = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const float dx = offset(rng), dy = offset(rng), dvx = velocity(rng), dvy = velocity(rng);
    const float rho_i = density(rng), rho_j = density(rng);
    float fx_inv, fy_inv, fx_full, fy_full, fx_mu = 0, fy_mu = 0;
    const bool near = force_contribution(InviscidPairs{}, dx, dy, dvx, dvy, rho_i, rho_j, zero_mu, fx_inv, fy_inv);
    ASSERT_EQ(near, force_contribution(ViscousPairs{}, dx, dy, dvx, dvy, rho_i, rho_j, zero_mu, fx_full, fy_full));
    if (!near) continue;
    ++pairs;
    EXPECT_EQ(fx_inv, fx_full);
    EXPECT_EQ(fy_inv, fy_full);
    ASSERT_TRUE(force_contribution(ViscousPairs{}, dx, dy, dvx, dvy, rho_i, rho_j, with_mu, fx_mu, fy_mu));
    if (fx_mu != fx_inv || fy_mu != fy_inv) ++differing;
  }
  EXPECT_GT(pairs, 10000);
  EXPECT_EQ(differing, pairs);
}

// Every rung with -v 0 (so every rung dispatches to its inviscid force pass) against the reference,
// which then runs the inviscid kernel too. The speed of the two passes is bench/bench_physics.cpp's.
TEST(ScenePhysics, EveryRungRunsTheInviscidKernelLikeTheReference) {
  Params p = scene_params(Scene::dam);
  const ParticleState<float> moving = fallen_dam<float>(p, 1500);  // velocities are not zero
  p.mu = 0;
  for (const RungEntry& entry : rungs_of(Model::starter)) {
    auto sim = make_rung<float>(entry, p);
    const SameStateErrors errors = gated_state_errors(entry.info->gate, *sim, moving, p);
    EXPECT_TRUE(errors.pass()) << entry.info->ident << ": " << errors.describe();
  }
}

// ---- weightless and wall-less ----------------------------------------------------------------------

// blob declares no gravity: the pair forces are antisymmetric, so the total force is zero (to rounding,
// against the sum of magnitudes), while a scene with gravity sums to -n g.
TEST(ScenePhysics, WeightlessSceneConservesMomentum) {
  for (const RungEntry& entry : rungs_of(Model::starter)) {
    const Params p = scene_params(Scene::blob);
    auto sim = make_rung<float>(entry, p);
    sim->load(initial_state<float>(p));
    PhaseTimes times;
    for (int step = 0; step < 200; ++step) {
      sim->compute_forces(times);
      sim->integrate(step == 0, p.dt, times);
    }
    sim->compute_forces(times);
    ParticleState<float> s;
    sim->store(s);
    double fx = 0, fy = 0, magnitude = 0;
    for (std::size_t i = 0; i < s.n; ++i) {
      fx += s.a[2 * i], fy += s.a[2 * i + 1];
      magnitude += std::hypot(s.a[2 * i], s.a[2 * i + 1]);
    }
    ASSERT_GT(magnitude, 0) << entry.info->ident;
    EXPECT_LT(std::hypot(fx, fy), 1e-5 * magnitude) << entry.info->ident;
  }
}

// A particle moving out through the floor: reflected where the scene has walls, left to go where not.
TEST(ScenePhysics, WallsAreAppliedOnlyWhereTheSceneDeclaresThem) {
  for (const RungEntry& entry : rungs_of(Model::starter)) {
    for (Scene scene : {Scene::dam, Scene::blob}) {
      const Params p = scene_params(scene);
      ParticleState<float> s(1);
      s.mass = 1;
      s.x = {0.5f, 0.001f};
      s.v = {0.0f, -20.0f};
      s.vh = s.v;
      auto sim = make_rung<float>(entry, p);
      sim->load(s);
      PhaseTimes times;
      sim->compute_forces(times);
      sim->integrate(false, 1e-4, times);
      ParticleState<float> out;
      sim->store(out);
      if (scene_physics(scene).walls) {
        EXPECT_GE(out.x[1], 0.0f) << entry.info->ident;
        EXPECT_GT(out.v[1], 0.0f) << entry.info->ident;
      } else {
        EXPECT_LT(out.x[1], 0.0f) << entry.info->ident;
        EXPECT_LT(out.v[1], 0.0f) << entry.info->ident;
        ASSERT_TRUE(sim->check().has_value()) << entry.info->ident << ": it left the box by 1e-3";
      }
    }
  }
}

// ---- validation: Martin & Moyce, Koshizuka & Oka ---------------------------------------------------

struct FrontSample {
  double T, Z;
};
// From bench/study/experiments.py (docs/physics.md, facts used for validation). Martin & Moyce: Z = z/a against
// T = t sqrt(2g/a); Koshizuka & Oka: the same with L = a.
const std::vector<FrontSample> kMartinMoyce = {{0.832, 1.217}, {1.219, 1.474}, {1.997, 2.292}, {2.547, 2.995},
                                               {3.345, 4.134}, {4.034, 4.944}, {4.418, 5.881}};
const std::vector<FrontSample> kKoshizukaOka = {{0, 1.000},     {0.381, 1.111}, {0.769, 1.252},
                                                {1.153, 1.505}, {1.537, 1.892}, {1.935, 2.241},
                                                {2.323, 2.615}, {2.719, 3.003}, {3.096, 3.624}};

// The front x_max / a of dam-mm at h = 1e-2 (dt = 5e-5, c0 dt / h = 0.16), linearly interpolated to each
// tabulated T from 0.8 to 2.6 (the front reaches the right wall, Z = 4, near T = 3.3): within 10% of both
// tables. The front is one leading particle, and chaos moves it: single runs that differ only in
// rounding (five rungs, three 1e-6-spacing perturbations) were measured 5.7% to 10.2% off at their worst
// point. So the assertion is on the mean of a four-run ensemble (the unperturbed run and three
// perturbed at the rounding level), the quantity that does not depend on the last bit. Run for NoState and for the
// rungs whose runs the pages' validation figures come from (ParBin, SimdPar, Rows: docs/validation.md, limit.md).
class Validation : public ::testing::TestWithParam<std::string> {
 protected:
  [[nodiscard]] const RungEntry& entry() const { return rung_entry(GetParam()); }
};

TEST_P(Validation, DamMmFrontFollowsMartinMoyceAndKoshizukaOka) {
  const double a = 0.25, time_scale = std::sqrt(2 * 9.8 / a);
  std::vector<ObservedRun<float>> ensemble;
  for (unsigned seed = 0; seed < 4; ++seed) {
    Params p = scene_params(Scene::dam_mm, 1e-2f);
    p.dt = 5e-5f;
    p.perturb = seed == 0 ? 0.0 : 1e-6;
    p.seed = seed;
    ensemble.push_back(run_observed<float>(entry(), p, 6000, 20));  // t = 0.3, T = 2.66
    ASSERT_FALSE(ensemble.back().failure) << ensemble.back().failure->describe();
  }
  auto simulated_Z = [&](const ObservedRun<float>& run, double T) -> double {
    for (std::size_t k = 1; k < run.t.size(); ++k) {
      const double T0 = run.t[k - 1] * time_scale, T1 = run.t[k] * time_scale;
      if (T1 >= T) {
        const double w = (T - T0) / (T1 - T0);
        return ((1 - w) * run.frames[k - 1].x_max + w * run.frames[k].x_max) / a;
      }
    }
    return std::nan("");
  };
  int compared = 0;
  double worst_member = 0;
  for (const auto* table : {&kMartinMoyce, &kKoshizukaOka}) {
    for (const FrontSample& s : *table) {
      if (s.T < 0.8 || s.T > 2.6) continue;
      double mean = 0;
      for (const auto& run : ensemble) {
        const double Z = simulated_Z(run, s.T);
        mean += Z / ensemble.size();
        worst_member = std::max(worst_member, std::abs(Z / s.Z - 1));
      }
      EXPECT_NEAR(mean / s.Z, 1.0, 0.10) << "T = " << s.T << ": ensemble-mean Z = " << mean << ", experiment " << s.Z;
      ++compared;
    }
  }
  RecordProperty("worst_single_run_relative_error", std::to_string(worst_member));
  EXPECT_EQ(compared, 8);  // 4 points from each table
}

// ---- validation: water at rest -----------------------------------------------------------------------

// still at h = 2e-2 for 1.2 s: nothing leaves, nothing is NaN (the check runs every step), the kinetic
// energy of the initial settling decays, and pressure rises with depth. This scheme has no wall particles
// and about four neighbours per particle, so its pressure is not rho0 g (H - y): at h = 2e-2 the fitted
// slope is about 3 rho0 g and the offset is large (`make validation` plots and reports it). The test
// asserts the sign and a loose magnitude band as a regression guard, not agreement.
TEST_P(Validation, StillWaterStaysPutAndPressureRisesWithDepth) {
  Params p = scene_params(Scene::still, 2e-2f);
  const auto run = run_observed<float>(entry(), p, 12000, 500);
  ASSERT_FALSE(run.failure) << run.failure->describe();
  double peak = 0;
  std::size_t peak_at = 0;
  for (std::size_t k = 0; k < run.frames.size(); ++k)
    if (run.frames[k].kinetic_energy > peak) peak = run.frames[k].kinetic_energy, peak_at = k;
  ASSERT_GT(peak, 0);
  EXPECT_LT(run.t[peak_at], 0.7) << "the settling should peak early";
  EXPECT_LT(run.frames.back().kinetic_energy, 0.7 * peak);
  for (const Observables& o : run.frames) EXPECT_TRUE(std::isfinite(o.kinetic_energy) && std::isfinite(o.rho_mean));

  // Least-squares p = c + slope * y over particles away from the floor and the free surface.
  const ParticleState<float>& s = run.last;
  double sy = 0, sp = 0, syy = 0, syp = 0;
  int counted = 0;
  for (std::size_t i = 0; i < s.n; ++i) {
    const double y = s.x[2 * i + 1];
    if (y < 2 * p.h || y > kStillDepth - 2 * p.h) continue;
    const double pressure = static_cast<double>(p.k) * (static_cast<double>(s.rho[i]) - p.rho0);
    sy += y, sp += pressure, syy += y * y, syp += y * pressure;
    ++counted;
  }
  ASSERT_GT(counted, 100);
  const double slope = (counted * syp - sy * sp) / (counted * syy - sy * sy);
  const double ratio = -slope / (static_cast<double>(p.rho0) * p.g);
  RecordProperty("pressure_slope_over_rho0_g", std::to_string(ratio));
  EXPECT_GT(ratio, 0.5);
  EXPECT_LT(ratio, 5.0);
}

INSTANTIATE_TEST_SUITE_P(QuotedRungs, Validation, ::testing::Values("nostate", "parbin", "simdpar", "rows"));

}  // namespace
}  // namespace sph::test
