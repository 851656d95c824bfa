#include "validate.hpp"

#include <cmath>
#include <sstream>

#include "kernels.hpp"
#include "reference.hpp"

namespace sph {

std::string SameStateErrors::describe() const {
  std::ostringstream out;
  out.precision(3);
  out << "density error " << density << " (tolerance " << kDensityTolerance << "), acceleration error " << acceleration
      << " (tolerance " << kAccelerationTolerance << ")";
  return out.str();
}

template <class Real>
std::vector<double> pair_force_scale(const ParticleState<Real>& s, const Params& p) {
  const NeighbourLists lists = find_neighbours(s, p.h);
  const KernelConstants<Real> K(s.mass, p.h, p.rho0, p.k, p.mu, p.g);
  std::vector<double> scale(s.n, 0.0);
  for (std::size_t i = 0; i < s.n; ++i) {
    for (std::uint32_t k = lists.offsets[i]; k < lists.offsets[i + 1]; ++k) {
      const std::uint32_t j = lists.neighbours[k];
      Real fx, fy;
      if (force_contribution(s.x[2 * i] - s.x[2 * j], s.x[2 * i + 1] - s.x[2 * j + 1], s.v[2 * i] - s.v[2 * j],
                             s.v[2 * i + 1] - s.v[2 * j + 1], s.rho[i], s.rho[j], K, fx, fy))
        scale[i] += std::hypot(static_cast<double>(fx), static_cast<double>(fy));
    }
  }
  return scale;
}

template <class Real>
SameStateErrors compare_same_state(const ParticleState<Real>& got, const ParticleState<Real>& want, const Params& p) {
  const std::vector<double> scale = pair_force_scale(want, p);
  SameStateErrors e;
  for (std::size_t i = 0; i < want.n; ++i) {
    const double rho_error = std::abs(double(got.rho[i]) - double(want.rho[i])) / double(want.rho[i]);
    const double da =
        std::hypot(double(got.a[2 * i]) - double(want.a[2 * i]), double(got.a[2 * i + 1]) - double(want.a[2 * i + 1]));
    const double a_error = da / (scale[i] + std::abs(double(p.g)));
    // NaN must fail, so compare with !(x <= max) rather than std::max.
    if (!(rho_error <= e.density)) e.density = std::isnan(rho_error) ? INFINITY : rho_error;
    if (!(a_error <= e.acceleration)) e.acceleration = std::isnan(a_error) ? INFINITY : a_error;
  }
  return e;
}

template <class Real>
SameStateErrors same_state_errors(Simulation<Real>& sim, const ParticleState<Real>& state, const Params& p) {
  sim.load(state);
  PhaseTimes times;
  sim.compute_forces(times);
  ParticleState<Real> got;
  sim.store(got);

  ParticleState<Real> want = state;
  reference_density(want, p);
  SameStateErrors e;
  e.density = compare_same_state(got, want, p).density;
  want.rho = got.rho;
  reference_accelerations(want, p);
  e.acceleration = compare_same_state(got, want, p).acceleration;
  if (got.n != state.n) e.density = e.acceleration = INFINITY;
  return e;
}

template std::vector<double> pair_force_scale<float>(const ParticleState<float>&, const Params&);
template std::vector<double> pair_force_scale<double>(const ParticleState<double>&, const Params&);
template SameStateErrors compare_same_state<float>(const ParticleState<float>&, const ParticleState<float>&,
                                                   const Params&);
template SameStateErrors compare_same_state<double>(const ParticleState<double>&, const ParticleState<double>&,
                                                    const Params&);
template SameStateErrors same_state_errors<float>(Simulation<float>&, const ParticleState<float>&, const Params&);
template SameStateErrors same_state_errors<double>(Simulation<double>&, const ParticleState<double>&, const Params&);

}  // namespace sph
