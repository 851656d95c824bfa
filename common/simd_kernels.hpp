// The pair kernels of the SIMD rungs (variants/simd.cpp, variants/simdpar.cpp), written once with Google
// Highway and compiled for every x86-64 target it knows (SSE2/SSSE3/SSE4, AVX2, AVX-512); the best one the
// CPU supports is chosen at run time, so the binary runs on any x86-64 and needs no -march flag.
//
// Lists: sliced ELLPACK. Particles are taken in groups of kSimdGroup consecutive (sorted) particles; group g
// stores its lists column by column, entry k of lane l at index[start[g] + k * kSimdGroup + l], as wide as
// its longest list. A vector of lanes then loads its k-th neighbours' indices with one contiguous load and
// each neighbour's (x, y, vx, vy) with one 16-byte load of its record, transposed into lanes (no gather
// instructions: on this machine they cost more per float than a load costs per record). Shorter lists are
// padded with the particle's own index and masked by length. Sorting along a space-filling curve keeps a
// group's list lengths close, so the padding is small (the benchmark's slots_per_particle against
// listed_per_particle). The list build tests a box's candidates a vector at a time too (simd_select_near).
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
/// positions and velocities as one 16-byte record per particle (x0 y0 vx0 vy0 x1 ...), from which a neighbour's
/// four fields come with one load.
struct PairStreams {
  const float *x, *y, *vx, *vy;
  const float* records;
};

/// records[4 i ..] = (x, y, vx, vy) of particles [begin, end): PairStreams::records from the SoA streams.
inline void fill_records(const float* x, const float* y, const float* vx, const float* vy, std::size_t begin,
                         std::size_t end, float* records) {
  for (std::size_t i = begin; i < end; ++i)
    records[4 * i] = x[i], records[4 * i + 1] = y[i], records[4 * i + 2] = vx[i], records[4 * i + 3] = vy[i];
}

/// rho of groups [g0, g1).
void simd_density(const SellLists& lists, const PairStreams& s, float* rho, std::size_t g0, std::size_t g1,
                  const SimdConstants& K);

/// ax, ay of groups [g0, g1) (gravity included): pressure, and viscosity when K.viscous.
void simd_forces(const SellLists& lists, const PairStreams& s, const float* rho, float* ax, float* ay, std::size_t g0,
                 std::size_t g1, const SimdConstants& K);

/// The candidates that one box's particles share in the list build: the slots of its (up to) 9 neighbour boxes
/// as ranges [begin, end), in the build's fixed order (ranges that touch are merged: the same slots in the same
/// order).
struct CandidateRanges {
  std::uint32_t range[9][2];
  int boxes = 0;
  std::size_t candidates = 0;  // slots in all of them
};

/// SIMD's list build for one box's particles [begin, end) (at x[s], y[s]; `size` is the streams' padded length):
/// copies the candidates into the contiguous scratch streams cx, cy, slot (room for candidates + 2 kSimdGroup
/// entries), then for each particle in order appends to out, from entry `used`, the candidate slots other than s
/// closer than sqrt(r2) (the test dx * dx + dy * dy < r2 in float, unfused: the scalar build's bits, so the same
/// lists), in candidate order, recording local_start[s] and length[s]. Returns the new end; may write up to
/// kSimdGroup entries past it (out must have that room).
std::size_t simd_select_near(const CandidateRanges& c, const float* x, const float* y, std::size_t size,
                             std::size_t begin, std::size_t end, float r2, float* cx, float* cy, std::uint32_t* slot,
                             std::uint32_t* out, std::size_t used, std::uint32_t* local_start, std::int32_t* length);

/// The streams the integrate-and-check pass works on (SoA, one entry per particle).
struct SoaStreams {
  float *x, *y, *vx, *vy, *vxh, *vyh;
  const float *ax, *ay, *rho;
  const float *x0, *y0;      // positions at the last list build
  float* records = nullptr;  // when set: PairStreams::records of the particles passed, written from the results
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
