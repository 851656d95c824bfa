// Validation of a rung against Naive on one state: what gates every timing (the sweep, the benchmark)
// and what the ladder tests assert. Naive's results come from the O(n) reference (reference.hpp), which
// is bit-identical to the Naive rung, so this works at any n.
#pragma once

#include <string>
#include <vector>

#include "simulation.hpp"

namespace sph {

/// Densities within 1e-6 relative of Naive's; accelerations within 1e-5 of Naive's relative to the
/// sum of the particle's pair-force magnitudes (plus g, for particles with no neighbours).
inline constexpr double kDensityTolerance = 1e-6;
inline constexpr double kAccelerationTolerance = 1e-5;

struct SameStateErrors {
  double density = 0;       // max over particles of |rho - rho_naive| / rho_naive
  double acceleration = 0;  // max over particles of |a - a_naive| / (sum_j |f_ij| + |g|)
  [[nodiscard]] bool pass() const { return density <= kDensityTolerance && acceleration <= kAccelerationTolerance; }
  [[nodiscard]] std::string describe() const;
};

/// Per particle, the sum over its neighbours of the pair-force magnitudes |f_ij|: the scale an
/// acceleration error is measured against (a sum of terms of both signs can cancel to far less).
template <class Real>
std::vector<double> pair_force_scale(const ParticleState<Real>& state, const Params& params);

/// Errors of `got` against `want`, both holding rho and a for the same positions and velocities.
template <class Real>
SameStateErrors compare_same_state(const ParticleState<Real>& got, const ParticleState<Real>& want,
                                   const Params& params);

/// Loads `state` into `sim`, evaluates its forces once, and compares: its densities with Naive's for
/// the state, its accelerations with Naive's for the densities the rung computed. Judging accelerations
/// with the rung's own densities keeps the force check about the force loop: the pressure factor
/// rho_i + rho_j - 2 rho0 cancels, and a one-ulp density difference (6e-8 relative, well within the
/// density tolerance) moves a pair force by up to ~1.3e-5 of its magnitude in a fallen dam.
template <class Real>
SameStateErrors same_state_errors(Simulation<Real>& sim, const ParticleState<Real>& state, const Params& params);

}  // namespace sph
