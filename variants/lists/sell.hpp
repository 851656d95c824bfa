// Sliced ELLPACK lists (variants/lists/): the candidate pass's runs laid out group by group of kSimdGroup particles,
// column by column, so that a vector of particles takes its k-th neighbours with one load each (the storage is
// SellLists, variants/lists/simd_kernels.hpp), and the traversal that walks them with the Highway kernels (SIMD and
// every rung after it).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "common/kernels.hpp"
#include "common/timer.hpp"
#include "variants/lists/candidates.hpp"
#include "variants/lists/simd_kernels.hpp"

namespace sph {

/// The Highway kernels' constants from the shared ones.
inline SimdConstants simd_constants(const KernelConstants<float>& K) {
  SimdConstants S;
  S.h2 = K.h2;
  S.inv_h = 1.0f / K.h;
  S.density_scale = K.density_scale;
  S.self_density = static_cast<float>(K.self_density);
  S.force_scale = K.force_scale;
  S.pressure_scale = K.pressure_scale;
  S.viscosity_scale = K.viscosity_scale;
  S.twice_rest_density = K.twice_rest_density;
  S.gravity = K.gravity;
  S.viscous = K.viscous;
  return S;
}

/// Lays the runs of particles [0, n) out as sliced ELLPACK over `padded` slots (whole groups): each group as
/// wide as its longest run, shorter lists padded with the particle's own slot (masked by length), in the narrow
/// stream when the group's span (ChunkedRuns::lowest, highest: its candidates and its own slots) lies within
/// `reach` slots of its first slot, else in the wide one (SellLists; tests pass a smaller reach to make groups
/// wide). Returns the number of real entries.
template <class Exec>
inline std::size_t lay_out_sell(const ChunkedRuns& runs, std::size_t n, std::size_t padded, std::size_t chunk,
                                SellLists& lists, std::int32_t reach = kNarrowReach,
                                const typename Exec::Partition* split = nullptr) {
  const std::size_t groups = padded / kSimdGroup;
  lists.length.resize(padded);
  lists.group.resize(groups);
  // Lane `lane` of group g's columns, entries counted from `base` (its first slot when narrow), the padding's too
  // (unsigned 32-bit differences: their low 16 bits are a narrow offset's two's complement).
  auto fill = [&](std::size_t g, std::size_t lane, auto* columns, std::uint32_t base) {
    using Entry = std::remove_reference_t<decltype(*columns)>;
    const std::size_t s = g * kSimdGroup + lane, width = lists.group[g].width;
    Entry* column = columns + lane;
    std::size_t k = 0;
    if (s < n)
      for (const std::uint32_t *t = runs.run(s), *end = t + lists.length[s]; t != end; ++t)
        column[kSimdGroup * k++] = static_cast<Entry>(*t - base);
    for (; k < width; ++k) column[kSimdGroup * k] = static_cast<Entry>(static_cast<std::uint32_t>(s) - base);
  };
  // Every group gets room in the narrow stream (a wide group's stays unused: a few percent of the slots), so that
  // one parallel pass can choose each group's stream from its span and write the narrow ones; the wide ones follow.
  // The groups' widths and the lengths are taken on the threads too; only the running sum of the widths (one
  // number per group) is serial.
  std::size_t real_entries = 0;
  Exec::region(Exec::team(), [&] {
    std::size_t entries = 0;
    Exec::for_chunks(
        padded, chunk,
        [&](std::size_t lo, std::size_t hi) {
          for (std::size_t g = lo / kSimdGroup; g < hi / kSimdGroup; ++g) {
            std::int32_t width = 0;
            for (std::size_t s = g * kSimdGroup; s < (g + 1) * kSimdGroup; ++s) {
              lists.length[s] = runs.length[s];
              width = std::max(width, lists.length[s]);
              entries += static_cast<std::size_t>(lists.length[s]);
            }
            lists.group[g] = {0, static_cast<std::uint32_t>(width), false};
          }
        },
        split);
    Exec::critical([&] { real_entries += entries; });
    Exec::single([&] {
      std::size_t narrow_slots = 0;
      for (SellLists::Group& group : lists.group)
        group.start = static_cast<std::uint32_t>(narrow_slots), narrow_slots += group.width * kSimdGroup;
      lists.narrow.resize(narrow_slots);
    });
    Exec::for_chunks(
        padded, chunk,
        [&](std::size_t lo, std::size_t hi) {
          for (std::size_t g = lo / kSimdGroup; g < hi / kSimdGroup; ++g) {
            const auto first = static_cast<std::int64_t>(g * kSimdGroup);
            if (static_cast<std::int64_t>(runs.highest[g]) - first > reach ||
                first - static_cast<std::int64_t>(runs.lowest[g]) > reach) {
              lists.group[g].wide = true;
              continue;
            }
            std::int16_t* columns = lists.narrow.data() + lists.group[g].start;
            for (std::size_t lane = 0; lane < kSimdGroup; ++lane)
              fill(g, lane, columns, static_cast<std::uint32_t>(first));
          }
        },
        split);
  });
  std::size_t wide_slots = 0;
  for (SellLists::Group& group : lists.group)
    if (group.wide) group.start = static_cast<std::uint32_t>(wide_slots), wide_slots += group.width * kSimdGroup;
  lists.wide.resize(wide_slots);
  for (std::size_t g = 0; g < groups; ++g)
    if (lists.group[g].wide)
      for (std::size_t lane = 0; lane < kSimdGroup; ++lane) fill(g, lane, lists.wide.data() + lists.group[g].start, 0);
  return real_entries;
}

/// The order of a list's entries before it is laid out: the candidate pass's (memory order: the boxes in rank order,
/// each box's slots in order). IdOrder's policy, ByIdentity (variants/idorder.hpp), sorts them by original index.
struct MemoryOrder {
  template <class Exec>
  static void arrange(ChunkedRuns&, const std::uint32_t* /*ids*/, std::size_t /*n*/, std::size_t /*chunk*/) {}
};

/// SIMD: full lists in sliced ELLPACK (variants/lists/simd_kernels.hpp), walked by the Highway kernels; RunOrder
/// arranges each list's entries before the layout.
template <class RunOrder = MemoryOrder>
struct SellTraversal {
  static constexpr bool kFullLists = true;
  ChunkedRuns runs;
  SellLists lists;
  std::vector<float> records;    // (x, y, vx, vy) per particle, padding included (simd_kernels.hpp)
  bool records_current = false;  // written by the last integrate pass (else refreshed before the density pass)
  std::size_t real_entries = 0;

