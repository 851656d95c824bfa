// NoState's implementation (report section VI), templated on the grid and on how particles are put into it,
// so that the rungs after the report that only change the boxes (their numbering, their extent, or the way
// they are built) reuse it unchanged. See variants/nostate.cpp for the rung's delta.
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

/// How NoState puts particles into its boxes: NoState's own binning, a counting sort by each particle's box
/// (after fitting a grid that follows the particles). A rung whose boxes are built another way brings its
/// own type with the same two functions.
///   load(grid, state, to, box_end): the first build, from a state vector;
///   rebin(grid, from, to, box_end): every later one, from the current storage into the other (then swapped).
struct CountingSortBinning {
  template <class Grid, class Real, class P>
  static void load(Grid& grid, const ParticleState<Real>& state, ParticleGrid<P>& to, std::vector<P*>& box_end) {
    fit_grid_to_particles(grid, state.n, [&](std::size_t i) { return std::pair{state.x[2 * i], state.x[2 * i + 1]}; });
    build_grid_ptrmath(grid, state, to, box_end);  // the first and only grid built from a state
  }
  template <class Grid, class P>
  static void rebin(Grid& grid, const ParticleGrid<P>& from, ParticleGrid<P>& to, std::vector<P*>& box_end) {
    const P* particles = from.particles.data();
    fit_grid_to_particles(grid, from.particles.size(), [&](std::size_t k) {
      return std::pair{particles[k].x, particles[k].y};
    });
    reshuffle(grid, from, to, box_end);
  }
};

/// A grid or partition for a run: from the run's parameters where it takes them, else from the box side
/// (h, or h x --box-scale).
template <class Grid>
Grid make_partition(const Params& params) {
  if constexpr (std::is_constructible_v<Grid, const Params&>)
    return Grid(params);
  else
    return Grid(params.grid_box_side());
}

/// NoState's storage and everything about it that does not depend on when the particles are re-binned:
/// two grids (the current one and the reshuffle target), the first build from a state, the leapfrog in
/// place, the state check, the copies out. NoStateRung re-bins before every force pass; Evict
/// (variants/evict.hpp) only every K steps. Binning: CountingSortBinning or a type with its two functions.
template <class Real, class Grid, class Binning = CountingSortBinning>
class NoStateStorage : public Simulation<Real> {
 protected:
  using P = Particle<Real>;

  NoStateStorage(const RungConfig& config, Grid grid) : params_(config.params), grid_(std::move(grid)) {}

 public:
  void load(const ParticleState<Real>& state) override {
    mass_ = state.mass;
    Binning::load(grid_, state, current_, box_end_);
    stale_ = false;
  }

  // The particles in memory order, the order the next re-binning keeps within each box (a stable sort of it).
  void save(SnapshotWriter& out) const override {
    out.put(mass_);
    save_grid(out, current_);
    out.put(stale_);
  }
  void resume(SnapshotReader& in) override {
    in.get(mass_);
    resume_grid(in, current_);
    in.get(stale_);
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
    Binning::rebin(grid_, current_, next_, box_end_);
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

/// Grid: GridGeometry (column-major boxes, the report's) or any type with its interface; Binning: how particles
/// are put into it (CountingSortBinning, NoState's).
template <class Real, class Grid = GridGeometry, class Binning = CountingSortBinning>
class NoStateRung final : public NoStateStorage<Real, Grid, Binning> {
  using Base = NoStateStorage<Real, Grid, Binning>;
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

  /// The candidate pairs the traversal tests over the current particles (the benchmark's work counter).
  [[nodiscard]] Counters counters() override {
    rebin_if_moved();
    return {{"candidate_pairs", count_candidate_pairs(this->grid_, ContiguousBoxes<P>(this->current_))}};
  }

 private:
  void rebin_if_moved() {
    if (this->stale_) this->rebin();
  }
};

}  // namespace sph
