// The parallel ladder (report VII-VIII) as one templated NoState with two policies, since its rungs
// differ only in how particles are laid out (padding) and how grid columns are handed to threads.
// Each rung's own file holds its policy and says why (a policy a later rung builds on sits in a header named
// after the rung that introduced it: variants/padpart.hpp, variants/loadbal.hpp); this header is what they all
// share: the rung, and Static's layout and schedule, which the others start from.
//
// Race freedom, by construction, for every policy pair: the half-shell traversal of column c writes only
// to columns c and c+1 (variants/grids/box_pairs.hpp). Density and acceleration therefore run in two phases,
// every even column, a barrier, then every odd column (report VII-A): within a phase no two columns that
// run concurrently touch the same column, whatever thread gets which column. Zeroing, gravity and
// leapfrog touch only a column's own particles. Rebinning and the state check run on one thread (the
// report's rungs), or in parallel in a layout that says so (ParBin, after the report).
//
// A side effect worth knowing: each particle receives its pair terms in an order fixed by the phases and
// by the within-column order, not by which thread ran which column. Every parallel rung therefore gives
// the same bits at every thread count (and all of them the same bits as each other); the tests assert it.
// They differ from NoState's bits, whose serial sweep adds a column's terms before its left neighbour's
// when the column is even.
#pragma once

#include <omp.h>

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "common/simulation.hpp"
#include "variants/grids/particle.hpp"
#include "variants/ptrmath_build.hpp"

namespace sph {

/// The cache line the layouts pad to against false sharing (PadPart's particles, PadBox's boxes).
inline constexpr std::size_t kCacheLine = 64;

// ---- layouts --------------------------------------------------------------------------------------------

/// NoState's two box-sorted arrays of particles P (Particle: Static; PadPart's PaddedParticle, variants/padpart.hpp).
template <class P>
class ContiguousLayout {
 public:
  using Particle = P;

  template <class Real>
  void build(const GridGeometry& grid, const ParticleState<Real>& state) {
    build_grid_ptrmath(grid, state, current_, box_end_);
  }
  void reshuffle(const GridGeometry& grid) {
    sph::reshuffle(grid, current_, next_, box_end_);
    std::swap(current_, next_);
  }
  /// Bins particles given in storage order as reshuffle() would have (a restart: ParallelNoState::resume).
  void rebin_in_order(const GridGeometry& grid, std::vector<P>& particles, std::vector<std::uint32_t>& ids) {
    next_.particles.swap(particles);
    next_.ids.swap(ids);
    sph::reshuffle(grid, next_, current_, box_end_);
  }
  [[nodiscard]] ContiguousBoxes<P> view() { return ContiguousBoxes<P>(current_); }
  [[nodiscard]] std::size_t size() const { return current_.particles.size(); }

  /// Particles of column c: its boxes are consecutive in column-major order, so one contiguous range.
  template <class F>
  void for_each_in_column(const GridGeometry& grid, int c, F&& f) {
    P* p = current_.particles.data();
    const std::uint32_t* start = current_.box_start.data();
    for (std::uint32_t k = start[grid.box_index(c, 0)], end = start[grid.box_index(c, 0) + grid.rows()]; k < end; ++k)
      f(p[k]);
  }
  [[nodiscard]] std::size_t column_count(const GridGeometry& grid, int c) const {
    const std::uint32_t* start = current_.box_start.data();
    return start[grid.box_index(c, 0) + grid.rows()] - start[grid.box_index(c, 0)];
  }
  /// f(original index, particle), in storage order.
  template <class F>
  void for_each(F&& f) const {
    for (std::size_t k = 0; k < current_.particles.size(); ++k) f(current_.ids[k], current_.particles[k]);
  }
  /// The state check: the first failure in storage order, on one thread.
  std::optional<CheckFailure> first_failure(const CheckLimits& limits) const {
    for (std::size_t k = 0; k < current_.particles.size(); ++k)
      if (auto failure = check_struct_particle(current_.ids[k], current_.particles[k], limits)) return failure;
    return std::nullopt;
  }

 protected:
  ParticleGrid<P> current_, next_;
  std::vector<P*> box_end_;
};

// ---- the rung ---------------------------------------------------------------------------------------

/// A Schedule hands columns to the threads of a parallel region:
///   for_parity(parity, columns, f): f(c) for every column c of that parity; ends with a barrier
///   for_all(columns, f): f(c) for every column; ends with a barrier
/// and says whether it plans each step from a weight per column (kNeedsColumnCounts); one that does has
///   static std::size_t column_weight(layout, grid, c)   column c's weight (LoadBal: its particle count)
///   void plan(const std::vector<std::size_t>& weights, int threads)   once per step, after the rebin
template <class Real, class Layout, class Schedule>
class ParallelNoState final : public Simulation<Real> {
  using P = typename Layout::Particle;

 public:
  explicit ParallelNoState(const RungConfig& config) : params_(config.params), grid_(config.params.grid_box_side()) {}

  void load(const ParticleState<Real>& state) override {
    mass_ = state.mass;
    layout_.build(grid_, state);
    stale_ = false;
  }

