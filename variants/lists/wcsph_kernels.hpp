// The Highway kernel of the wcsph list rungs (variants/wcsphsimd.cpp, variants/wcsphpar.cpp): the second physics
// model's fluid pass (common/wcsph.hpp) over sliced-ELLPACK full lists (variants/lists/simd_kernels.hpp), momentum,
// continuity and density diffusion fused into one pass over each particle's neighbours, since all three read only
// the state the step starts from.
//
// Records: two 16-byte records a particle in two streams, kinematic (x, y, vx, vy) and state (rho, p / rho^2, 1 / rho,
// 0), written once a step by the equation of state's pass (simd_wcsph_state, vectorised: one interleaved store per
// stream); a lane takes its neighbour's eight floats with two 16-byte loads (LoadRecords, no gathers).
// Arithmetic (validated by the wcsph gate against the double reference, common/validate.hpp): r = r2 / sqrt(r2) from
// the reciprocal square-root estimate and one Newton step, the viscosity's 1 / ((r2 + eta2) (rho_i + rho_j)) from
// the reciprocal estimate and one Newton step, multiply-adds fused where the target has FMA; the terms are the
// reference's, grouped as m f (coefficient) r_ij and m f (diffusion / rho_j - v_ij . r_ij). Each lane sums its list
// in order, so the result does not depend on how groups are split between threads.
#pragma once

#include <cstddef>

#include "common/wcsph.hpp"
#include "variants/lists/simd_kernels.hpp"

namespace sph {

/// Floats per particle in each of the two record streams.
inline constexpr std::size_t kWcsphRecordFloats = 4;

/// The fluid pass's constants in float (from WcsphConstants).
struct WcsphSimdConstants {
  float support2 = 0;     // (2h)^2
  float inv_h = 0;        // 1 / h
  float mass_f = 0;       // m x the Wendland f's scale: m f(r) = mass_f (1 - q/2)^3
  float viscosity = 0;    // 2 alpha c0 h (the 2 of (rho_i + rho_j) / 2)
  float eta2 = 0;         // 0.01 h^2
  float diffusion = 0;    // 2 delta h c0
  float hydrostatic = 0;  // rho0 g / c0^2
  float gravity = 0;      // g (0 in a weightless scene)
};

/// Tait's pressure in float, clipped at zero as tait_pressure (common/wcsph.hpp) is. (rho / rho0)^7 - 1 in float
/// loses the digits that matter near the free surface, where rho is within 1e-5 of rho0 (the first build of the list
/// rungs failed the wcsph gate there, at 7e-4 of the pair-term scale), so it is expanded in d = rho / rho0 - 1, whose
/// rho - rho0 is exact: (1 + d)^7 - 1 = d (7 + 21 d + 35 d^2 + 35 d^3 + 21 d^4 + 7 d^5 + d^6).
inline float tait_pressure_float(float rho, float rho0, float inv_rho0, float B) {
  const float d = (rho - rho0) * inv_rho0;
  const float series = 7 + d * (21 + d * (35 + d * (35 + d * (21 + d * (7 + d)))));
  return d > 0 ? B * (d * series) : 0.0f;
}

/// The fields the fluid pass reads of a group's own particles and writes (SoA streams of the sorted slots).
struct WcsphFluidStreams {
  const float *x, *y, *vx, *vy, *rho, *pressure_term;  // pressure_term: p / rho^2
  const float *kinematic, *state;                      // the records, kWcsphRecordFloats per slot, every local slot
  float *ax, *ay, *drho;
};

/// The equation of state's pass over slots [begin, end) (a multiple of kSimdGroup apart): p / rho^2 into
/// pressure_term and both records, with tait_pressure_float's arithmetic lane by lane (the same bits).
void simd_wcsph_state(const float* x, const float* y, const float* vx, const float* vy, const float* rho,
                      std::size_t begin, std::size_t end, float rho0, float B, float* pressure_term, float* kinematic,
                      float* state);

/// ax, ay (gravity included) and drho of groups [g0, g1), over the fluid neighbours in `lists`.
void simd_wcsph_fluid(const SellLists& lists, const WcsphFluidStreams& s, std::size_t g0, std::size_t g1,
                      const WcsphSimdConstants& K);

/// What the density's leapfrog pass finds on its way: the largest speed squared and acceleration squared (in double,
/// for the step limit's diagnostic, common/wcsph.hpp: wcsph_step_limit) and whether a new density is not finite.
struct WcsphStepMaxima {
  double speed2 = 0, acceleration2 = 0;
  bool flagged = false;
};

/// The density's leapfrog (leapfrog_density, common/wcsph.hpp: each right-hand side in double from the float
/// operands, rounded once, the same bits) over slots [begin, end), after the kinematics' pass, and the maxima.
WcsphStepMaxima simd_wcsph_density_step(float* rho_half, float* rho, const float* drho, const float* vx,
                                        const float* vy, const float* ax, const float* ay, std::size_t begin,
                                        std::size_t end, double dt, bool first);

}  // namespace sph
