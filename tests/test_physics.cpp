// Physics sanity of the shared core: the scene's particle counts and normalised masses (docs/physics.md, the model),
// the poly6 kernel's normalisation, momentum conservation of the pair forces, and invariants of a run.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "common/kernels.hpp"
#include "common/scene.hpp"
#include "common/sphview.hpp"
#include "support.hpp"

namespace sph::test {
namespace {

Params with_h(float h) {
  Params p;
  p.h = h;
  return p;
}

TEST(Scene, DamBreakParticleCountsMatchTheStarter) {
  EXPECT_EQ(place_particles<float>(Scene::dam, 5e-2f).n, 169u);
  EXPECT_EQ(place_particles<float>(Scene::dam, 2e-2f).n, 1089u);
  EXPECT_EQ(place_particles<float>(Scene::dam, 1e-2f).n, 4225u);
  EXPECT_EQ(place_particles<float>(Scene::dam, 5e-3f).n, 16900u);
}

TEST(Scene, CountEstimateIsAnUpperBound) {
  for (float h : {5e-2f, 2e-2f, 1e-2f, 5e-3f, 2e-3f}) {
    for (Scene scene : all_scenes()) {
      const double placed = static_cast<double>(place_particles<float>(scene, h).n);
      EXPECT_GE(estimate_particle_count(scene, h), placed) << scene_name(scene) << " h=" << h;
      EXPECT_LE(estimate_particle_count(scene, h), 1.3 * placed + 50) << scene_name(scene) << " h=" << h;
    }
  }
}

TEST(Scene, NormalisedMassesMatchTheStartersCheckValues) {
  // Exact float equality: the grouping m * ((rho0 * S1) / S2) matters at h = 2e-2 (docs/physics.md, the arithmetic a
  // bit-exact port keeps).
  EXPECT_EQ(initial_state<float>(with_h(5e-2f)).mass, 1.56796372f);
  EXPECT_EQ(initial_state<float>(with_h(2e-2f)).mass, 0.248467907f);
  EXPECT_EQ(initial_state<float>(with_h(1e-2f)).mass, 0.0619275086f);
}

TEST(Scene, LatticeIsXMajorAndTheDropIsACircle) {
  const auto dam = place_particles<float>(Scene::dam, 5e-2f);
  EXPECT_EQ(dam.x[0], 0.0f);
  EXPECT_EQ(dam.x[1], 0.0f);
  EXPECT_EQ(dam.x[2], 0.0f);  // second particle: same x, next y
  EXPECT_GT(dam.x[3], 0.0f);
  const auto drop = place_particles<float>(Scene::drop, 2e-2f);
  ASSERT_GT(drop.n, 500u);
  for (std::size_t i = 0; i < drop.n; ++i) {
    const double dx = drop.x[2 * i] - 0.5, dy = drop.x[2 * i + 1] - 0.3;
    EXPECT_LT(dx * dx + dy * dy, 0.25 * 0.25 + 1e-6);
  }
}

TEST(Kernels, Poly6DensityKernelIntegratesToOneOverItsDisc) {
  // rho = C sum (h^2 - r^2)^3 with m = 1 is a kernel of unit mass: integral of C (h^2 - r^2)^3 over r < h = 1.
  const float h = 0.05f;
  const KernelConstants<double> K(1.0, h, 1000, 1e3f, 0.1f, 9.8f);
  const int cells = 800;
  const double d = 2.0 * h / cells;
  double integral = 0;
  for (int i = 0; i < cells; ++i) {
    for (int j = 0; j < cells; ++j) {
      const double dx = -h + (i + 0.5) * d, dy = -h + (j + 0.5) * d;
      double rho_ij = 0;
      if (density_contribution(dx, dy, K, rho_ij)) integral += rho_ij * d * d;
    }
  }
  EXPECT_NEAR(integral, 1.0, 1e-4);
  // and the self term is the kernel at r = 0
  EXPECT_DOUBLE_EQ(K.self_density, K.density_scale * std::pow(K.h2, 3));
}

template <class Real>
void expect_momentum_conserved(double relative_tolerance) {
  Params p;
  p.g = 0;  // no gravity; walls play no part in the pair forces
  p.h = 0.05f;
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> pos(0.3f, 0.7f), vel(-1.0f, 1.0f);
  ParticleState<Real> s(400);
  s.mass = static_cast<Real>(0.3);
  for (std::size_t i = 0; i < 2 * s.n; ++i) s.x[i] = pos(rng), s.v[i] = vel(rng);
  auto sim = make_rung<Real>(rung_entry("naive"), p);
  sim->load(s);
  PhaseTimes times;
  sim->compute_forces(times);
  sim->store(s);
  double total[2] = {0, 0}, magnitude = 0;
  for (std::size_t i = 0; i < s.n; ++i) {
    for (int d = 0; d < 2; ++d) {
      total[d] += s.mass * s.a[2 * i + d];
      magnitude += std::abs(s.mass * s.a[2 * i + d]);
    }
  }
  ASSERT_GT(magnitude, 1.0);
  EXPECT_LT(std::abs(total[0]), relative_tolerance * magnitude);
  EXPECT_LT(std::abs(total[1]), relative_tolerance * magnitude);
}

TEST(Kernels, PairForcesConserveMomentumToRounding) {
  expect_momentum_conserved<float>(1e-6);
  expect_momentum_conserved<double>(1e-14);
}

TEST(Run, ParticleCountAndMassStayConstant) {
  Params p;
  const auto initial = initial_state<float>(p);
  auto sim = make_rung<float>(rung_entry("naive"), p);
  sim->load(initial);
  PhaseTimes times;
  for (int step = 0; step < 2000; ++step) {
    sim->compute_forces(times);
    sim->integrate(step == 0, p.dt, times);
  }
  ParticleState<float> after;
  sim->store(after);
  EXPECT_EQ(after.n, initial.n);
  EXPECT_EQ(after.mass, initial.mass);
  EXPECT_EQ(after.x.size(), 2 * initial.n);

  TempDir dir;
  ASSERT_EQ(run_command(bin("sph-naive") + " -F 5 -f 20 -o " + dir.file("r.out")).exit_status, 0);
  const SphViewFile file = read_sphview(dir.file("r.out"));
  EXPECT_EQ(file.n, 169u);
  EXPECT_EQ(file.frames.size(), 5u);
}

TEST(Run, DoublePrecisionNaiveStaysCloseToFloatOverAShortHorizon) {
  TempDir dir;
  ASSERT_EQ(run_command(bin("sph-naive") + " -F 2 -f 100 -o " + dir.file("f.out")).exit_status, 0);
  ASSERT_EQ(run_command(bin("sph-naive-f64") + " -F 2 -f 100 -o " + dir.file("d.out")).exit_status, 0);
  const auto f = read_sphview(dir.file("f.out")), d = read_sphview(dir.file("d.out"));
  double worst = 0;
  for (std::size_t i = 0; i < f.frames[1].size(); ++i)
    worst = std::max(worst, double(std::abs(f.frames[1][i] - d.frames[1][i])));
  EXPECT_GT(worst, 0.0) << "the double build produced float's bits: is it really double?";
  // ~1e-7 at frame 1 between rounding-level variants (docs/physics.md: facts used for validation).
  EXPECT_LT(worst, 1e-5);
}

}  // namespace
}  // namespace sph::test
