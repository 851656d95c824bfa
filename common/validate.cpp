#include "validate.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "kernels.hpp"
#include "reference.hpp"
#include "wcsph.hpp"

namespace sph {

const char* gate_name(Gate gate) {
  switch (gate) {
    case Gate::naive:
      return "naive";
    case Gate::f64:
      return "f64";
    case Gate::wcsph:
      return "wcsph";
  }
  return "?";
}

std::string SameStateErrors::describe() const {
  std::ostringstream out;
  out.precision(3);
  out << "density error " << density << " (tolerance " << density_tolerance << "), acceleration error " << acceleration
      << " (tolerance " << acceleration_tolerance << ")";
  if (baseline_acceleration >= 0)
    out << "; against the double-precision reference, where float Naive's own acceleration error is "
        << baseline_acceleration;
  return out.str();
}

template <class Real>
std::vector<double> pair_force_scale(const ParticleState<Real>& s, const Params& p) {
  const NeighbourLists lists = find_neighbours(s, p.h);
  const KernelConstants<Real> K(s.mass, p);
  std::vector<double> scale(s.n, 0.0);
  for (std::size_t i = 0; i < s.n; ++i) {
    for (std::uint32_t k = lists.offsets[i]; k < lists.offsets[i + 1]; ++k) {
      const std::uint32_t j = lists.neighbours[k];
      Real fx, fy;
      if (force_contribution(ViscousPairs{}, s.x[2 * i] - s.x[2 * j], s.x[2 * i + 1] - s.x[2 * j + 1],
                             s.v[2 * i] - s.v[2 * j], s.v[2 * i + 1] - s.v[2 * j + 1], s.rho[i], s.rho[j], K, fx, fy))
        scale[i] += std::hypot(static_cast<double>(fx), static_cast<double>(fy));
    }
  }
  return scale;
}

namespace {

// The largest of a per-particle error; NaN must fail, so compare with !(x <= max) rather than std::max.
void keep_largest(double error, double& largest) {
  if (!(error <= largest)) largest = std::isnan(error) ? INFINITY : error;
}

template <class Real>
double density_error(const ParticleState<Real>& got, const std::vector<Real>& want_rho) {
  double largest = 0;
  for (std::size_t i = 0; i < want_rho.size(); ++i)
    keep_largest(std::abs(double(got.rho[i]) - double(want_rho[i])) / double(want_rho[i]), largest);
  return largest;
}

template <class Real>
double acceleration_error(const ParticleState<Real>& got, const ParticleState<Real>& want, const Params& p) {
  const std::vector<double> scale = pair_force_scale(want, p);
  double largest = 0;
  for (std::size_t i = 0; i < want.n; ++i) {
    const double da =
        std::hypot(double(got.a[2 * i]) - double(want.a[2 * i]), double(got.a[2 * i + 1]) - double(want.a[2 * i + 1]));
    keep_largest(da / (scale[i] + std::abs(double(p.g))), largest);
  }
  return largest;
}

}  // namespace

template <class Real>
SameStateErrors compare_same_state(const ParticleState<Real>& got, const ParticleState<Real>& want, const Params& p) {
  if (got.n != want.n) return {INFINITY, INFINITY};
  return {density_error(got, want.rho), acceleration_error(got, want, p)};
}

namespace {

/// What every gate judges: the rung loaded with `state`, one force evaluation, its state as it stores it.
template <class Real>
ParticleState<Real> forces_on(Simulation<Real>& sim, const ParticleState<Real>& state) {
  sim.load(state);
  PhaseTimes times;
  sim.compute_forces(times);
  ParticleState<Real> got;
  sim.store(got);
  return got;
}

}  // namespace

template <class Real>
SameStateErrors same_state_errors(Simulation<Real>& sim, const ParticleState<Real>& state, const Params& p) {
  const ParticleState<Real> got = forces_on(sim, state);
  if (got.n != state.n) return {INFINITY, INFINITY};

  ParticleState<Real> want = state;
  reference_density(want, p);
  SameStateErrors e;
  e.density = density_error(got, want.rho);
  want.rho = got.rho;  // Naive's accelerations for the rung's own densities (see validate.hpp)
  reference_accelerations(want, p);
  e.acceleration = acceleration_error(got, want, p);
  return e;
}

namespace {

// Errors of `got` (the rung's rho and a for `state`) against the double-precision reference; the reference's
// accelerations use got's densities.
template <class Real>
SameStateErrors errors_against_double(const ParticleState<Real>& got_real, const ParticleState<Real>& state,
                                      const Params& p) {
  const ParticleState<double> got = convert_state<double>(got_real);
  ParticleState<double> want = convert_state<double>(state);
  reference_density(want, p);
  SameStateErrors e;
  e.density = density_error(got, want.rho);
  want.rho = got.rho;
  reference_accelerations(want, p);
  e.acceleration = acceleration_error(got, want, p);
  return e;
}

}  // namespace

template <class Real>
SameStateErrors f64_state_errors(Simulation<Real>& sim, const ParticleState<Real>& state, const Params& p) {
  const ParticleState<Real> got = forces_on(sim, state);
  SameStateErrors e;
  if (got.n == state.n) {
    e = errors_against_double(got, state, p);
  } else {
    e.density = e.acceleration = INFINITY;
  }
  ParticleState<Real> naive = state;  // float Naive's bits, at O(n)
  reference_forces(naive, p);
  e.baseline_acceleration = errors_against_double(naive, state, p).acceleration;
  e.density_tolerance = kF64DensityTolerance;
  e.acceleration_tolerance = std::max(kF64AccelerationTolerance, 2 * e.baseline_acceleration);
  return e;
}

template <class Real>
SameStateErrors wcsph_rate_errors(const ParticleState<Real>& got, const ParticleState<Real>& state, const Params& p) {
  SameStateErrors e;
  e.density_tolerance = kWcsphDensityRateTolerance;
  e.acceleration_tolerance = kWcsphAccelerationTolerance;
  if (got.n != state.n || got.drho.size() != state.n || got.a.size() != 2 * state.n) {
    e.density = e.acceleration = INFINITY;
    return e;
  }
  const WcsphConstants c = wcsph_constants(p);
  const ParticleState<double> want_state = convert_state<double>(state);
  WcsphRates<double> want;
  wcsph_forces_with_scales(want_state, wcsph_wall_positions(p), c, want);
  for (std::size_t i = 0; i < state.n; ++i) {
    const double da = std::hypot(double(got.a[2 * i]) - want.a[2 * i], double(got.a[2 * i + 1]) - want.a[2 * i + 1]);
    keep_largest(da / want.a_scale[i], e.acceleration);
    // A particle with no neighbour moving relative to it has no rate scale: measure against the density itself.
    const double rate_scale = want.drho_scale[i] > 0 ? want.drho_scale[i] : c.rho0 * c.c0 / c.h;
    keep_largest(std::abs(double(got.drho[i]) - want.drho[i]) / rate_scale, e.density);
  }
  return e;
}

template <class Real>
SameStateErrors wcsph_state_errors(Simulation<Real>& sim, const ParticleState<Real>& state, const Params& p) {
  const ParticleState<Real> got = forces_on(sim, state);
  return wcsph_rate_errors(got, state, p);
}

template SameStateErrors wcsph_rate_errors<float>(const ParticleState<float>&, const ParticleState<float>&,
                                                  const Params&);
template SameStateErrors wcsph_rate_errors<double>(const ParticleState<double>&, const ParticleState<double>&,
                                                   const Params&);
template SameStateErrors wcsph_state_errors<float>(Simulation<float>&, const ParticleState<float>&, const Params&);
template SameStateErrors wcsph_state_errors<double>(Simulation<double>&, const ParticleState<double>&, const Params&);
template std::vector<double> pair_force_scale<float>(const ParticleState<float>&, const Params&);
template std::vector<double> pair_force_scale<double>(const ParticleState<double>&, const Params&);
template SameStateErrors compare_same_state<float>(const ParticleState<float>&, const ParticleState<float>&,
                                                   const Params&);
template SameStateErrors compare_same_state<double>(const ParticleState<double>&, const ParticleState<double>&,
                                                    const Params&);
template SameStateErrors same_state_errors<float>(Simulation<float>&, const ParticleState<float>&, const Params&);
template SameStateErrors same_state_errors<double>(Simulation<double>&, const ParticleState<double>&, const Params&);
template SameStateErrors f64_state_errors<float>(Simulation<float>&, const ParticleState<float>&, const Params&);
template SameStateErrors f64_state_errors<double>(Simulation<double>&, const ParticleState<double>&, const Params&);

}  // namespace sph
