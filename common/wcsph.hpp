// The second physics model, `--physics wcsph`: weakly compressible SPH as production codes run a dam break.
//
// Why a second model: the starter's operators see about a quarter of the pressure gradient (its pair pressure
// (p_i + p_j) / 2 is half of the consistent form, and with a support of 1.3 spacings the kernel gradient's lattice
// moment is 0.48), so its still water settles at about 4 rho0 g and more resolution buys no accuracy
// (docs/wcsph.md). This model converges. Its terms, all read from the previous state so that one pass over the
// fluid's neighbours (and one over the walls') makes a step:
//  - kernel: Wendland C2, W = 7 / (4 pi h^2) (1 - q/2)^4 (1 + 2q), q = r / h < 2 (support 2h); -s is h and the
//    spacing is dp = h / R (R = --spacing-ratio, 1.5 by default: about 24 neighbours);
//  - momentum: a_i = -sum_j m (p_i / rho_i^2 + p_j / rho_j^2 + Pi_ij) grad_i W_ij + g, with Monaghan's artificial
//    viscosity Pi_ij = -alpha c0 h (v_ij . r_ij) / ((r^2 + 0.01 h^2) rho_ij) on approaching fluid pairs (--alpha);
//    the walls are free-slip (no Pi_ij across a fluid-wall pair: with the wall at rest it would be a no-slip drag
//    of order alpha c0 h, which made Buchner's front reach the far wall at t sqrt(g/H) = 2.58 instead of 2.41 at
//    H / dp = 40, the experiment's being about 2.4; results/wcsph_trials/);
//  - density: the continuity equation drho_i = sum_j m v_ij . grad_i W_ij, plus the delta-SPH diffusion of
//    Fourtakas et al. (2019), 2 delta h c0 sum_j [(rho_j - rho_i) - rho0 g (y_i - y_j) / c0^2] F_ij m / rho_j
//    (--delta; the hydrostatic part linearised, so no power per pair), between fluid particles only;
//  - equation of state: Tait, p = B ((rho / rho0)^7 - 1), B = c0^2 rho0 / 7, c0 = 20 x the scene's velocity scale
//    (sqrt(g H) with H its water height); no background pressure, and negative pressure clipped to zero, in the
//    fluid and at the walls: a free surface carries no tension, so a parcel that leaves the bulk (a splash, the film
//    a falling column leaves on a wall, whose continuity density drops as it slides off the wall particles) does
//    not pull on it (unclipped, a dam-mm run at 2a / dp = 80 blew up at t = 0.36 s when a two-particle film on the
//    left wall reached rho = 119, p = -B; results/wcsph_trials/);
//  - walls: layers of fixed particles outside the unit box (floor and side walls, ceil(2h / dp) deep), each given
//    the pressure extrapolated from the fluid as in Adami, Hu & Adams (2012) and the density of that pressure;
//  - time: the starter's leapfrog with the density advanced like the velocity, one force evaluation a step.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <vector>

#include "params.hpp"
#include "state.hpp"
#include "timer.hpp"

