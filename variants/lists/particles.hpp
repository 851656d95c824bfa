// The list family's storage (variants/lists/): every field in its own float stream (structure of arrays), the
// original index of every slot, and the positions at the last list build. The streams are padded to a multiple of
// kSimdGroup with inert particles far outside the box (never listed), so that vector loads of a last, partial
// group stay inside them.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "variants/lists/simd_kernels.hpp"

namespace sph {

/// The particles as nine float streams (plus ids and build positions), padded to whole groups.
struct SoaParticles {
  std::size_t n = 0;
  std::vector<float> x, y, vx, vy, vxh, vyh, ax, ay, rho;
  std::vector<std::uint32_t> ids;
  std::vector<float> x0, y0;  // positions at the last list build

  [[nodiscard]] std::size_t padded() const { return x.size(); }
  /// The streams one step hands the next (positions, velocities, half-step velocities), for passes that treat
  /// them alike (the sort's permutation).
  [[nodiscard]] std::array<std::vector<float>*, 6> carried() { return {&x, &y, &vx, &vy, &vxh, &vyh}; }
  /// The force pass's outputs: every force pass rewrites them (all n) before anything reads them.
  [[nodiscard]] std::array<std::vector<float>*, 3> force_outputs() { return {&rho, &ax, &ay}; }
  void resize(std::size_t count, float rho0) {
    n = count;
    const std::size_t pad = (count + kSimdGroup - 1) / kSimdGroup * kSimdGroup;
    for (std::vector<float>* f : {&x, &y}) f->assign(pad, 4.0f);  // inert: far outside, never listed
    for (std::vector<float>* f : {&vx, &vy, &vxh, &vyh, &ax, &ay}) f->assign(pad, 0.0f);
    rho.assign(pad, rho0);
    ids.resize(count);
    x0.resize(count);
    y0.resize(count);
  }
};

}  // namespace sph