  // The particles in storage order: the order the next re-binning keeps within each box. Resuming bins them in that
  // order, which is the re-binning the uninterrupted run does first in its next step.
  void save(SnapshotWriter& out) const override {
    std::vector<P> particles;
    std::vector<std::uint32_t> ids;
    particles.reserve(layout_.size());
    ids.reserve(layout_.size());
    layout_.for_each([&](std::uint32_t id, const P& p) { particles.push_back(p), ids.push_back(id); });
    out.put(mass_);
    out.put(particles);
    out.put(ids);
    out.put(stale_);
  }
  void resume(SnapshotReader& in) override {
    std::vector<P> particles;
    std::vector<std::uint32_t> ids;
    in.get(mass_);
    in.get(particles);
    get_sized(in, ids, particles.size(), "the particles' ids");
    in.get(stale_);
    if (!stale_) throw SnapshotError("snapshot: saved before a step (its grid is not the one the next step re-bins)");
    layout_.rebin_in_order(grid_, particles, ids);
    stale_ = false;
  }

  void compute_forces(PhaseTimes& times) override {
    PhaseStopwatch watch(times);
    rebin_if_moved();
    plan();
    watch.lap(Phase::bin);
    const KernelConstants<Real> constants_shared = constants();
    const int columns = grid_.columns();
    const auto boxes_shared = layout_.view();
    // Each thread takes its own copies of the constants, the grid geometry and the box view: a shared
    // variable reaches the outlined region through a pointer, and the compiler must then assume every
    // float written to a particle might change a float constant, reloading it in the innermost loop.
#pragma omp parallel
    {
      const KernelConstants<Real> K = constants_shared;
      const GridGeometry grid = grid_;
      auto boxes = boxes_shared;
      schedule_.for_all(columns, [&](int c) { layout_.for_each_in_column(grid_, c, [](P& p) { p.rho = 0; }); });
      schedule_.for_parity(0, columns, [&](int c) { density_column(grid, boxes, c, K); });
      schedule_.for_parity(1, columns, [&](int c) { density_column(grid, boxes, c, K); });
    }
    watch.lap(Phase::density);
    with_pair_terms(constants_shared.viscous, [&](auto terms) {
#pragma omp parallel
      {
        const KernelConstants<Real> K = constants_shared;
        const GridGeometry grid = grid_;
        auto boxes = boxes_shared;
        schedule_.for_all(columns, [&](int c) {
          layout_.for_each_in_column(grid_, c, [&](P& p) {
            p.ax = 0;
            p.ay = -K.gravity;
          });
        });
        schedule_.for_parity(0, columns, [&](int c) { force_column(grid, boxes, c, K, terms); });
        schedule_.for_parity(1, columns, [&](int c) { force_column(grid, boxes, c, K, terms); });
      }
    });
    watch.lap(Phase::force);
  }

  void integrate(bool first, double dt, PhaseTimes& times) override {
    PhaseStopwatch watch(times);
    const int columns = grid_.columns();
    with_walls(params_.physics().walls, [&](auto walls) {
#pragma omp parallel
      schedule_.for_all(columns, [&](int c) {
        layout_.for_each_in_column(grid_, c, [&](P& p) { integrate_particle(p, first, dt, walls); });
      });
    });
    stale_ = true;
    watch.lap(Phase::integrate);
  }

  [[nodiscard]] std::optional<CheckFailure> check() const override {
    return layout_.first_failure(params_.check_limits());
  }

  void store(ParticleState<Real>& out) const override {
    out.resize(layout_.size());
    out.mass = mass_;
    layout_.for_each([&](std::uint32_t id, const P& p) { store_particle(p, out, id); });
  }

  void positions(std::vector<float>& xy) const override {
    xy.resize(2 * layout_.size());
    layout_.for_each([&](std::uint32_t id, const P& p) {
      xy[2 * id] = static_cast<float>(p.x);
      xy[2 * id + 1] = static_cast<float>(p.y);
    });
  }

  [[nodiscard]] std::vector<std::pair<std::uint32_t, std::uint32_t>> interacting_pairs() override {
    rebin_if_moved();
    const Real h2 = static_cast<Real>(params_.h) * static_cast<Real>(params_.h);
    return collect_pairs(grid_, layout_.view(), h2);
  }

 private:
  void rebin_if_moved() {
    if (!stale_) return;
    layout_.reshuffle(grid_);
    stale_ = false;
  }

  void plan() {
    if constexpr (Schedule::kNeedsColumnCounts) {
      column_weights_.resize(static_cast<std::size_t>(grid_.columns()));
      for (int c = 0; c < grid_.columns(); ++c) column_weights_[c] = Schedule::column_weight(layout_, grid_, c);
      schedule_.plan(column_weights_, omp_get_max_threads());
    }
  }

  [[nodiscard]] KernelConstants<Real> constants() const { return KernelConstants<Real>(mass_, params_); }

  Params params_;
  GridGeometry grid_;
  Real mass_ = 1;
  Layout layout_;
  Schedule schedule_;
  std::vector<std::size_t> column_weights_;
  bool stale_ = false;
};

// ---- the OpenMP pragma schedules (report VIII-A) ---------------------------------------------------------

/// Static (Fig. 8a): alternating columns to threads, schedule(static, 1), even columns then odd.
struct StripedColumns {
  static constexpr bool kNeedsColumnCounts = false;
  template <class F>
  void for_parity(int parity, int columns, F&& f) const {
#pragma omp for schedule(static, 1)
    for (int c = parity; c < columns; c += 2) f(c);
  }
  template <class F>
  void for_all(int columns, F&& f) const {
#pragma omp for schedule(static, 1)
    for (int c = 0; c < columns; ++c) f(c);
  }
};

}  // namespace sph
