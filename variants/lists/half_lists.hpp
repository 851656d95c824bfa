// SoA's traversal (variants/soa.cpp): CSR half lists, each pair once under its smaller slot, walked with the shared
// kernels (common/kernels.hpp); each pair updates both particles, so it runs on one thread only.
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "common/kernels.hpp"
#include "common/timer.hpp"
#include "variants/lists/csr.hpp"
#include "variants/lists/serial.hpp"

namespace sph {

/// SoA: CSR half lists (each pair once, under its smaller slot), the shared kernels, updates to both.
struct HalfListTraversal : CsrLists<LaterSlots> {
  static constexpr bool kFullLists = false;

  template <class Exec>
  void forces(SoaParticles& p, const KernelConstants<float>& K, typename Exec::Partition&, PhaseStopwatch& watch) {
    static_assert(std::is_same_v<Exec, Serial>, "half lists scatter to both particles: serial only");
    const std::size_t n = p.n;
    float *x = p.x.data(), *y = p.y.data(), *rho = p.rho.data();
    for (std::size_t s = 0; s < n; ++s) rho[s] = 0;
    for (std::size_t s = 0; s < n; ++s) {
      add_self_density(rho[s], K);
      for (std::uint32_t k = offsets[s]; k < offsets[s + 1]; ++k) {
        const std::uint32_t t = neighbours[k];
        float w;
        if (density_contribution(x[s] - x[t], y[s] - y[t], K, w)) rho[s] += w, rho[t] += w;
      }
    }
    watch.lap(Phase::density);
    float *vx = p.vx.data(), *vy = p.vy.data(), *ax = p.ax.data(), *ay = p.ay.data();
    for (std::size_t s = 0; s < n; ++s) ax[s] = 0, ay[s] = -K.gravity;
    with_pair_terms(K.viscous, [&](auto terms) {
      for (std::size_t s = 0; s < n; ++s) {
        for (std::uint32_t k = offsets[s]; k < offsets[s + 1]; ++k) {
          const std::uint32_t t = neighbours[k];
          float fx, fy;
          if (force_contribution(terms, x[s] - x[t], y[s] - y[t], vx[s] - vx[t], vy[s] - vy[t], rho[s], rho[t], K, fx,
                                 fy)) {
            ax[s] += fx, ay[s] += fy;
            ax[t] -= fx, ay[t] -= fy;
          }
        }
      }
    });
    watch.lap(Phase::force);
  }
};

}  // namespace sph
