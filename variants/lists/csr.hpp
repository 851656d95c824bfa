// Compressed sparse row lists (variants/lists/): one array of neighbours and each particle's offset into it, copied
// from the candidate pass's runs (variants/lists/candidates.hpp). SoA keeps each pair once (half lists), Gather
// twice (full lists); Keep says which candidates a particle's list takes.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "common/integrate.hpp"
#include "variants/lists/candidates.hpp"

namespace sph {

/// CSR lists from the runs: offsets (n + 1) and one array of neighbours.
template <class Exec, class Keep>
inline void build_csr(const ListBuildInput& in, std::size_t chunk, Keep&& keep, ChunkedRuns& runs,
                      std::vector<std::uint32_t>& offsets, std::vector<std::uint32_t>& neighbours,
                      typename Exec::Partition* split = nullptr) {
  const std::size_t n = in.particles.n;
  runs.collect<Exec>(in, chunk, keep, split);
  offsets.resize(n + 1);
  offsets[0] = 0;
  for (std::size_t s = 0; s < n; ++s) offsets[s + 1] = offsets[s] + static_cast<std::uint32_t>(runs.length[s]);
  neighbours.resize(offsets[n]);
  Exec::region(Exec::team(), [&] {
    Exec::for_chunks(n, chunk, [&](std::size_t lo, std::size_t hi) {
      for (std::size_t s = lo; s < hi; ++s) std::copy_n(runs.run(s), runs.length[s], neighbours.data() + offsets[s]);
    });
  });
}

/// CSR lists (offsets per particle, one array of neighbours), built from the runs of one candidate pass;
/// Keep decides which candidates a particle's list takes.
template <class Keep>
struct CsrLists {
  ChunkedRuns runs;
  std::vector<std::uint32_t> offsets, neighbours;

  template <class Exec>
  void build(const ListBuildInput& in, std::size_t chunk, typename Exec::Partition* split) {
    build_csr<Exec>(in, chunk, Keep{}, runs, offsets, neighbours, split);
  }
  template <class Visit>
  void for_each_listed(Visit&& visit) const {
    for (std::size_t s = 0; s + 1 < offsets.size(); ++s)
      for (std::uint32_t k = offsets[s]; k < offsets[s + 1]; ++k) visit(s, neighbours[k]);
  }

  /// The step's last pass over particles [lo, hi) (SoA, Gather): the leapfrog as whole-array passes (the starter's
  /// per-component arithmetic, so the same bits as integrate_particle), then walls, the displacement since the build
  /// and the state check's fast filter.
  void begin_integrate(const SoaParticles&) {}
  template <bool Walls>
  IntegrateResult integrate_range(SoaParticles& p, std::size_t lo, std::size_t hi, bool first, double dt,
                                  const FilterLimits& filter) {
    const std::size_t m = hi - lo;
    if (first) {
      leapfrog_start_arrays(m, &p.x[lo], &p.vxh[lo], &p.vx[lo], &p.ax[lo], dt);
      leapfrog_start_arrays(m, &p.y[lo], &p.vyh[lo], &p.vy[lo], &p.ay[lo], dt);
    } else {
      leapfrog_step_arrays(m, &p.x[lo], &p.vxh[lo], &p.vx[lo], &p.ax[lo], dt);
      leapfrog_step_arrays(m, &p.y[lo], &p.vyh[lo], &p.vy[lo], &p.ay[lo], dt);
    }
    const SoaStreams streams{p.x.data(),  p.y.data(),  p.vx.data(),  p.vy.data(), p.vxh.data(), p.vyh.data(),
                             p.ax.data(), p.ay.data(), p.rho.data(), p.x0.data(), p.y0.data()};
    IntegrateResult r;
    for (std::size_t i = lo; i < hi; ++i) {
      if constexpr (Walls) {
        // reflect_walls tests the four walls in the starter's order; inside the box it does nothing.
        if (!(p.x[i] >= 0 && p.x[i] <= 1 && p.y[i] >= 0 && p.y[i] <= 1))
          reflect_walls<float>({{&p.x[i], &p.y[i]}, {&p.vx[i], &p.vy[i]}, {&p.vxh[i], &p.vyh[i]}});
      }
      account_particle(streams, i, filter, r);
    }
    return r;
  }

  [[nodiscard]] std::size_t listed() const { return neighbours.size(); }
  [[nodiscard]] std::size_t slots() const { return neighbours.size(); }
  [[nodiscard]] std::size_t bytes() const { return (offsets.capacity() + neighbours.capacity()) * 4 + runs.bytes(); }
};

struct LaterSlots {  // half lists: each pair once, under its smaller slot
  bool operator()(std::size_t s, std::uint32_t t) const { return t > s; }
};
struct OtherSlots {  // full lists: each pair under both of its particles
  bool operator()(std::size_t s, std::uint32_t t) const { return t != s; }
};

}  // namespace sph
