// The SPH pair formulas every rung calls (docs/physics.md: the model and the arithmetic a bit-exact port keeps), so the
// physics cannot drift between rungs.
//
// The expressions are written exactly as the starter evaluates them: with Real = float, the groupings,
// the double-precision constants and the double sqrt below reproduce the starter bit for bit (provided
// no FMA contraction: the build passes -ffp-contract=off). With Real = double the same code is the
// accuracy reference. Do not "simplify" an expression here: a regrouping changes the last bit, and the
// dynamics are chaotic (docs/physics.md: facts used for validation).
#pragma once

#include <cmath>
#include <numbers>
#include <utility>

#include "params.hpp"

namespace sph {

/// The pair terms a force kernel is compiled with. The pressure term is always there; viscosity is a
/// template choice, so a scene without it (or a run with -v 0) runs a kernel that does not contain it,
/// rather than a kernel that tests a flag for every pair.
template <bool Viscous>
struct PairTerms {
  static constexpr bool viscosity = Viscous;
};
using ViscousPairs = PairTerms<true>;
using InviscidPairs = PairTerms<false>;

/// Calls f(ViscousPairs{}) or f(InviscidPairs{}): the one runtime decision, made once per force pass.
template <class F>
decltype(auto) with_pair_terms(bool viscous, F&& f) {
  if (viscous) return std::forward<F>(f)(ViscousPairs{});
  return std::forward<F>(f)(InviscidPairs{});
}

/// Constants of the density and acceleration formulas for one mass and one set of parameters.
template <class Real>
struct KernelConstants {
  Real h;
  Real h2;
  Real density_scale;       // C = 4 m / (pi h^8)
  double self_density;      // 4 m / (pi h^2), kept in double: the starter adds it to a float rho in double
  Real force_scale;         // C0 = m / (pi h^4)
  Real pressure_scale;      // Cp = 15 k
  Real viscosity_scale;     // Cv = -40 mu
  Real twice_rest_density;  // 2 rho0
  Real gravity;             // g, or 0 when the run has no gravity
  bool viscous = true;      // which PairTerms the force pass is compiled with (see with_pair_terms)

  /// The constants of a run: its parameters, with the terms its scene declares (Params::physics).
  KernelConstants(Real mass, const Params& p) : KernelConstants(mass, p.h, p.rho0, p.k, p.mu, p.g) {
    const Physics physics = p.physics();
    viscous = physics.viscosity;
    if (!physics.gravity) gravity = 0;
  }

  KernelConstants(Real mass, float h_in, float rho0, float k, float mu, float g) {
    constexpr double pi = std::numbers::pi;  // M_PI
    h = h_in;
    h2 = h * h;
    const Real h8 = (h2 * h2) * (h2 * h2);
    const Real four_m = 4 * mass;
    density_scale = static_cast<Real>(static_cast<double>(four_m) / pi / static_cast<double>(h8));
    self_density = static_cast<double>(four_m) / pi / static_cast<double>(h2);
    force_scale = static_cast<Real>(static_cast<double>(mass) / pi / static_cast<double>(h2 * h2));
    pressure_scale = 15 * static_cast<Real>(k);
    viscosity_scale = -40 * static_cast<Real>(mu);
    twice_rest_density = 2 * static_cast<Real>(rho0);
    gravity = g;
  }
};

/// Adds the self term of particle i to its density (a float + double sum rounded once, as the starter).
template <class Real>
inline void add_self_density(Real& rho, const KernelConstants<Real>& K) {
  rho = static_cast<Real>(static_cast<double>(rho) + K.self_density);
}

/// Poly6 density contribution of a pair at offset (dx, dy) = x_i - x_j.
/// Returns false (and leaves rho_ij alone) when the pair is not within h.
template <class Real>
inline bool density_contribution(Real dx, Real dy, const KernelConstants<Real>& K, Real& rho_ij) {
  const Real r2 = dx * dx + dy * dy;
  const Real z = K.h2 - r2;
  if (!(z > 0)) return false;
  rho_ij = K.density_scale * z * z * z;
  return true;
}

/// Pressure + viscosity pair term (what is added to a_i and subtracted from a_j), for the pair with
/// i the outer and j the inner particle: dx = x_i - x_j, dv = v_i - v_j. The expression is not
/// symmetric in i and j at the bit level (w0 divides by rho_i first), so callers that want the
/// starter's bits must keep the starter's choice of which particle is "i".
/// Returns false when the pair is not within h (r2 < h2 strictly).
///
/// Coincident particles (r = 0): the starter divides by q = 0 and gets NaN. Here the pressure term of
/// such a pair is defined as zero: its direction x_i - x_j is undefined, and by symmetry the pair pushes
/// neither particle anywhere. The viscosity term, which needs no direction, still acts. For r > 0 this
/// is the starter's arithmetic bit for bit (the branch only picks the r = 0 result).
///
/// With InviscidPairs the viscosity term is not compiled in; the result then equals the viscous kernel
/// with mu = 0 (adding wv * dv = +-0 changes no bit of a finite sum).
template <class Terms, class Real>
inline bool force_contribution(Terms, Real dx, Real dy, Real dvx, Real dvy, Real rho_i, Real rho_j,
                               const KernelConstants<Real>& K, Real& fx, Real& fy) {
  const Real r2 = dx * dx + dy * dy;
  if (!(r2 < K.h2)) return false;
  const Real q = static_cast<Real>(std::sqrt(static_cast<double>(r2)) / static_cast<double>(K.h));
  const Real u = 1 - q;
  const Real w0 = ((K.force_scale * u) / rho_i) / rho_j;
  const Real wp = r2 > 0 ? (((w0 * K.pressure_scale) * ((rho_i + rho_j) - K.twice_rest_density)) * u) / q : Real(0);
  if constexpr (Terms::viscosity) {
    const Real wv = w0 * K.viscosity_scale;
    fx = wp * dx + wv * dvx;
    fy = wp * dy + wv * dvy;
  } else {
    (void)dvx;
    (void)dvy;
    fx = wp * dx;
    fy = wp * dy;
  }
  return true;
}

}  // namespace sph
