// Gather's traversal (variants/gather.cpp): CSR full lists, each pair twice, once under each particle; each
// particle sums its own list into registers and writes only itself, so the passes need no colouring on a team.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "common/kernels.hpp"
#include "common/timer.hpp"
#include "variants/lists/csr.hpp"

namespace sph {

/// Gather: CSR full lists (each pair twice); each particle sums its own list and writes only itself.
struct FullListTraversal : CsrLists<OtherSlots> {
  static constexpr bool kFullLists = true;

  template <class Exec>
  void forces(SoaParticles& p, const KernelConstants<float>& K, typename Exec::Partition& share,
              PhaseStopwatch& watch) {
    const std::size_t n = p.n;
    const float *x = p.x.data(), *y = p.y.data(), *vx = p.vx.data(), *vy = p.vy.data();
    float *rho = p.rho.data(), *ax = p.ax.data(), *ay = p.ay.data();
    Exec::region(share.threads(), [&] {
      Exec::for_my_share(share, [&](std::size_t lo, std::size_t hi_padded) {
        const std::size_t hi = std::min(hi_padded, n);
        for (std::size_t s = lo; s < hi; ++s) {
          float sum = 0;
          for (std::uint32_t k = offsets[s]; k < offsets[s + 1]; ++k) {
            const std::uint32_t t = neighbours[k];
            float w;
            if (density_contribution(x[s] - x[t], y[s] - y[t], K, w)) sum += w;
          }
          add_self_density(sum, K);
          rho[s] = sum;
        }
      });
      Exec::barrier();
      Exec::master([&] { watch.lap(Phase::density); });
      with_pair_terms(K.viscous, [&](auto terms) {
        Exec::for_my_share(share, [&](std::size_t lo, std::size_t hi_padded) {
          const std::size_t hi = std::min(hi_padded, n);
          for (std::size_t s = lo; s < hi; ++s) {
            float sx = 0, sy = -K.gravity;
            for (std::uint32_t k = offsets[s]; k < offsets[s + 1]; ++k) {
              const std::uint32_t t = neighbours[k];
              float fx, fy;
              if (force_contribution(terms, x[s] - x[t], y[s] - y[t], vx[s] - vx[t], vy[s] - vy[t], rho[s], rho[t], K,
                                     fx, fy))
                sx += fx, sy += fy;
            }
            ax[s] = sx, ay[s] = sy;
          }
        });
      });
    });
    watch.lap(Phase::force);
  }
};

}  // namespace sph
