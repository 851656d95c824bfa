// WCSPH: the second physics model (`--physics wcsph`, common/wcsph.hpp) as a simple O(n) code.
//
// Delta against Naive: not an optimisation but another model. Wendland C2 kernel with support 2h, the consistent
// symmetric pressure gradient, Tait's equation of state, delta-SPH density diffusion, Monaghan's artificial
// viscosity, wall particles with pressure extrapolated from the fluid; the density is a state variable advanced by
// the continuity equation, like the velocity, so one pass over each particle's neighbours makes a step. A cell
// grid of side 2h is rebuilt every step; each particle sums its own neighbours (no symmetric updates), so the
// double build, sph-wcsph-f64, is this model's reference at any thread count, and the float build is checked
// against it on the same state (the wcsph gate, common/validate.hpp).
//
// The starter's damped reflection at the box faces stays as a safety net only: the wall particles hold the water
// up by pressure, and the run counts every reflection (counters: wall_reflections_total).
#include "common/wcsph.hpp"

#include <algorithm>
#include <cmath>

#include "common/integrate.hpp"
#include "common/state_rung.hpp"

namespace sph {
namespace {

/// The starter's state vector (StateVectorRung: the check, the frames and store read it as they do for Naive), with
/// this model's force pass and integrator.
template <class Real>
class Wcsph : public StateVectorRung<Real> {
  using StateVectorRung<Real>::params_;
  using StateVectorRung<Real>::s_;

 public:
  explicit Wcsph(const RungConfig& config) : StateVectorRung<Real>(config), c_(wcsph_constants(params_)) {
    for (double w : wcsph_wall_positions(params_)) walls_.push_back(static_cast<Real>(w));
  }

  void load(const ParticleState<Real>& state) override {
    s_ = state;
    s_.drho.assign(s_.n, Real(0));
    rho_half_ = s_.rho;
  }

  // The half-step densities are state of this model's integrator, beside the state vector.
  void save(SnapshotWriter& out) const override {
    put_state(out, s_);
    out.put(rho_half_);
  }
  void resume(SnapshotReader& in) override {
    get_state(in, s_);
    get_sized(in, rho_half_, s_.n, "the half-step densities");
  }

  void compute_forces(PhaseTimes& times) override {
    PhaseStopwatch watch(times);
    wcsph_forces(s_, walls_, c_, rates_, &watch);
    s_.a.swap(rates_.a);
    s_.drho.swap(rates_.drho);
  }

  void integrate(bool first, double dt, PhaseTimes& times) override {
    PhaseStopwatch watch(times);
    const bool walls = params_.physics().walls;
    double v2_max = 0, a2_max = 0;
    for (std::size_t i = 0; i < s_.n; ++i) {
      Real* x = &s_.x[2 * i];
      Real* vh = &s_.vh[2 * i];
      Real* v = &s_.v[2 * i];
      const Real* a = &s_.a[2 * i];
      for (int d = 0; d < 2; ++d) {
        if (first) {
          leapfrog_start_component(x[d], vh[d], v[d], a[d], dt);
        } else {
          leapfrog_step_component(x[d], vh[d], v[d], a[d], dt);
        }
      }
      // The density, advanced like the velocity: rho_half is the half-step value, rho the full-step estimate.
      leapfrog_density(rho_half_[i], s_.rho[i], s_.drho[i], dt, first);
      if (walls && (x[0] < 0 || x[0] > 1 || x[1] < 0 || x[1] > 1)) {
        reflect_walls<Real>({{&x[0], &x[1]}, {&v[0], &v[1]}, {&vh[0], &vh[1]}});
        ++reflections_;
      }
      v2_max = std::max(v2_max, double(v[0]) * double(v[0]) + double(v[1]) * double(v[1]));
      a2_max = std::max(a2_max, double(a[0]) * double(a[0]) + double(a[1]) * double(a[1]));
    }
    // The step this state allows (common/wcsph.hpp): the run's -t is fixed, so report when it was above it.
    const double limit = wcsph_step_limit(c_, v2_max, a2_max);
    dt_limit_min_ = std::min(dt_limit_min_, limit);
    if (dt > limit) ++steps_over_limit_;
    watch.lap(Phase::integrate);
  }

  [[nodiscard]] std::vector<std::pair<std::uint32_t, std::uint32_t>> interacting_pairs() override {
    return wcsph_pairs(s_, c_);
  }

  [[nodiscard]] Counters counters() override {
    return {{"wall_particles", static_cast<double>(walls_.size() / 2)},
            {"wall_reflections_total", static_cast<double>(reflections_)},
            {"sound_speed", c_.c0},
            {"dt_limit_min", dt_limit_min_},
            {"steps_over_dt_limit_total", static_cast<double>(steps_over_limit_)}};
  }

 private:
  WcsphConstants c_;
  std::vector<Real> walls_;
  std::vector<Real> rho_half_;
  WcsphRates<Real> rates_;
  long long reflections_ = 0;
  long long steps_over_limit_ = 0;
  double dt_limit_min_ = INFINITY;
};

}  // namespace
}  // namespace sph

SPH_RUNG_FLOAT_AND_DOUBLE(wcsph, sph::Wcsph)
