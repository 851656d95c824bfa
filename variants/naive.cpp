// Naive (report section III): the CS 5220 starter, the baseline of the whole ladder.
//
// Delta: none; this is the starter. Density and acceleration are O(n^2) upper-triangle loops over all
// pairs (j > i), each pair evaluated once and applied to both particles with opposite signs; leapfrog and
// walls run over the starter's structure-of-arrays state. Arithmetic order and precision are the
// starter's (SPEC sections 3-5): the default run reproduces ../shared/reference/run.out byte for byte.
// Instantiated in float (sph-naive, the study) and double (sph-naive-f64, the accuracy reference).
//
// Report: the reference point of Figs. 2-3; its time per step grows as n^2.
// Expect: fastest of the ladder at 169 particles except the well-tuned binned rungs, then hopeless at
// large n (16900 particles: ~1.4e8 pair tests per evaluation, two evaluations per step).

#include "common/check.hpp"
#include "common/integrate.hpp"
#include "common/kernels.hpp"
#include "common/simulation.hpp"

namespace sph {

template <class Real>
class Naive final : public Simulation<Real> {
 public:
  explicit Naive(const RungConfig& config) : params_(config.params) {}

  void load(const ParticleState<Real>& state) override { s_ = state; }

  void compute_forces(PhaseTimes& times) override {
    PhaseStopwatch watch(times);
    const KernelConstants<Real> K(s_.mass, params_.h, params_.rho0, params_.k, params_.mu, params_.g);
    compute_density(K);
    watch.lap(Phase::density);
    compute_accel(K);
    watch.lap(Phase::force);
  }

  void integrate(bool first, double dt, PhaseTimes& times) override {
    PhaseStopwatch watch(times);
    const std::size_t components = 2 * s_.n;
    if (first) {
      leapfrog_start_arrays(components, s_.x.data(), s_.vh.data(), s_.v.data(), s_.a.data(), dt);
    } else {
      leapfrog_step_arrays(components, s_.x.data(), s_.vh.data(), s_.v.data(), s_.a.data(), dt);
    }
    reflect_walls_arrays(s_.n, s_.x.data(), s_.v.data(), s_.vh.data());
    watch.lap(Phase::integrate);
  }

  [[nodiscard]] std::optional<CheckFailure> check() const override {
    return check_arrays(s_.n, s_.rho.data(), s_.x.data(), s_.v.data(), s_.vh.data(), s_.a.data());
  }

  void store(ParticleState<Real>& out) const override { out = s_; }

  void positions(std::vector<float>& xy) const override { xy.assign(s_.x.begin(), s_.x.end()); }

  [[nodiscard]] std::vector<std::pair<std::uint32_t, std::uint32_t>> interacting_pairs() const override {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
    const Real h2 = static_cast<Real>(params_.h) * static_cast<Real>(params_.h);
    for (std::size_t i = 0; i < s_.n; ++i) {
      for (std::size_t j = i + 1; j < s_.n; ++j) {
        const Real dx = s_.x[2 * i] - s_.x[2 * j];
        const Real dy = s_.x[2 * i + 1] - s_.x[2 * j + 1];
        if (dx * dx + dy * dy < h2) pairs.emplace_back(i, j);
      }
    }
    return pairs;
  }

 private:
  // The starter's compute_density: rho[i] gets j < i terms (as the inner index), its self term, then j > i.
  void compute_density(const KernelConstants<Real>& K) {
    const std::size_t n = s_.n;
    Real* rho = s_.rho.data();
    const Real* x = s_.x.data();
    std::fill(s_.rho.begin(), s_.rho.end(), Real(0));
    for (std::size_t i = 0; i < n; ++i) {
      add_self_density(rho[i], K);
      for (std::size_t j = i + 1; j < n; ++j) {
        Real rho_ij;
        if (density_contribution(x[2 * i] - x[2 * j], x[2 * i + 1] - x[2 * j + 1], K, rho_ij)) {
          rho[i] += rho_ij;
          rho[j] += rho_ij;
        }
      }
    }
  }

  // The starter's compute_accel (after its densities): gravity, then the antisymmetric pair terms.
  void compute_accel(const KernelConstants<Real>& K) {
    const std::size_t n = s_.n;
    const Real* rho = s_.rho.data();
    const Real* x = s_.x.data();
    const Real* v = s_.v.data();
    Real* a = s_.a.data();
    for (std::size_t i = 0; i < n; ++i) {
      a[2 * i + 0] = 0;
      a[2 * i + 1] = -K.gravity;
    }
    for (std::size_t i = 0; i < n; ++i) {
      const Real rho_i = rho[i];
      for (std::size_t j = i + 1; j < n; ++j) {
        Real fx, fy;
        if (force_contribution(x[2 * i] - x[2 * j], x[2 * i + 1] - x[2 * j + 1], v[2 * i] - v[2 * j],
                               v[2 * i + 1] - v[2 * j + 1], rho_i, rho[j], K, fx, fy)) {
          a[2 * i + 0] += fx;
          a[2 * i + 1] += fy;
          a[2 * j + 0] -= fx;
          a[2 * j + 1] -= fy;
        }
      }
    }
  }

  Params params_;
  ParticleState<Real> s_;
};

}  // namespace sph

SPH_RUNG_FLOAT_AND_DOUBLE(naive, sph::Naive)
