// The Highway kernel of the wcsph list rungs (variants/wcsphsimd.cpp, variants/wcsphpar.cpp): the second physics
// model's fluid pass (common/wcsph.hpp) over sliced-ELLPACK full lists (variants/lists/simd_kernels.hpp), momentum,
// continuity and density diffusion fused into one pass over each particle's neighbours, since all three read only
// the state the step starts from.
//
// Records: 8 floats a particle, (x, y, vx, vy | rho, p / rho^2, 1 / rho, 0), written once a step by the equation of
// state's pass; a lane takes its neighbour's eight with two 16-byte loads (LoadRecords, no gathers).
// Arithmetic (validated by the wcsph gate against the double reference, common/validate.hpp): r = r2 / sqrt(r2) from
// the reciprocal square-root estimate and one Newton step, the viscosity's 1 / ((r2 + eta2) (rho_i + rho_j)) from
// the reciprocal estimate and one Newton step, multiply-adds fused where the target has FMA; the terms are the
// reference's, grouped as m f (coefficient) r_ij and m f (diffusion / rho_j - v_ij . r_ij). Each lane sums its list
// in order, so the result does not depend on how groups are split between threads.
#pragma once

#include <cstddef>

#include "variants/lists/simd_kernels.hpp"

namespace sph {

/// Floats per particle in the wcsph records.
inline constexpr std::size_t kWcsphRecordFloats = 8;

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

/// The fields the fluid pass reads of a group's own particles and writes (SoA streams of the sorted slots).
struct WcsphFluidStreams {
  const float *x, *y, *vx, *vy, *rho, *pressure_term;  // pressure_term: p / rho^2
  const float* records;                                // kWcsphRecordFloats per slot, every local slot
  float *ax, *ay, *drho;
};

/// ax, ay (gravity included) and drho of groups [g0, g1), over the fluid neighbours in `lists`.
void simd_wcsph_fluid(const SellLists& lists, const WcsphFluidStreams& s, std::size_t g0, std::size_t g1,
                      const WcsphSimdConstants& K);

}  // namespace sph
