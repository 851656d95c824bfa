// The part of a rung that keeps the starter's state vector (Naive up to PtrMath): load and store are
// copies, leapfrog and walls run over the state's arrays exactly as in the starter, the check and the
// frames read the state. Such a rung only supplies compute_forces (and its pair traversal for tests).
#pragma once

#include "check.hpp"
#include "integrate.hpp"
#include "kernels.hpp"
#include "simulation.hpp"

namespace sph {

template <class Real>
class StateVectorRung : public Simulation<Real> {
 public:
  explicit StateVectorRung(const RungConfig& config) : params_(config.params) {}

  void load(const ParticleState<Real>& state) override { s_ = state; }

  void integrate(bool first, double dt, PhaseTimes& times) override {
    PhaseStopwatch watch(times);
    const std::size_t components = 2 * s_.n;
    if (first) {
      leapfrog_start_arrays(components, s_.x.data(), s_.vh.data(), s_.v.data(), s_.a.data(), dt);
    } else {
      leapfrog_step_arrays(components, s_.x.data(), s_.vh.data(), s_.v.data(), s_.a.data(), dt);
    }
    if (params_.physics().walls) reflect_walls_arrays(s_.n, s_.x.data(), s_.v.data(), s_.vh.data());
    watch.lap(Phase::integrate);
  }

  [[nodiscard]] std::optional<CheckFailure> check() const override {
    return check_arrays(s_.n, s_.rho.data(), s_.x.data(), s_.v.data(), s_.vh.data(), s_.a.data(),
                        params_.check_limits());
  }

  void store(ParticleState<Real>& out) const override { out = s_; }

  void positions(std::vector<float>& xy) const override { xy.assign(s_.x.begin(), s_.x.end()); }

 protected:
  [[nodiscard]] KernelConstants<Real> constants() const { return KernelConstants<Real>(s_.mass, params_); }
  [[nodiscard]] Real h2() const { return static_cast<Real>(params_.h) * static_cast<Real>(params_.h); }

  Params params_;
  ParticleState<Real> s_;
};

}  // namespace sph