  template <class Exec>
  void build(const ListBuildInput& in, std::size_t chunk, typename Exec::Partition* split) {
    const std::size_t n = in.particles.n, padded = in.particles.padded();
    runs.collect_full_vectorised<Exec>(in, chunk, split);
    records_current = false;  // the particles were permuted
    RunOrder::template arrange<Exec>(runs, in.particles.ids.data(), n, chunk);
    real_entries = lay_out_sell<Exec>(runs, n, padded, chunk, lists, kNarrowReach, split);
  }

  template <class Exec>
  void forces(SoaParticles& p, const KernelConstants<float>& K, typename Exec::Partition& share,
              PhaseStopwatch& watch) {
    const SimdConstants S = simd_constants(K);
    const bool refresh = take_records(p);
    Exec::region(share.threads(), [&] {
      density_pass<Exec>(p, S, share, refresh);
      Exec::barrier();
      Exec::master([&] { watch.lap(Phase::density); });
      force_pass<Exec>(p, S, share);
    });
    watch.lap(Phase::force);
  }

  /// The density pass alone, then the force pass alone: for a rung that refreshes its ghosts' densities between
  /// them (the MPI rung). Together they are forces().
  template <class Exec>
  void density(SoaParticles& p, const SimdConstants& S, typename Exec::Partition& share) {
    const bool refresh = take_records(p);
    Exec::region(share.threads(), [&] { density_pass<Exec>(p, S, share, refresh); });
  }
  template <class Exec>
  void force(SoaParticles& p, const SimdConstants& S, typename Exec::Partition& share) {
    Exec::region(share.threads(), [&] { force_pass<Exec>(p, S, share); });
  }

