// The pair kernels of the SIMD rungs (variants/simd.cpp, variants/simdpar.cpp), written once with Google
// Highway and compiled for every x86-64 target it knows (SSE2/SSSE3/SSE4, AVX2, AVX-512); the best one the
// CPU supports is chosen at run time, so the binary runs on any x86-64 and needs no -march flag.
//
// Lists: sliced ELLPACK. Particles are taken in groups of kSimdGroup consecutive (sorted) particles; group g
// stores its lists column by column, entry k of lane l at start + k * kSimdGroup + l of its stream, as wide as
// its longest list; entries are 16-bit offsets from the group's first slot where they fit, else 32-bit slots
// (SellLists). Each lane reads its k-th neighbour's index with one scalar load and the neighbour's (x, y, vx, vy)
// with one 16-byte load of its record, transposed into lanes (no gather instructions: on this machine they cost
// more per float than a load costs per record). Shorter lists are padded with the particle's own slot and masked
// by length. Sorting along a space-filling curve keeps a group's list lengths close, so the padding is small (the
// benchmark's slots_per_particle against listed_per_particle), and its neighbours near along the curve, so most
// groups are narrow. The list build tests a box's candidates a vector at a time too (simd_select_near).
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

#include "common/check.hpp"

namespace sph {

inline constexpr std::size_t kSimdGroup = 16;  // a multiple of every target's float lane count

/// A neighbour may sit this many slots from its group's first slot and still be stored narrow (16 bits).
inline constexpr std::int32_t kNarrowReach = 32767;

/// Each group's columns lie in one of two streams. Narrow, the usual case: an entry is the neighbour's slot minus
/// the group's first slot, in 16 bits, half the bytes of the index stream that the pair passes read twice a step.
/// Wide: the slot itself in 32 bits, for a group with a neighbour farther than the reach along the curve (where a
/// Z-order curve jumps between its quadrants, and the MPI rung's ghosts).
struct SellLists {
  struct Group {
    std::uint32_t start = 0;  // where its columns begin in its stream
    std::uint32_t width = 0;  // its longest list: columns of kSimdGroup entries
    bool wide = false;
  };
  std::vector<std::int16_t> narrow;  // the narrow groups' columns: offsets from the group's first slot (room for all)
  std::vector<std::int32_t> wide;    // the wide groups' columns: slots
  std::vector<Group> group;
  std::vector<std::int32_t> length;  // one per (padded) particle: its real list length
  [[nodiscard]] std::size_t groups() const { return group.size(); }
  /// All groups' columns, entries and padding: the narrow stream's size, since it has room for every group.
  [[nodiscard]] std::size_t slots() const { return narrow.size(); }
  /// The slot of entry k of lane l's list in group g.
  [[nodiscard]] std::size_t neighbour(std::size_t g, std::size_t l, std::size_t k) const {
    const std::size_t at = group[g].start + k * kSimdGroup + l;
    return group[g].wide ? static_cast<std::size_t>(wide[at])
                         : static_cast<std::size_t>(static_cast<std::ptrdiff_t>(g * kSimdGroup) + narrow[at]);
  }
  [[nodiscard]] std::size_t bytes() const {
    return narrow.capacity() * sizeof(std::int16_t) + wide.capacity() * sizeof(std::int32_t) +
           group.capacity() * sizeof(Group) + length.capacity() * sizeof(std::int32_t);
  }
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

/// The pair kernels read the particles' positions and velocities as one 16-byte record per particle (x0 y0 vx0 vy0
/// x1 ...), from which a neighbour's four fields come with one load, and the lanes' own with one interleaved load of
/// the group's records (not from the SoA streams: the group's records are read as neighbours' anyway, so the own
/// fields cost no memory traffic of their own). The padded slots' records must be there too.
///
/// records[4 i ..] = (x, y, vx, vy) of particles [begin, end), from the SoA streams.
inline void fill_records(const float* x, const float* y, const float* vx, const float* vy, std::size_t begin,
                         std::size_t end, float* records) {
  for (std::size_t i = begin; i < end; ++i)
    records[4 * i] = x[i], records[4 * i + 1] = y[i], records[4 * i + 2] = vx[i], records[4 * i + 3] = vy[i];
}

/// rho of groups [g0, g1).
void simd_density(const SellLists& lists, const float* records, float* rho, std::size_t g0, std::size_t g1,
                  const SimdConstants& K);

/// ax, ay of groups [g0, g1) (gravity included): pressure, and viscosity when K.viscous.
void simd_forces(const SellLists& lists, const float* records, const float* rho, float* ax, float* ay, std::size_t g0,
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
  float* records = nullptr;  // when set: the pair kernels' records of the particles passed, written from the results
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

/// Adds particle i of the streams, just integrated, to r: its displacement since the build, and whether the fast
/// filter flags it (a NaN displacement flags it too). The scalar passes' per-particle tail (the SIMD pass's and the
/// CSR rungs' whole pass).
inline void account_particle(const SoaStreams& s, std::size_t i, const FilterLimits& f, IntegrateResult& r) {
  const float dx = s.x[i] - s.x0[i], dy = s.y[i] - s.y0[i];
  const float moved = dx * dx + dy * dy;
  r.largest_displacement2 = moved > r.largest_displacement2 ? moved : r.largest_displacement2;
  r.flagged |= !f.surely_fine(s.x[i], s.y[i], s.vx[i], s.vy[i], s.vxh[i], s.vyh[i], s.ax[i], s.ay[i], s.rho[i]) ||
               !(moved == moved);
}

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
