// The pair kernels of the SIMD rungs (variants/simd.cpp, variants/simdpar.cpp), written once with Google
// Highway and compiled for every x86-64 target it knows (SSE2/SSSE3/SSE4, AVX2, AVX-512); the best one the
// CPU supports is chosen at run time, so the binary runs on any x86-64 and needs no -march flag.
//
// Lists: sliced ELLPACK. Particles are taken in groups of kSimdGroup consecutive (sorted) particles; group g
// stores its lists column by column, entry k of lane l at index[start[g] + k * kSimdGroup + l], as wide as
// its longest list. A vector of lanes then loads its k-th neighbours with one contiguous load and gathers
// their fields. Shorter lists are padded with the particle's own index and masked by length. Sorting along
// a space-filling curve keeps a group's list lengths close, so the padding is small (measured by the rung's
// list_stats: listed entries against padded slots).
//
// Arithmetic (not the starter's; validated by the f64 gate, common/validate.hpp):
//   density: rho_i = C sum_j (h2 - r2)^3 + self, with C applied once to the sum;
//   force:   1 / r and 1 / (rho_i rho_j) from the hardware's reciprocal (square-root) estimates refined
//            by one Newton step (about 1 ulp; no square root or division in the loop), q = r2 (1 / r) / h,
//            the pressure and viscosity terms as the starter's, multiply-adds fused where the target has FMA.
// Each lane's sum runs over its list in order, so the result does not depend on how groups are split
// between threads. The estimates differ between instruction sets (12 bits on SSE/AVX2, 14 on AVX-512,
// before the Newton step), so the bits are those of this machine's target at any thread count, not the
// same on every x86-64.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "check.hpp"

namespace sph {

inline constexpr std::size_t kSimdGroup = 16;  // a multiple of every target's float lane count

struct SellLists {
  std::vector<std::int32_t> index;   // the groups' padded columns of neighbour indices
  std::vector<std::uint32_t> start;  // groups + 1: where each group's columns begin in index
  std::vector<std::int32_t> length;  // one per (padded) particle: its real list length
  [[nodiscard]] std::size_t groups() const { return start.empty() ? 0 : start.size() - 1; }
  [[nodiscard]] std::size_t width(std::size_t g) const { return (start[g + 1] - start[g]) / kSimdGroup; }
};

/// The constants of the SIMD kernels (in float, from KernelConstants<float>).
struct SimdConstants {
  float h2 = 0;
  float inv_h = 0;
  float density_scale = 0;
  float self_density = 0;
  float force_scale = 0;
  float pressure_scale = 0;
  float viscosity_scale = 0;
  float twice_rest_density = 0;
  float gravity = 0;
  bool viscous = true;
};

/// What the pair kernels read of the particles: the SoA streams (for the lanes' own particles) and the same
/// positions and velocities interleaved in pairs (x0 y0 x1 y1 ..., vx0 vy0 ...), from which a neighbour's two
/// fields are gathered as one 64-bit element.
struct PairStreams {
  const float *x, *y, *vx, *vy;
  const float *xy, *vxy;
};

/// rho of groups [g0, g1).
void simd_density(const SellLists& lists, const PairStreams& s, float* rho, std::size_t g0, std::size_t g1,
                  const SimdConstants& K);

/// ax, ay of groups [g0, g1) (gravity included): pressure, and viscosity when K.viscous.
void simd_forces(const SellLists& lists, const PairStreams& s, const float* rho, float* ax, float* ay, std::size_t g0,
                 std::size_t g1, const SimdConstants& K);

/// The streams the integrate-and-check pass works on (SoA, one entry per particle).
struct SoaStreams {
  float *x, *y, *vx, *vy, *vxh, *vyh;
  const float *ax, *ay, *rho;
  const float *x0, *y0;  // positions at the last list build
};

/// The state check's fast filter: inside [lo, hi]^2, speed^2 at most
/// speed2_limit, every field finite. A particle that fails it is checked exactly by the caller.
struct FilterLimits {
  float lo, hi, speed2_limit;

  /// Margins inside check_particle's tight box and speed limit, so that "surely fine" implies "accepted".
  static FilterLimits from(const CheckLimits& limits) {
    return {static_cast<float>(-0.9 * kEscapeTolerance), static_cast<float>(1 + 0.9 * kEscapeTolerance),
            static_cast<float>(0.98 * limits.h * limits.h / (limits.dt * limits.dt))};
  }
  /// The scalar filter (the vector one in simd_kernels.cpp tests the same, lane by lane).
  [[nodiscard]] bool surely_fine(float x, float y, float vx, float vy, float vxh, float vyh, float ax, float ay,
                                 float rho) const {
    constexpr float big = std::numeric_limits<float>::max();
    const bool inside = x >= lo && x <= hi && y >= lo && y <= hi;
    const bool slow = vx * vx + vy * vy <= speed2_limit;
    const bool finite = std::fabs(vxh) <= big && std::fabs(vyh) <= big && std::fabs(ax) <= big &&
                        std::fabs(ay) <= big && std::fabs(rho) <= big;
    return inside && slow && finite;
  }
};

struct IntegrateResult {
  float largest_displacement2 = 0;  // since the last build, over the particles passed
  bool flagged = false;             // some particle failed the fast filter (or is NaN)
};

/// Leapfrog (the start step when `first`) for particles [begin, end), with the starter's arithmetic bit for
/// bit: every right-hand side in double from the float operands, rounded to float once (as
/// common/integrate.hpp, which the tail and the tests compare against); then the walls (common/integrate.hpp,
/// applied lane by lane to the rare particle outside the unit square) when `walls`; then the displacement since
/// the build and the fast filter.
IntegrateResult simd_integrate(const SoaStreams& s, std::size_t begin, std::size_t end, bool first, double dt,
                               bool walls, const FilterLimits& filter);

/// The instruction set the dispatcher chose on this CPU ("AVX3" is AVX-512), for provenance.
const char* simd_target_name();

}  // namespace sph
