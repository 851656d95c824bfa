// NoState's implementation (report section VI), templated on the grid so that the rungs after the
// report that only change the boxes (Morton renumbers them, BBox fits them to the particles, KdTree
// replaces them by the leaves of a tree built from the particles) reuse it unchanged. See
// variants/nostate.cpp for the rung's delta.
#pragma once

#include <type_traits>
#include <utility>
#include <vector>

#include "common/simulation.hpp"
#include "variants/ptrmath_build.hpp"

namespace sph {

/// A grid that follows the particles has fit(n, position): it is refitted before every binning.
/// Fixed grids (GridGeometry, Morton's) have no fit and are left alone.
template <class Grid, class Position>
inline void fit_grid_to_particles(Grid& grid, std::size_t n, Position&& position) {
  if constexpr (requires { grid.fit(n, position); }) grid.fit(n, position);
}

/// A partition built from the particles themselves (KdTree, variants/kdtree.hpp) rather than a grid that bins
/// each particle by its position: build(n, position) decides where every particle goes, order()[k] is the
/// particle stored in slot k and leaf_start() the boxes' (its leaves') slot offsets.
template <class Grid>
concept BuiltPartition = requires(const Grid& g) {
  g.order();
  g.leaf_start();
};

/// A grid or partition for a run: from the run's parameters where it takes them (KdTree's leaf size),
/// else from the box side (h, or h x --box-scale).
template <class Grid>
Grid make_partition(const Params& params) {
  if constexpr (std::is_constructible_v<Grid, const Params&>)
    return Grid(params);
  else
    return Grid(params.grid_box_side());
}

/// Stores the particles in a built partition's order: slot k of `to` gets particle order[k] of the source,
/// through fetch(k, source_index, destination particle) (a state vector's or another grid's).
template <class Grid, class P, class Fetch>
void store_in_partition_order(const Grid& partition, ParticleGrid<P>& to, Fetch&& fetch) {
  const auto& order = partition.order();
  to.particles.resize(order.size());
  to.ids.resize(order.size());
  to.box_start = partition.leaf_start();
  for (std::size_t k = 0; k < order.size(); ++k) to.ids[k] = fetch(order[k], to.particles[k]);
}

/// NoState's storage and everything about it that does not depend on when the particles are re-binned:
/// two grids (the current one and the reshuffle target), the first build from a state, the leapfrog in
/// place, the state check, the copies out. NoStateRung re-bins before every force pass; Evict
/// (variants/evict.hpp) only every K steps.
template <class Real, class Grid>
class NoStateStorage : public Simulation<Real> {
 protected:
  using P = Particle<Real>;

  NoStateStorage(const RungConfig& config, Grid grid) : params_(config.params), grid_(std::move(grid)) {}

 public:
  void load(const ParticleState<Real>& state) override {
    mass_ = state.mass;
    auto position = [&](std::size_t i) { return std::pair{state.x[2 * i], state.x[2 * i + 1]}; };
    if constexpr (BuiltPartition<Grid>) {
      grid_.build(state.n, position);
      store_in_partition_order(grid_, current_, [&](std::uint32_t i, P& p) {
        load_particle(p, state, i);
        return i;
      });
    } else {
      fit_grid_to_particles(grid_, state.n, position);
      build_grid_ptrmath(grid_, state, current_, box_end_);  // the first and only grid built from a state
    }
    stale_ = false;
  }

  void integrate(bool first, double dt, PhaseTimes& times) override {
    PhaseStopwatch watch(times);
    with_walls(params_.physics().walls, [&](auto walls) {
      for (P& p : current_.particles) integrate_particle(p, first, dt, walls);
    });
    stale_ = true;  // particles may have crossed boxes: reshuffle before the next forces
    watch.lap(Phase::integrate);
  }

  [[nodiscard]] std::optional<CheckFailure> check() const override {
    return check_grid(current_, params_.check_limits());  // limits once, not per particle
  }

  void store(ParticleState<Real>& out) const override { store_grid(current_, mass_, out); }

  void positions(std::vector<float>& xy) const override { grid_positions(current_, xy); }

 protected:
  // Reads the current grid, writes the other in box order, swaps.
  void rebin() {
    const P* particles = current_.particles.data();
    auto position = [&](std::size_t k) { return std::pair{particles[k].x, particles[k].y}; };
    if constexpr (BuiltPartition<Grid>) {
      grid_.build(current_.particles.size(), position);  // the whole tree again, every step
      store_in_partition_order(grid_, next_, [&](std::uint32_t k, P& p) {
        p = particles[k];
        return current_.ids[k];
      });
    } else {
      fit_grid_to_particles(grid_, current_.particles.size(), position);
      reshuffle(grid_, current_, next_, box_end_);
    }
    std::swap(current_, next_);
    stale_ = false;
  }

  [[nodiscard]] KernelConstants<Real> constants() const { return KernelConstants<Real>(mass_, params_); }

  Params params_;
  Grid grid_;
  Real mass_ = 1;
  ParticleGrid<P> current_, next_;
  std::vector<P*> box_end_;
  bool stale_ = false;  // the particles have moved since the last binning
};

/// Grid: GridGeometry (column-major boxes, the report's) or any type with its interface.
template <class Real, class Grid = GridGeometry>
class NoStateRung final : public NoStateStorage<Real, Grid> {
  using Base = NoStateStorage<Real, Grid>;
  using typename Base::P;

 public:
  explicit NoStateRung(const RungConfig& config) : Base(config, make_partition<Grid>(config.params)) {}

  void compute_forces(PhaseTimes& times) override {
    PhaseStopwatch watch(times);
    rebin_if_moved();
    watch.lap(Phase::bin);
    struct_grid_forces(this->grid_, this->current_, this->constants(), watch);
  }

  [[nodiscard]] std::vector<std::pair<std::uint32_t, std::uint32_t>> interacting_pairs() override {
    rebin_if_moved();
    const Real h2 = static_cast<Real>(this->params_.h) * static_cast<Real>(this->params_.h);
    return collect_pairs(this->grid_, ContiguousBoxes<P>(this->current_), h2);
  }

  [[nodiscard]] double candidate_pairs() override {
    rebin_if_moved();
    return count_candidate_pairs(this->grid_, ContiguousBoxes<P>(this->current_));
  }

 private:
  void rebin_if_moved() {
    if (this->stale_) this->rebin();
  }
};

}  // namespace sph
