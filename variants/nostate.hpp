// NoState's implementation (report section VI), templated on the box numbering so that the rungs after
// the report that only renumber the boxes (Morton) reuse it unchanged. See variants/nostate.cpp for the
// rung's delta.
#pragma once

#include <utility>
#include <vector>

#include "common/simulation.hpp"
#include "variants/ptrmath_build.hpp"

namespace sph {

/// Grid: GridGeometry (column-major boxes, the report's) or any type with its interface.
template <class Real, class Grid = GridGeometry>
class NoStateRung final : public Simulation<Real> {
  using P = Particle<Real>;

 public:
  explicit NoStateRung(const RungConfig& config) : params_(config.params), grid_(config.params.h) {}

  void load(const ParticleState<Real>& state) override {
    mass_ = state.mass;
    build_grid_ptrmath(grid_, state, current_, box_end_);  // the first and only grid built from a state
    stale_ = false;
  }

  void compute_forces(PhaseTimes& times) override {
    PhaseStopwatch watch(times);
    rebin_if_moved();
    watch.lap(Phase::bin);
    struct_grid_forces(grid_, current_, constants(), watch);
  }

  void integrate(bool first, double dt, PhaseTimes& times) override {
    PhaseStopwatch watch(times);
    for (P& p : current_.particles) integrate_particle(p, first, dt);
    stale_ = true;  // particles may have crossed boxes: reshuffle before the next forces
    watch.lap(Phase::integrate);
  }

  [[nodiscard]] std::optional<CheckFailure> check() const override {
    for (std::size_t k = 0; k < current_.particles.size(); ++k) {
      if (auto failure = check_struct_particle(current_.ids[k], current_.particles[k])) return failure;
    }
    return std::nullopt;
  }

  void store(ParticleState<Real>& out) const override {
    out.resize(current_.particles.size());
    out.mass = mass_;
    for (std::size_t k = 0; k < current_.particles.size(); ++k)
      store_particle(current_.particles[k], out, current_.ids[k]);
  }

  void positions(std::vector<float>& xy) const override {
    xy.resize(2 * current_.particles.size());
    for (std::size_t k = 0; k < current_.particles.size(); ++k) {
      xy[2 * current_.ids[k]] = static_cast<float>(current_.particles[k].x);
      xy[2 * current_.ids[k] + 1] = static_cast<float>(current_.particles[k].y);
    }
  }

  [[nodiscard]] std::vector<std::pair<std::uint32_t, std::uint32_t>> interacting_pairs() override {
    rebin_if_moved();
    const Real h2 = static_cast<Real>(params_.h) * static_cast<Real>(params_.h);
    return collect_pairs(grid_, ContiguousBoxes<P>(current_), h2);
  }

 private:
  // Reads the current grid, writes the other in box order, swaps.
  void rebin_if_moved() {
    if (!stale_) return;
    reshuffle(grid_, current_, next_, box_end_);
    std::swap(current_, next_);
    stale_ = false;
  }

  [[nodiscard]] KernelConstants<Real> constants() const {
    return KernelConstants<Real>(mass_, params_.h, params_.rho0, params_.k, params_.mu, params_.g);
  }

  Params params_;
  Grid grid_;
  Real mass_ = 1;
  ParticleGrid<P> current_, next_;
  std::vector<P*> box_end_;
  bool stale_ = false;
};

}  // namespace sph
