// Memory budget for refusing runs that would not fit, before any work (docs/physics.md, the command line).
#pragma once

#include <cstddef>

namespace sph {

/// Generous per-particle footprint used for the up-front refusal: the starter's state (9 floats),
/// a binned copy of it, an identity array and the frame buffer, in double precision, rounded up.
inline constexpr double kBytesPerParticleEstimate = 256.0;

/// Half of the physical memory: a run is refused when its estimate exceeds this.
double memory_budget_bytes();

}  // namespace sph
