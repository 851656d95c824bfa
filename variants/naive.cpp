// Naive (report section III): the CS 5220 starter, the baseline of the whole ladder.
//
// Delta: none; this is the starter. Density and acceleration are O(n^2) upper-triangle loops over all
// pairs (j > i), each pair evaluated once and applied to both particles with opposite signs; leapfrog and
// walls run over the starter's structure-of-arrays state (common/state_rung.hpp). Arithmetic order and precision are
// the starter's (docs/physics.md: the model and the arithmetic a bit-exact port keeps): the default run reproduces
// the starter's own output for the default run byte for byte (its sha256 is in tests/test_reference.cpp). Instantiated
// in float (sph-naive, the study) and double (sph-naive-f64, the accuracy reference).
//
// Report: the reference point of Figs. 2-3; its time per step grows as n^2.
// Expect: fastest of the ladder at 169 particles except the well-tuned binned rungs, then hopeless at
// large n (16900 particles: ~1.4e8 pair tests per evaluation, two evaluations per step).
// Measured: docs/ladder.md's tables (results/sweep.csv, make sweep).

#include "common/kernels.hpp"
#include "common/state_rung.hpp"

namespace sph {

template <class Real>
class Naive final : public StateVectorRung<Real> {
  using Base = StateVectorRung<Real>;
  using Base::s_;

 public:
  explicit Naive(const RungConfig& config) : Base(config) {}

  void compute_forces(PhaseTimes& times) override {
    PhaseStopwatch watch(times);
    const KernelConstants<Real> K = this->constants();
    compute_density(K);
    watch.lap(Phase::density);
    with_pair_terms(K.viscous, [&](auto terms) { compute_accel(K, terms); });
    watch.lap(Phase::force);
  }

  [[nodiscard]] std::vector<std::pair<std::uint32_t, std::uint32_t>> interacting_pairs() override {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
    const Real h2 = this->h2();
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
  template <class Terms>
  void compute_accel(const KernelConstants<Real>& K, Terms terms) {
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
        if (force_contribution(terms, x[2 * i] - x[2 * j], x[2 * i + 1] - x[2 * j + 1], v[2 * i] - v[2 * j],
                               v[2 * i + 1] - v[2 * j + 1], rho_i, rho[j], K, fx, fy)) {
          a[2 * i + 0] += fx;
          a[2 * i + 1] += fy;
          a[2 * j + 0] -= fx;
          a[2 * j + 1] -= fy;
        }
      }
    }
  }
};

}  // namespace sph

SPH_RUNG_FLOAT_AND_DOUBLE(naive, sph::Naive)
