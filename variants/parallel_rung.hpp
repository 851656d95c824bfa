// The parallel ladder (report VII-VIII) as one templated NoState with two policies, since its rungs
// differ only in how particles are laid out (padding) and how grid columns are handed to threads.
// Each rung's own file picks its policies and says why; this header is what they share.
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
#include <memory>
#include <new>
#include <utility>
#include <vector>

#include "common/simulation.hpp"
#include "variants/grids/particle.hpp"
#include "variants/ptrmath_build.hpp"

namespace sph {

/// PadPart's particle_t padded to a whole 64-byte cache line (and aligned to one).
inline constexpr std::size_t kCacheLine = 64;
template <class Real>
struct alignas(kCacheLine) PaddedParticle : Particle<Real> {};
static_assert(sizeof(PaddedParticle<float>) == kCacheLine, "PadPart: one particle per cache line");

// ---- layouts --------------------------------------------------------------------------------------------

/// NoState's two box-sorted arrays of particles P (Particle: Static; PaddedParticle: PadPart and later).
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
  /// Column c's work in the half-shell traversal (WorkBal): its candidate pair tests, n (n - 1) / 2 within each
  /// box and n times the particles of the box's higher neighbours, plus one per particle for its own terms.
  [[nodiscard]] std::size_t column_work(const GridGeometry& grid, int c) const {
    const std::uint32_t* start = current_.box_start.data();
    auto count = [&](std::size_t b) { return static_cast<std::size_t>(start[b + 1] - start[b]); };
    std::size_t work = 0;
    for (int r = 0; r < grid.rows(); ++r) {
      const std::size_t n = count(grid.box_index(c, r));
      if (n == 0) continue;
      std::size_t others = 0;
      for_each_higher_neighbour(grid, c, r, [&](std::size_t q) { others += count(q); });
      work += n + n * (n - 1) / 2 + n * others;
    }
    return work;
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

/// PadBox: 36-byte particles, contiguous within a box, every box starting on a cache-line boundary,
/// found through a table of box head pointers (report VII-C). Original indices sit in a separate
/// unpadded array with its own per-box offsets.
template <class P>
class PaddedBoxLayout {
 public:
  using Particle = P;

  struct Storage {
    struct Free {
      void operator()(std::byte* b) const { ::operator delete[](b, std::align_val_t{kCacheLine}); }
    };
    std::unique_ptr<std::byte[], Free> bytes;
    std::size_t capacity = 0;             // bytes
    std::vector<P*> head;                 // boxes: first particle of each box
    std::vector<std::uint32_t> count;     // boxes
    std::vector<std::uint32_t> id_start;  // boxes + 1: offsets into ids
    std::vector<std::uint32_t> ids;       // n
  };

  /// The Boxes view of box_pairs.hpp.
  struct View {
    P* const* head;
    const std::uint32_t* counts;
    const std::uint32_t* id_start;
    const std::uint32_t* ids;
    [[nodiscard]] std::size_t count(std::size_t b) const { return counts[b]; }
    [[nodiscard]] P& item(std::size_t b, std::size_t k) const { return head[b][k]; }
    [[nodiscard]] std::uint32_t id(std::size_t b, std::size_t k) const { return ids[id_start[b] + k]; }
  };

  template <class Real>
  void build(const GridGeometry& grid, const ParticleState<Real>& state) {
    fill_boxes(
        grid, current_, state.n, [&](std::size_t i) { return grid.box_of(state.x[2 * i], state.x[2 * i + 1]); },
        [&](P& p, std::uint32_t& id, std::size_t i) {
          load_particle(p, state, i);
          id = static_cast<std::uint32_t>(i);
        });
  }

  void reshuffle(const GridGeometry& grid) {
    const std::size_t n = current_.ids.size();
    order_.resize(n);  // current particles in storage order (kept across steps: no allocation per step)
    order_id_.resize(n);
    std::size_t k = 0;
    for_each([&](std::uint32_t id, const P& p) { order_[k] = &p, order_id_[k] = id, ++k; });
    fill_boxes(
        grid, next_, n, [&](std::size_t i) { return grid.box_of(order_[i]->x, order_[i]->y); },
        [&](P& p, std::uint32_t& id, std::size_t i) {
          p = *order_[i];
          id = order_id_[i];
        });
    std::swap(current_, next_);
  }

  [[nodiscard]] View view() const {
    return {current_.head.data(), current_.count.data(), current_.id_start.data(), current_.ids.data()};
  }
  [[nodiscard]] std::size_t size() const { return current_.ids.size(); }

  template <class F>
  void for_each_in_column(const GridGeometry& grid, int c, F&& f) {
    for (int r = 0; r < grid.rows(); ++r) {
      const std::size_t b = grid.box_index(c, r);
      for (std::uint32_t k = 0; k < current_.count[b]; ++k) f(current_.head[b][k]);
    }
  }
  [[nodiscard]] std::size_t column_count(const GridGeometry& grid, int c) const {
    return current_.id_start[grid.box_index(c, 0) + grid.rows()] - current_.id_start[grid.box_index(c, 0)];
  }
  template <class F>
  void for_each(F&& f) const {
    for (std::size_t b = 0; b < current_.count.size(); ++b)
      for (std::uint32_t k = 0; k < current_.count[b]; ++k)
        f(current_.ids[current_.id_start[b] + k], current_.head[b][k]);
  }
  /// The state check: the first failure in storage order, on one thread.
  std::optional<CheckFailure> first_failure(const CheckLimits& limits) const {
    std::optional<CheckFailure> failure;
    for_each([&](std::uint32_t id, const P& p) {
      if (!failure) failure = check_struct_particle(id, p, limits);
    });
    return failure;
  }

 private:
  /// Lays out storage s for the n source particles, then puts source particle i in the next slot of its
  /// box, in source order: put(particle slot, id slot, i).
  template <class BoxOf, class Put>
  void fill_boxes(const GridGeometry& grid, Storage& s, std::size_t n, BoxOf&& box_of, Put&& put) {
    lay_out(grid, s, n, box_of);
    fill_.assign(grid.boxes(), 0);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t b = box_of(i);
      const std::uint32_t slot = fill_[b]++;
      put(s.head[b][slot], s.ids[s.id_start[b] + slot], i);
    }
  }

  /// Counts particles per box, then places every box at the next cache-line boundary.
  template <class BoxOf>
  static void lay_out(const GridGeometry& grid, Storage& s, std::size_t n, BoxOf&& box_of) {
    const std::size_t boxes = grid.boxes();
    s.count.assign(boxes, 0);
    for (std::size_t i = 0; i < n; ++i) ++s.count[box_of(i)];
    s.id_start.assign(boxes + 1, 0);
    std::size_t bytes = 0;
    std::vector<std::size_t> offset(boxes);
    for (std::size_t b = 0; b < boxes; ++b) {
      s.id_start[b + 1] = s.id_start[b] + s.count[b];
      offset[b] = bytes;
      bytes += (s.count[b] * sizeof(P) + kCacheLine - 1) / kCacheLine * kCacheLine;
    }
    if (bytes > s.capacity || !s.bytes) {
      s.capacity = std::max(bytes, 2 * s.capacity) + kCacheLine;
      s.bytes.reset(static_cast<std::byte*>(::operator new[](s.capacity, std::align_val_t{kCacheLine})));
    }
    s.head.resize(boxes);
    for (std::size_t b = 0; b < boxes; ++b) s.head[b] = reinterpret_cast<P*>(s.bytes.get() + offset[b]);
    s.ids.resize(n);
  }

  Storage current_, next_;
  std::vector<std::uint32_t> fill_;
  std::vector<const P*> order_;
  std::vector<std::uint32_t> order_id_;
};

// ---- the rung ---------------------------------------------------------------------------------------

/// A Schedule that plans from each column's work (Layout::column_work) instead of its particle count says so.
template <class Schedule>
inline constexpr bool weighs_columns_by_work = requires {
  Schedule::kWeighsColumnsByWork;
};

/// A Schedule hands columns to the threads of a parallel region:
///   void plan(const std::vector<std::size_t>& column_counts, int threads)   once per step (LoadBal)
///   for_parity(parity, columns, f): f(c) for every column c of that parity; ends with a barrier
///   for_all(columns, f): f(c) for every column; ends with a barrier
/// and says whether it needs per-column particle counts (kNeedsColumnCounts), or their work instead
/// (kWeighsColumnsByWork: WorkBal).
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

  /// The columns each thread got in the last step's plan (LoadBal's job list), for tests.
  [[nodiscard]] const Schedule& schedule() const { return schedule_; }

 private:
  void rebin_if_moved() {
    if (!stale_) return;
    layout_.reshuffle(grid_);
    stale_ = false;
  }

  void plan() {
    if constexpr (Schedule::kNeedsColumnCounts) {
      column_counts_.resize(static_cast<std::size_t>(grid_.columns()));
      for (int c = 0; c < grid_.columns(); ++c)
        column_counts_[c] =
            weighs_columns_by_work<Schedule> ? layout_.column_work(grid_, c) : layout_.column_count(grid_, c);
      schedule_.plan(column_counts_, omp_get_max_threads());
    }
  }

  [[nodiscard]] KernelConstants<Real> constants() const { return KernelConstants<Real>(mass_, params_); }

  Params params_;
  GridGeometry grid_;
  Real mass_ = 1;
  Layout layout_;
  Schedule schedule_;
  std::vector<std::size_t> column_counts_;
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
