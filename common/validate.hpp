// Validation of a rung against Naive on one state: what gates every timing (the sweep, the benchmark)
// and what the ladder tests assert. Naive's results come from the O(n) reference (reference.hpp), which
// is bit-identical to the Naive rung, so this works at any n.
#pragma once

#include <string>
#include <vector>

#include "simulation.hpp"

namespace sph {

/// How a rung is validated on a state before it is timed (its registry entry names one).
///  - naive: within 1e-6 (density) and 1e-5 (acceleration) of Naive's own results in the same precision.
///    For the starter's arithmetic, at most summed in another order: a one-ulp density is 6e-8.
///  - f64: against the double-precision reference, for rungs that change the arithmetic itself (float sqrt,
///    fused multiply-add, reordered products): density within 1e-5; acceleration within 1e-4 or within twice
///    the error of float Naive itself on the same state, whichever is larger. The second bound is needed
///    because the starter's float arithmetic is itself far from double in the force: rho_i + rho_j - 2 rho0
///    cancels to a few units out of 2000, so float keeps about four digits of it. On the benchmark's
///    warm dam float Naive is 4.5e-4 (n = 16,900) to 4.1e-3 (n = 1.08e6) off in acceleration
///    (results/limit.csv, column naive_f64_acceleration_error, make sweep SWEEP=large). So "within 2x" means "not
///    measurably less accurate than the starter", and any missing pair or wrong term (a 1e-2..1 error) still fails.
///  - wcsph: a rung of the wcsph model (common/wcsph.hpp) against that model's double-precision reference on the
///    same state: accelerations within kWcsphAccelerationTolerance and density rates within
///    kWcsphDensityRateTolerance of the per-particle sums of their pair terms' magnitudes (tests/test_wcsph.cpp holds
///    the float rung's accelerations within 1e-5 on a released dam-mm column, and a model without its diffusion,
///    its viscosity or its walls fails the gate on that state). The rung's gate also names its model.
enum class Gate { naive, f64, wcsph };
const char* gate_name(Gate gate);

inline constexpr double kDensityTolerance = 1e-6;
inline constexpr double kAccelerationTolerance = 1e-5;
inline constexpr double kF64DensityTolerance = 1e-5;
inline constexpr double kF64AccelerationTolerance = 1e-4;
inline constexpr double kWcsphAccelerationTolerance = 1e-4;
inline constexpr double kWcsphDensityRateTolerance = 1e-4;

/// The physics model a rung implements: its gate says (a wcsph-gated rung runs wcsph, every other the starter's).
inline Model gate_model(Gate gate) { return gate == Gate::wcsph ? Model::wcsph : Model::starter; }

/// Errors of a rung's densities and accelerations, with the tolerances of the gate that measured them.
struct SameStateErrors {
  double density = 0;       // max over particles of |rho - rho_want| / rho_want
  double acceleration = 0;  // max over particles of |a - a_want| / (sum_j |f_ij| + |g|)
  double density_tolerance = kDensityTolerance;
  double acceleration_tolerance = kAccelerationTolerance;
  double baseline_acceleration = -1;  // f64 gate: float Naive's own acceleration error on the state (-1: unused)
  [[nodiscard]] bool pass() const { return density <= density_tolerance && acceleration <= acceleration_tolerance; }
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

/// The same comparison made against the double-precision reference (state converted to double; the
/// reference's accelerations again use the rung's own densities), with the f64 gate's tolerances; the
/// acceleration tolerance is max(1e-4, 2 x float Naive's own error measured the same way on the state).
template <class Real>
SameStateErrors f64_state_errors(Simulation<Real>& sim, const ParticleState<Real>& state, const Params& params);

/// A wcsph rung's errors against the model's double reference for the same state (x, v and rho): `density` is the
/// density rate's error, `acceleration` the acceleration's, each relative to its per-particle pair-term scale.
template <class Real>
SameStateErrors wcsph_state_errors(Simulation<Real>& sim, const ParticleState<Real>& state, const Params& params);
/// The same comparison for rates computed elsewhere (got.a, got.drho for state's x, v, rho): for the tests' controls.
template <class Real>
SameStateErrors wcsph_rate_errors(const ParticleState<Real>& got, const ParticleState<Real>& state,
                                  const Params& params);

/// The comparison the gate names: same_state_errors for naive, f64_state_errors for f64, wcsph_state_errors for wcsph.
template <class Real>
SameStateErrors gated_state_errors(Gate gate, Simulation<Real>& sim, const ParticleState<Real>& state,
                                   const Params& params) {
  if (gate == Gate::wcsph) return wcsph_state_errors(sim, state, params);
  return gate == Gate::naive ? same_state_errors(sim, state, params) : f64_state_errors(sim, state, params);
}

}  // namespace sph
