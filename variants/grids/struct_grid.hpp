// The grid of the rungs from Struct on (report V-A onward): one array of n particles (particle_t or a
// padded variant), sorted by box, with per-box offsets; box b holds particles[box_start[b] ..
// box_start[b+1]). Each slot also carries the particle's original index, so that frames and copies back
// to the state vector put it where it belongs.
#pragma once

#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "common/grid.hpp"
#include "common/snapshot.hpp"
#include "common/timer.hpp"
#include "variants/grids/box_pairs.hpp"
#include "variants/grids/particle.hpp"

namespace sph {

template <class P>
struct ParticleGrid {
  std::vector<P> particles;              // n, grouped by box in box order
  std::vector<std::uint32_t> ids;        // n: original index of each slot
  std::vector<std::uint32_t> box_start;  // boxes + 1 offsets

  void resize(std::size_t n, std::size_t boxes) {
    particles.resize(n);
    ids.resize(n);
    box_start.assign(boxes + 1, 0);
  }
};

/// A grid as it is, for a checkpoint (common/snapshot.hpp): its memory order is what the rung's next sums follow.
template <class P>
void save_grid(SnapshotWriter& out, const ParticleGrid<P>& g) {
  out.put(g.particles);
  out.put(g.ids);
  out.put(g.box_start);
}
template <class P>
void resume_grid(SnapshotReader& in, ParticleGrid<P>& g) {
  in.get(g.particles);
  get_sized(in, g.ids, g.particles.size(), "the grid's ids");
  in.get(g.box_start);
}

/// The Boxes view of box_pairs.hpp over a ParticleGrid.
template <class P>
struct ContiguousBoxes {
  P* particles;
  const std::uint32_t* box_start;
  const std::uint32_t* ids;

  explicit ContiguousBoxes(ParticleGrid<P>& g)
      : particles(g.particles.data()), box_start(g.box_start.data()), ids(g.ids.data()) {}

  [[nodiscard]] std::size_t count(std::size_t b) const { return box_start[b + 1] - box_start[b]; }
  [[nodiscard]] P& item(std::size_t b, std::size_t k) const { return particles[box_start[b] + k]; }
  [[nodiscard]] std::uint32_t id(std::size_t b, std::size_t k) const { return ids[box_start[b] + k]; }
};

/// The counting pass of the per-step counting sort: box_start[b] = first slot of box b for the n
/// particles whose positions position(i) returns (an {x, y} pair).
template <class Grid, class Position>
inline void count_box_starts(const Grid& grid, std::size_t n, Position&& position,
                             std::vector<std::uint32_t>& box_start) {
  box_start.assign(grid.boxes() + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto [x, y] = position(i);
    ++box_start[grid.box_of(x, y) + 1];
  }
  for (std::size_t b = 0; b < grid.boxes(); ++b) box_start[b + 1] += box_start[b];
}

/// NoState's reshuffle: reads grid `from`, writes grid `to` in box order (a counting sort: counting pass,
/// offsets, then a scatter through each box's incremented end pointer, every particle moved whole with
/// its original index). No in-place sort is needed; the caller swaps the two.
template <class Grid, class P>
inline void reshuffle(const Grid& grid, const ParticleGrid<P>& from, ParticleGrid<P>& to, std::vector<P*>& box_end) {
  const std::size_t n = from.particles.size();
  to.resize(n, grid.boxes());
  count_box_starts(
      grid, n,
      [&](std::size_t k) {
        return std::pair{from.particles[k].x, from.particles[k].y};
      },
      to.box_start);
  P* const base = to.particles.data();
  box_end.resize(grid.boxes());
  for (std::size_t b = 0; b < grid.boxes(); ++b) box_end[b] = base + to.box_start[b];
  const std::uint32_t* id = from.ids.data();
  for (const P *p = from.particles.data(), *end = p + n; p != end; ++p, ++id) {
    P* dst = box_end[grid.box_of(p->x, p->y)]++;
    *dst = *p;
    to.ids[dst - base] = *id;
  }
}

/// The state check over a grid's particles in storage order, naming them by their original index.
template <class P>
inline std::optional<CheckFailure> check_grid(const ParticleGrid<P>& g, const CheckLimits& limits) {
  for (std::size_t k = 0; k < g.particles.size(); ++k)
    if (auto failure = check_struct_particle(g.ids[k], g.particles[k], limits)) return failure;
  return std::nullopt;
}

/// The grid's particles back in original order.
template <class P, class Real>
inline void store_grid(const ParticleGrid<P>& g, Real mass, ParticleState<Real>& out) {
  out.resize(g.particles.size());
  out.mass = mass;
  for (std::size_t k = 0; k < g.particles.size(); ++k) store_particle(g.particles[k], out, g.ids[k]);
}

/// The grid's positions as a float32 frame in original order.
template <class P>
inline void grid_positions(const ParticleGrid<P>& g, std::vector<float>& xy) {
  xy.resize(2 * g.particles.size());
  for (std::size_t k = 0; k < g.particles.size(); ++k) {
    xy[2 * g.ids[k]] = static_cast<float>(g.particles[k].x);
    xy[2 * g.ids[k] + 1] = static_cast<float>(g.particles[k].y);
  }
}

/// Density then acceleration over the grid's particles, the half-shell over the boxes of `view` (a Boxes
/// view of g: ContiguousBoxes, or one that shows only part of each box); more_density() runs after the
/// density half-shell and more_force(terms) after the force half-shell, for pairs the view does not show
/// (Evict's eviction list), inside the same timed phases.
template <class Grid, class P, class Boxes, class Real, class MoreDensity, class MoreForce>
inline void grid_forces_with(const Grid& grid, ParticleGrid<P>& g, Boxes& view, const KernelConstants<Real>& K,
                             PhaseStopwatch& watch, MoreDensity&& more_density, MoreForce&& more_force) {
  for (P& p : g.particles) p.rho = 0;
  density_all(grid, view, K);
  more_density();
  watch.lap(Phase::density);
  for (P& p : g.particles) {
    p.ax = 0;
    p.ay = -K.gravity;
  }
  force_all(grid, view, K);
  with_pair_terms(K.viscous, more_force);
  watch.lap(Phase::force);
}

/// Density then acceleration over the grid's particles.
template <class Grid, class P, class Real>
inline void struct_grid_forces(const Grid& grid, ParticleGrid<P>& g, const KernelConstants<Real>& K,
                               PhaseStopwatch& watch) {
  ContiguousBoxes<P> view(g);
  grid_forces_with(
      grid, g, view, K, watch, [] {}, [](auto) {});
}

}  // namespace sph