namespace sph {

/// The exponent of Tait's equation of state.
inline constexpr double kTaitExponent = 7;
/// c0 over the scene's velocity scale (sqrt(g H), or the blob's initial speed): Mach 0.05, density within ~0.3%.
inline constexpr double kSoundSpeedFactor = 20;
/// The blob's initial velocity field under wcsph: v = A (x - 0.5, -(y - 0.5)) (Monaghan's elliptical drop).
inline constexpr double kBlobStrainRate = 1;
/// The default time step when -t is not given: this Courant number c0 dt / h.
inline constexpr double kWcsphDefaultCourant = 0.2;
/// -t is refused above this Courant number: sound would cross the kernel's half-width in one step.
inline constexpr double kWcsphMaxCourant = 1;
/// The Courant and force numbers of the per-step limit the run reports (Params docs and counters).
inline constexpr double kWcsphLimitCourant = 0.25;
inline constexpr double kWcsphLimitForce = 0.25;
/// Pi_ij's regulariser: r^2 + 0.01 h^2.
inline constexpr double kViscosityEta2 = 0.01;

/// Everything a wcsph force pass needs, in double; a float rung rounds these once.
struct WcsphConstants {
  double h = 0;             // smoothing length; support 2h
  double dp = 0;            // particle spacing h / R
  double mass = 0;          // rho0 dp^2, every particle (walls too)
  double rho0 = 0;          // reference density
  double c0 = 0;            // speed of sound
  double B = 0;             // Tait's stiffness c0^2 rho0 / 7
  double g = 0;             // gravity (0 in a weightless scene)
  double alpha = 0;         // artificial viscosity
  double delta = 0;         // density diffusion
  double water_height = 0;  // H of the hydrostatic initial state (0: no gravity)
  int wall_layers = 0;      // 0: the scene has no walls
};

WcsphConstants wcsph_constants(const Params& params);

/// The particle spacing dp = h / R.
inline double wcsph_spacing(const Params& p) { return static_cast<double>(p.h) / p.spacing_ratio; }
/// Wall layers: enough to fill a fluid particle's support next to the wall, ceil(2h / dp) = ceil(2R).
inline int wcsph_wall_layers(const Params& p) { return static_cast<int>(std::ceil(2 * p.spacing_ratio - 1e-9)); }

/// The scene's water height H (its free surface at rest), which sets c0 and the hydrostatic start.
double wcsph_water_height(Scene scene);
/// c0 for a run of this scene under wcsph (g from the run: -g 0 makes a gravity scene's H irrelevant, and refused).
double wcsph_sound_speed(const Params& params);
/// The default -t under wcsph: kWcsphDefaultCourant h / c0.
double wcsph_default_dt(const Params& params);
/// c0 dt / h of the run.
double wcsph_courant_number(const Params& params);

/// The Wendland C2 kernel in 2D with support 2h. f(r) = -W'(r) / r, so grad_i W_ij = -f(r_ij) (x_i - x_j): no
/// division and no square root beyond the one for q.
template <class Real>
struct WendlandC2 {
  Real h, inv_h, support2, w_scale, f_scale;
  explicit WendlandC2(double h_in)
      : h(static_cast<Real>(h_in)),
        inv_h(static_cast<Real>(1 / h_in)),
        support2(static_cast<Real>(4 * h_in * h_in)),
        w_scale(static_cast<Real>(7 / (4 * std::numbers::pi * h_in * h_in))),
        f_scale(static_cast<Real>(35 / (4 * std::numbers::pi * h_in * h_in * h_in * h_in))) {}
  [[nodiscard]] Real w(Real r) const {
    const Real q = r * inv_h;
    const Real s = 1 - q / 2;
    return q < 2 ? w_scale * (s * s) * (s * s) * (1 + 2 * q) : Real(0);
  }
  [[nodiscard]] Real f(Real r) const {
    const Real q = r * inv_h;
    const Real s = 1 - q / 2;
    return q < 2 ? f_scale * s * s * s : Real(0);
  }
};

/// Tait, clipped at zero (see above): p(rho) and its inverse (for p >= 0).
inline double tait_pressure(double rho, const WcsphConstants& c) {
  const double ratio = rho / c.rho0;
  const double r2 = ratio * ratio;
  return ratio > 1 ? c.B * (r2 * r2 * r2 * ratio - 1) : 0.0;
}
inline double tait_density(double p, const WcsphConstants& c) {
  return c.rho0 * std::pow(1 + p / c.B, 1 / kTaitExponent);
}
/// The elastic energy per unit mass of a particle at density rho (zero at rho0): with p = B((rho/rho0)^7 - 1),
/// de/drho = p / rho^2 gives e = (B / rho0) [(rho/rho0)^6 / 6 + rho0 / rho - 7 / 6]; below rho0 the clipped
/// pressure is zero, and so is e.
inline double tait_elastic_energy(double rho, const WcsphConstants& c) {
  const double ratio = rho / c.rho0;
  const double r2 = ratio * ratio;
  return ratio > 1 ? c.B / c.rho0 * (r2 * r2 * r2 / 6 + 1 / ratio - 7.0 / 6.0) : 0.0;
}

/// The density advanced like the velocity in the starter's leapfrog: `half` is the half-step value, `full` the
/// full-step estimate (every wcsph rung's integrator).
template <class Real>
inline void leapfrog_density(Real& half, Real& full, Real rate, double dt, bool first) {
  if (first) {
    half = full + rate * dt / 2;
    full = full + rate * dt;
  } else {
    half = half + rate * dt;
    full = half + rate * dt / 2;
  }
}

/// The step this state allows (the CFL and force conditions, kWcsphLimitCourant and kWcsphLimitForce), from the
/// largest speed squared and acceleration squared over the fluid. The run's -t is fixed: a rung reports the
/// smallest limit and the steps above it (counters dt_limit_min, steps_over_dt_limit_total).
inline double wcsph_step_limit(const WcsphConstants& c, double largest_speed2, double largest_acceleration2) {
  return std::min(
      kWcsphLimitCourant * c.h / (c.c0 + std::sqrt(largest_speed2)),
      largest_acceleration2 > 0 ? kWcsphLimitForce * std::sqrt(c.h / std::sqrt(largest_acceleration2)) : INFINITY);
}

/// The fixed wall particles of a scene: positions (x0, y0, x1, y1, ...), outside the unit box; none without walls.
std::vector<double> wcsph_wall_positions(const Params& params);

/// The fluid of a scene under wcsph: lattice (i + 1/2) dp from the wall faces where the scene's indicator holds,
/// mass rho0 dp^2, the hydrostatic density rho0 (1 + rho0 g (H - y) / B)^(1/7), the blob's elliptical-drop
/// velocity, the --perturb displacement (in dp, clamped to the box).
template <class Real>
ParticleState<Real> wcsph_initial_state(const Params& params);

/// What one force pass computes for the fluid, and the walls' extrapolated state.
template <class Real>
struct WcsphRates {
  std::vector<Real> a;         // 2n accelerations (gravity included)
  std::vector<Real> drho;      // n density rates
  std::vector<Real> wall_p;    // per wall particle
  std::vector<Real> wall_rho;  // per wall particle
  // Only when asked for (the gate's reference): per particle, the sums of the pair terms' magnitudes, the scale an
  // error is measured against (terms of both signs cancel to far less in a resting column).
  std::vector<double> a_scale, drho_scale;
};

/// The reference force pass, O(n) with a cell grid of side 2h, OpenMP over particles (each particle sums its own
/// neighbours in a fixed order, so the result does not depend on the thread count). `state` supplies x, v, rho
/// (fluid); `walls` the wall positions in Real. Real = double is this model's ground truth. With a stopwatch, the
/// grid is charged to `bin`, the equation of state to `density`, the walls' extrapolation to `walls`, the fluid pass to
/// `force`.
template <class Real>
void wcsph_forces(const ParticleState<Real>& state, const std::vector<Real>& walls, const WcsphConstants& c,
                  WcsphRates<Real>& out, PhaseStopwatch* watch = nullptr);
/// The same pass in double, also filling out.a_scale and out.drho_scale.
void wcsph_forces_with_scales(const ParticleState<double>& state, const std::vector<double>& walls,
                              const WcsphConstants& c, WcsphRates<double>& out);

/// The pairs (i < j, fluid indices) within the support 2h, brute force over the grid: for neighbour-set tests.
template <class Real>
std::vector<std::pair<std::uint32_t, std::uint32_t>> wcsph_pairs(const ParticleState<Real>& state,
                                                                 const WcsphConstants& c);

}  // namespace sph