  /// The step's last pass over particles [lo, hi): Highway's integrate-and-check (simd_kernels.hpp), which also
  /// writes the next force pass's records of those particles (begin_integrate takes them, once, before the threads:
  /// they are then current).
  void begin_integrate(const SoaParticles& p) {
    records.resize(4 * p.local());
    records_current = true;
  }
  template <bool Walls>
  IntegrateResult integrate_range(SoaParticles& p, std::size_t lo, std::size_t hi, bool first, double dt,
                                  const FilterLimits& filter) {
    const SoaStreams streams{p.x.data(),  p.y.data(),  p.vx.data(),  p.vy.data(), p.vxh.data(), p.vyh.data(),
                             p.ax.data(), p.ay.data(), p.rho.data(), p.x0.data(), p.y0.data(),  records.data()};
    return simd_integrate(streams, lo, hi, first, dt, Walls, filter);
  }

  template <class Visit>
  void for_each_listed(Visit&& visit) const {
    for (std::size_t g = 0; g < lists.groups(); ++g)
      for (std::size_t l = 0; l < kSimdGroup; ++l) {
        const std::size_t s = g * kSimdGroup + l;
        for (std::int32_t k = 0; k < lists.length[s]; ++k) visit(s, lists.neighbour(g, l, static_cast<std::size_t>(k)));
      }
  }
  [[nodiscard]] std::size_t listed() const { return real_entries; }
  [[nodiscard]] std::size_t slots() const { return lists.slots(); }  // padded columns included
  [[nodiscard]] std::size_t wide_slots() const { return lists.wide.size(); }
  [[nodiscard]] std::size_t bytes() const { return lists.bytes() + records.capacity() * sizeof(float) + runs.bytes(); }

 private:
  // Sizes the records for every local slot; returns whether the own ones need refreshing (the last integrate pass did
  // not write them).
  bool take_records(const SoaParticles& p) {
    records.resize(4 * p.local());
    const bool refresh = !records_current;
    records_current = false;  // until the next integrate pass writes them
    return refresh;
  }
  // Inside a region: the records (own ones when `refresh`, the ghost tail always), then each thread's densities.
  template <class Exec>
  void density_pass(SoaParticles& p, const SimdConstants& S, typename Exec::Partition& share, bool refresh) {
    if (refresh || p.ghosts > 0) {
      if (refresh)
        Exec::for_my_share(share, [&](std::size_t lo, std::size_t hi) {
          fill_records(p.x.data(), p.y.data(), p.vx.data(), p.vy.data(), lo, hi, records.data());
        });
      if (p.ghosts > 0)
        Exec::master([&] {
          fill_records(p.x.data(), p.y.data(), p.vx.data(), p.vy.data(), p.padded(), p.local(), records.data());
        });
      Exec::barrier();  // the neighbours' records are read across ranges
    }
    Exec::for_my_share(share, [&](std::size_t lo, std::size_t hi) {
      simd_density(lists, records.data(), p.rho.data(), lo / kSimdGroup, hi / kSimdGroup, S);
    });
  }
  // Inside a region: each thread's accelerations.
  template <class Exec>
  void force_pass(SoaParticles& p, const SimdConstants& S, typename Exec::Partition& share) {
    Exec::for_my_share(share, [&](std::size_t lo, std::size_t hi) {
      simd_forces(lists, records.data(), p.rho.data(), p.ax.data(), p.ay.data(), lo / kSimdGroup, hi / kSimdGroup, S);
    });
  }
};

}  // namespace sph
