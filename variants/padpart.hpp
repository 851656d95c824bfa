// PadPart's particle record (report VII-C), in a header because the rungs after PadPart (Chunk, Dynamic,
// LoadBal and theirs) keep it; see variants/padpart.cpp for the rung's delta.
#pragma once

#include "variants/grids/particle.hpp"
#include "variants/parallel_rung.hpp"

namespace sph {

/// particle_t padded to a whole 64-byte cache line (and aligned to one).
template <class Real>
struct alignas(kCacheLine) PaddedParticle : Particle<Real> {};
static_assert(sizeof(PaddedParticle<float>) == kCacheLine, "PadPart: one particle per cache line");

}  // namespace sph
