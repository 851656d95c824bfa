// The structure-of-arrays neighbour-list family (after the report): SoA, Gather, SIMD, SimdPar, IdOrder and Rows
// share this implementation and differ only in their Traversal (how lists are stored and walked), in whether the
// passes run on threads, and in the order of the boxes (Rows). Each rung's file states its delta; this header is
// the machinery.
//
// Storage: float arrays x, y, vx, vy, vxh, vyh, ax, ay, rho (each particle's fields in nine streams, not one
// 36-byte record), the original index of every slot, and the positions at the last list build. Arrays are
// padded to a multiple of kSimdGroup with inert particles far outside the box (never listed) so that vector
// loads of a last, partial group stay inside them.
//
// Rebuild (when the skin rule fires, common/verlet_skin.hpp): the particles are sorted by box along a
// Z-order curve (boxes of side R = h (1 + skin), BoxRanks below; Rows: row by row), a stable counting sort, so
// that a particle's neighbours sit near it in memory; then the Traversal builds its lists by scanning the 3 x 3
// boxes around each particle. Both passes are deterministic functions of the previous order, so the
// lists, and with them every sum, are the same at any thread count.
//
// Step: density, force (Traversal), then one pass that integrates (the shared leapfrog and walls),
// measures the displacement since the build, and runs the state check's fast filter; a particle the
// filter flags is checked exactly by common/check.hpp's check_particle, so the outcome is that of the
// shared check. The check phase therefore costs nothing of its own: its time is inside integrate.
//
// Threads (Threaded = true): the step's passes (density, force, integrate-and-check) give each thread one
// contiguous range of particles, resized before each force pass in proportion to the rate each thread measured
// (AdaptivePartition below), so a core that runs slower (this VM's cores differ, and which is slower changes:
// results/limit_cores.json) gets less instead of holding the other at the barrier. The rebuild's passes (sort,
// permutation) give each thread the chunks that start in its range of the same partition (for_chunks), so that
// each core rebuilds what it last wrote, and the slower core less (before b39e716: equal static blocks, which held
// the rebuild, a third of the step, to the slower core). The list build has a partition of its own, measured by
// its candidate pass: its cost per particle is not the force pass's, and on the force pass's ranges one thread
// waited about 15% of the build for the other (a development run at 67,600). A pass writes only its own
// particles, so there are no races and no colouring; ranges and chunk boundaries do not change any result.
#pragma once

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "common/curve.hpp"
#include "common/grid.hpp"
#include "common/integrate.hpp"
#include "common/kernels.hpp"
#include "common/simd_kernels.hpp"
#include "common/simulation.hpp"

namespace sph {

/// How the family numbers its boxes, and so sorts its particles: along a Z-order curve (SoA .. SimdPar), or
/// row by row (Rows: a particle's neighbours then lie in three runs of memory one box row apart, a window of
/// three box rows that stays in one core's cache however many rows there are).
enum class BoxOrder { z_order, rows };

/// Boxes of side >= R numbered densely, 0 .. columns * rows - 1, in the given order: along the Z-order curve from
/// a table computed once per grid (no power-of-two padding, unlike the Morton rung's index space), or row by row
/// as arithmetic, row * columns + column, with no table: the rebuild looks a rank up for every particle and for
/// every box's 3 x 3 neighbours, and a table indexed column by column, read along rows, is a cache miss per
/// lookup once the passes have evicted it (a development run: the sort's rank pass took 4.4 ns per particle).
class BoxRanks {
 public:
  explicit BoxRanks(float radius, BoxOrder order = BoxOrder::z_order)
      : grid_(radius),
        order_(order),
        rank_(order == BoxOrder::rows ? std::vector<std::uint32_t>{}
                                      : rank_along_curve(grid_.columns(), grid_.rows(), morton_cell)) {}
  [[nodiscard]] int columns() const { return grid_.columns(); }
  [[nodiscard]] std::size_t boxes() const {
    return static_cast<std::size_t>(grid_.columns()) * static_cast<std::size_t>(grid_.rows());
  }
  [[nodiscard]] int column_of(float x) const { return grid_.column_of(x); }
  [[nodiscard]] std::uint32_t rank(int column, int row) const {
    if (order_ == BoxOrder::rows)
      return static_cast<std::uint32_t>(row) * static_cast<std::uint32_t>(grid_.columns()) +
             static_cast<std::uint32_t>(column);
    return rank_[static_cast<std::size_t>(column) * grid_.columns() + static_cast<std::size_t>(row)];
  }
  [[nodiscard]] std::size_t bytes() const { return rank_.size() * sizeof(std::uint32_t); }

 private:
  GridGeometry grid_;  // sizes, clamping and the rounding budget (common/grid.hpp)
  BoxOrder order_;
  std::vector<std::uint32_t> rank_;  // Z-order: column * rows + row -> rank along the curve (rows: empty)
};

/// The particles as nine float streams (plus ids and build positions), padded to whole groups.
struct SoaParticles {
  std::size_t n = 0;
  std::vector<float> x, y, vx, vy, vxh, vyh, ax, ay, rho;
  std::vector<std::uint32_t> ids;
  std::vector<float> x0, y0;  // positions at the last list build

  [[nodiscard]] std::size_t padded() const { return x.size(); }
  /// The streams one step hands the next (positions, velocities, half-step velocities), for passes that treat
  /// them alike (the sort's permutation).
  [[nodiscard]] std::array<std::vector<float>*, 6> carried() { return {&x, &y, &vx, &vy, &vxh, &vyh}; }
  /// The force pass's outputs: every force pass rewrites them (all n) before anything reads them.
  [[nodiscard]] std::array<std::vector<float>*, 3> force_outputs() { return {&rho, &ax, &ay}; }
  void resize(std::size_t count, float rho0) {
    n = count;
    const std::size_t pad = (count + kSimdGroup - 1) / kSimdGroup * kSimdGroup;
    for (std::vector<float>* f : {&x, &y}) f->assign(pad, 4.0f);  // inert: far outside, never listed
    for (std::vector<float>* f : {&vx, &vy, &vxh, &vyh, &ax, &ay}) f->assign(pad, 0.0f);
    rho.assign(pad, rho0);
    ids.resize(count);
    x0.resize(count);
    y0.resize(count);
  }
};

/// Each thread's share of the step's passes: one contiguous range of particles (whole groups) per thread,
/// the same range in every pass, so that a thread mostly reads what it wrote itself in the pass before (the
/// two cores of this VM do not share a cache: data written by the other core arrives at memory latency;
/// in development runs, not kept, handing chunks out dynamically made the density pass no faster on 2
/// threads than on 1). The
/// ranges follow what each core delivers: every thread times its own work, and before each force pass the
/// ranges are resized in proportion to the measured rates (smoothed), so a core slowed from outside the VM
/// (which one changes: results/limit_cores.json) gets less, instead of holding the other at the barrier.
class AdaptivePartition {
 public:
  /// Sizes the partition for `particles` (a multiple of kSimdGroup) and `threads`; an equal split when
  /// either changed, else the ranges measured so far.
  void prepare(std::size_t particles, int threads) {
    if (particles == particles_ && threads == threads_) return;
    particles_ = particles;
    threads_ = threads;
    share_.assign(static_cast<std::size_t>(threads), 1.0 / threads);
    seconds_.assign(static_cast<std::size_t>(threads) * kPad, 0.0);
    place();
  }

  /// Moves the ranges toward the measured rates (each thread's particles per second since the last call).
  void rebalance() {
    if (threads_ <= 1) return;
    std::vector<double> rate(static_cast<std::size_t>(threads_));
    double total = 0;
    for (int t = 0; t < threads_; ++t) {
      const double seconds = seconds_[static_cast<std::size_t>(t) * kPad];
      const double count = static_cast<double>(end(t) - begin(t));
      if (!(seconds > 0)) return;  // not measured yet: keep the ranges
      if (count == 0) {            // a thread left without work can never measure itself: start over
        share_.assign(share_.size(), 1.0 / threads_);
        std::fill(seconds_.begin(), seconds_.end(), 0.0);
        place();
        return;
      }
      rate[t] = count / seconds;
      total += rate[t];
    }
    for (int t = 0; t < threads_; ++t) {
      // Smoothed, so one noisy step does not swing it, and never below a tenth of an equal share, so that a
      // thread descheduled for a while (oversubscription) keeps some work and is measured again.
      share_[t] = std::max(0.1 / threads_, 0.5 * share_[t] + 0.5 * rate[t] / total);
      seconds_[static_cast<std::size_t>(t) * kPad] = 0;
    }
    double sum = 0;
    for (double x : share_) sum += x;
    for (double& x : share_) x /= sum;
    place();
  }

  [[nodiscard]] int threads() const { return threads_; }
  [[nodiscard]] std::size_t begin(int t) const { return bounds_[static_cast<std::size_t>(t)]; }
  [[nodiscard]] std::size_t end(int t) const { return bounds_[static_cast<std::size_t>(t) + 1]; }
  /// Charges a thread's time for its range (called by that thread only; entries a cache line apart).
  void charge(int t, double seconds) { seconds_[static_cast<std::size_t>(t) * kPad] += seconds; }

 private:
  static constexpr std::size_t kPad = 8;  // doubles per cache line: no false sharing between the timers

  void place() {
    const std::size_t groups = particles_ / kSimdGroup;
    bounds_.assign(static_cast<std::size_t>(threads_) + 1, 0);
    double cumulative = 0;
    for (int t = 0; t < threads_; ++t) {
      cumulative += share_[t];
      const auto g = static_cast<std::size_t>(std::llround(cumulative * static_cast<double>(groups)));
      bounds_[t + 1] = std::clamp(g, bounds_[t] / kSimdGroup, groups) * kSimdGroup;
    }
    bounds_[threads_] = particles_;
  }

  std::size_t particles_ = 0;
  int threads_ = 0;
  std::vector<double> share_, seconds_;
  std::vector<std::size_t> bounds_;
};

/// Runs body(begin, end) over the calling thread's range of `partition` (inside a parallel region of
/// partition.threads() threads, or serially with one), timing it for the next rebalance.
template <class Body>
inline void for_my_share(AdaptivePartition& partition, Body&& body) {
  const int t = partition.threads() > 1 ? omp_get_thread_num() : 0;
  const double start = omp_get_wtime();
  body(partition.begin(t), partition.end(t));
  partition.charge(t, omp_get_wtime() - start);
}

/// Runs body(begin, end) over [0, n) in chunks: on the threads of the enclosing parallel region, each thread one
/// contiguous block of chunks when Threaded (the cores share no cache, so a thread should rebuild the particles it
/// last wrote), else in order on the calling thread. The blocks follow `split`, the step's measured ranges, when
/// it is given for this many threads (each thread the chunks that start in its range: a slower core rebuilds less,
/// and the particles its step passes wrote); else they are equal (static). Ends with a barrier when Threaded.
/// Returns whether the blocks followed `split` (so a caller may charge it this thread's time).
template <bool Threaded, class Body>
inline bool for_chunks(std::size_t n, std::size_t chunk, Body&& body, const AdaptivePartition* split = nullptr) {
  const std::size_t chunks = (n + chunk - 1) / chunk;
  if constexpr (Threaded) {
    if (split != nullptr && split->threads() == omp_get_num_threads()) {
      const int t = omp_get_thread_num();
      const std::size_t first = (split->begin(t) + chunk - 1) / chunk;
      const std::size_t last = std::min(chunks, (split->end(t) + chunk - 1) / chunk);
      for (std::size_t c = first; c < last; ++c) body(c * chunk, std::min(n, (c + 1) * chunk));
#pragma omp barrier
      return true;
    }
#pragma omp for schedule(static)
    for (std::size_t c = 0; c < chunks; ++c) body(c * chunk, std::min(n, (c + 1) * chunk));
  } else {
    for (std::size_t c = 0; c < chunks; ++c) body(c * chunk, std::min(n, (c + 1) * chunk));
  }
  return false;
}

/// What a Traversal is given to build its lists: the sorted particles, each one's box (column, row), the
/// box starts in rank order, and the list radius squared.
struct ListBuildInput {
  const SoaParticles& particles;
  const BoxRanks& boxes;
  const std::vector<std::uint32_t>& box_start;
  const std::vector<std::int32_t>& column;
  const std::vector<std::int32_t>& row;
  float r2_list;
  // Which thread builds which chunks (for_chunks; null: equal blocks). The list build's own partition: the
  // candidate pass charges it each thread's time, so that it balances the build, whose cost per particle is
  // not the force pass's.
  AdaptivePartition* split = nullptr;
};

/// Calls visit(b) for each of the (up to) 3 x 3 boxes around slot s's box, in a fixed order.
template <class Visit>
inline void for_each_candidate_box(const ListBuildInput& in, std::size_t s, Visit&& visit) {
  const int c = in.column[s], r = in.row[s], top = in.boxes.columns() - 1;
  for (int cc = std::max(0, c - 1); cc <= std::min(top, c + 1); ++cc)
    for (int rr = std::max(0, r - 1); rr <= std::min(top, r + 1); ++rr) visit(in.boxes.rank(cc, rr));
}

/// Calls visit(t) for every slot t of those boxes, in a fixed order.
template <class Visit>
inline void for_each_candidate(const ListBuildInput& in, std::size_t s, Visit&& visit) {
  for_each_candidate_box(in, s, [&](std::uint32_t b) {
    for (std::uint32_t t = in.box_start[b]; t < in.box_start[b + 1]; ++t) visit(t);
  });
}

/// One pass over every particle's candidates (for_each_candidate): each chunk of particles appends the
/// neighbours that keep(s, t) and lie closer than R to its own buffer, recording where each particle's run
/// starts and how long it is. A list layout (CSR, sliced ELLPACK) then copies the runs into place. One
/// distance test per candidate, no count-then-fill second search.
struct ChunkedRuns {
  std::vector<std::vector<std::uint32_t>> buffers;  // one per chunk, capacity kept across rebuilds
  std::vector<std::uint32_t> local_start;           // per particle: its run's start in its chunk's buffer
  std::vector<std::int32_t> length;                 // per (padded) particle: its run's length
  // Per group of kSimdGroup slots: the nearest and farthest slot its particles' runs may hold (the candidates',
  // and the group's own), so that a layout can tell whether 16-bit offsets reach them without reading the runs.
  std::vector<std::uint32_t> lowest, highest;
  std::size_t chunk = 1;

  /// Starts group g's span at its own slots (a list build then widens it by its particles' candidates).
  void reset_span(std::size_t g) {
    lowest[g] = static_cast<std::uint32_t>(g * kSimdGroup);
    highest[g] = static_cast<std::uint32_t>(g * kSimdGroup + kSimdGroup - 1);
  }
  /// Widens the spans of the groups of slots [s, s_end) by candidates lowest_candidate .. highest_candidate.
  void widen_spans(std::size_t s, std::size_t s_end, std::uint32_t lowest_candidate, std::uint32_t highest_candidate) {
    for (std::size_t g = s / kSimdGroup; g <= (s_end - 1) / kSimdGroup; ++g)
      lowest[g] = std::min(lowest[g], lowest_candidate), highest[g] = std::max(highest[g], highest_candidate);
  }

  /// The scalar test (SoA, Gather): each candidate in turn.
  template <bool Threaded, class Keep>
  void collect(const ListBuildInput& in, std::size_t chunk_size, Keep&& keep) {
    const float* x = in.particles.x.data();
    const float* y = in.particles.y.data();
    walk_boxes<Threaded>(
        in, chunk_size,
        [&](const CandidateRanges& c, std::size_t s, std::size_t box_end, std::uint32_t* out, std::size_t used) {
          for (; s < box_end; ++s) {
            // Branch-free compaction: every candidate is written, the end advances only if it
            // is kept (about half are, in no predictable pattern).
            local_start[s] = static_cast<std::uint32_t>(used);
            const float xs = x[s], ys = y[s];
            for (int k = 0; k < c.boxes; ++k) {
              for (std::uint32_t t = c.range[k][0]; t < c.range[k][1]; ++t) {
                const float dx = xs - x[t], dy = ys - y[t];
                out[used] = t;
                used += static_cast<std::size_t>((dx * dx + dy * dy < in.r2_list) & keep(s, t));
              }
            }
            length[s] = static_cast<std::int32_t>(used - local_start[s]);
          }
          return used;
        });
  }

  /// Full lists (every other slot closer than R) with the vector test (SIMD's build): the same lists, in the
  /// same order, as collect() with keep = t != s. The short slot ranges of a box's candidates are copied once
  /// per box into one contiguous padded stream, which each of the box's particles then tests a vector at a
  /// time (common/simd_kernels.hpp, simd_select_near): no short inner loops, whose exits the scalar build
  /// mispredicts several times a particle.
  template <bool Threaded>
  void collect_full_vectorised(const ListBuildInput& in, std::size_t chunk_size) {
    const float* x = in.particles.x.data();
    const float* y = in.particles.y.data();
    walk_boxes<Threaded>(
        in, chunk_size,
        [&](const CandidateRanges& c, std::size_t s, std::size_t box_end, std::uint32_t* out, std::size_t used) {
          thread_local std::vector<float> cx, cy;
          thread_local std::vector<std::uint32_t> slot;
          const std::size_t room = c.candidates + 2 * kSimdGroup;
          if (cx.size() < room) cx.resize(2 * room), cy.resize(2 * room), slot.resize(2 * room);
          return simd_select_near(c, x, y, in.particles.padded(), s, box_end, in.r2_list, cx.data(), cy.data(),
                                  slot.data(), out, used, local_start.data(), length.data());
        });
  }

  [[nodiscard]] const std::uint32_t* run(std::size_t s) const { return buffers[s / chunk].data() + local_start[s]; }
  [[nodiscard]] std::uint32_t* run(std::size_t s) { return buffers[s / chunk].data() + local_start[s]; }
  [[nodiscard]] std::size_t bytes() const {
    std::size_t total = (local_start.capacity() + length.capacity() + lowest.capacity() + highest.capacity()) * 4;
    for (const auto& b : buffers) total += b.capacity() * 4;
    return total;
  }

 private:
  // The scaffolding both tests share: the chunks (static blocks per thread when Threaded), each chunk's buffer, and per
  // box of consecutive slots its candidate ranges; per_box(ranges, first slot, end slot, buffer, used) appends the
  // box's runs and returns the new end of the buffer's used part.
  template <bool Threaded, class PerBox>
  void walk_boxes(const ListBuildInput& in, std::size_t chunk_size, PerBox&& per_box) {
    const std::size_t n = in.particles.n;
    chunk = chunk_size;
    buffers.resize((n + chunk - 1) / chunk);
    local_start.resize(n);
    length.resize(in.particles.padded());  // every real particle's is written below; the padding's are 0
    std::fill(length.begin() + static_cast<std::ptrdiff_t>(n), length.end(), 0);
    lowest.resize(in.particles.padded() / kSimdGroup);
    highest.resize(lowest.size());
#pragma omp parallel if (Threaded)
    {
      double busy = 0;  // this thread's time in its chunks, for the partition (the barrier's wait excluded)
      const bool followed = for_chunks<Threaded>(
          n, chunk,
          [&](std::size_t lo, std::size_t hi) {
            const double start = omp_get_wtime();
            // The chunk's groups (chunks are whole groups; the last one's padding included) start at their own slots.
            for (std::size_t g = lo / kSimdGroup; g <= (hi - 1) / kSimdGroup; ++g) reset_span(g);
            std::vector<std::uint32_t>& buffer = buffers[lo / chunk];
            std::size_t used = 0;
            std::size_t s = lo;
            while (s < hi) {
              // The particles of one box are consecutive (sorted by box) and share their 3 x 3 candidate boxes:
              // look the boxes up once per box, not once per particle. The lookups (rank, then box start, then
              // the candidates' positions) are a chain of dependent loads, which is what a rebuild waits on.
              CandidateRanges c;
              for_each_candidate_box(in, s, [&](std::uint32_t b) {
                const std::uint32_t first = in.box_start[b], last = in.box_start[b + 1];
                c.candidates += last - first;
                if (c.boxes > 0 && c.range[c.boxes - 1][1] == first)  // next along the curve: one range
                  c.range[c.boxes - 1][1] = last;
                else
                  c.range[c.boxes][0] = first, c.range[c.boxes][1] = last, ++c.boxes;
              });
              std::size_t box_end = s + 1;
              while (box_end < hi && in.column[box_end] == in.column[s] && in.row[box_end] == in.row[s]) ++box_end;
              std::uint32_t nearest = static_cast<std::uint32_t>(s), farthest = nearest;  // the box's own slot is one
              for (int k = 0; k < c.boxes; ++k)
                if (c.range[k][0] < c.range[k][1])
                  nearest = std::min(nearest, c.range[k][0]), farthest = std::max(farthest, c.range[k][1] - 1);
              widen_spans(s, box_end, nearest, farthest);
              const std::size_t needed =
                  used + c.candidates * (box_end - s) + kSimdGroup;  // + a vector store's overrun
              if (buffer.size() < needed) buffer.resize(2 * needed);
              used = per_box(c, s, box_end, buffer.data(), used);
              s = box_end;
            }
            busy += omp_get_wtime() - start;
          },
          in.split);
      if (followed) in.split->charge(omp_get_thread_num(), busy);
    }
  }
};

/// CSR lists from the runs: offsets (n + 1) and one array of neighbours.
template <bool Threaded, class Keep>
inline void build_csr(const ListBuildInput& in, std::size_t chunk, Keep&& keep, ChunkedRuns& runs,
                      std::vector<std::uint32_t>& offsets, std::vector<std::uint32_t>& neighbours) {
  const std::size_t n = in.particles.n;
  runs.collect<Threaded>(in, chunk, keep);
  offsets.resize(n + 1);
  offsets[0] = 0;
  for (std::size_t s = 0; s < n; ++s) offsets[s + 1] = offsets[s] + static_cast<std::uint32_t>(runs.length[s]);
  neighbours.resize(offsets[n]);
#pragma omp parallel if (Threaded)
  for_chunks<Threaded>(n, chunk, [&](std::size_t lo, std::size_t hi) {
    for (std::size_t s = lo; s < hi; ++s) std::copy_n(runs.run(s), runs.length[s], neighbours.data() + offsets[s]);
  });
}

template <class Traversal, bool Threaded, BoxOrder Order = BoxOrder::z_order>
class SoaListRung final : public Simulation<float> {
 public:
  explicit SoaListRung(const RungConfig& config)
      : params_(config.params), skin_(config.params), boxes_(static_cast<float>(skin_.box_side), Order) {}

  void load(const ParticleState<float>& state) override {
    mass_ = state.mass;
    SoaParticles& p = current_;
    p.resize(state.n, params_.rho0);
    for (std::size_t i = 0; i < state.n; ++i) {
      p.x[i] = state.x[2 * i], p.y[i] = state.x[2 * i + 1];
      p.vx[i] = state.v[2 * i], p.vy[i] = state.v[2 * i + 1];
      p.vxh[i] = state.vh[2 * i], p.vyh[i] = state.vh[2 * i + 1];
      p.ax[i] = state.a[2 * i], p.ay[i] = state.a[2 * i + 1];
      p.rho[i] = state.rho[i];
      p.ids[i] = static_cast<std::uint32_t>(i);
    }
    checked_ = false;
    PhaseTimes ignored;
    PhaseStopwatch watch(ignored);
    rebuild(watch);
  }

  void compute_forces(PhaseTimes& times) override {
    PhaseStopwatch watch(times);
    ++stats_.force_passes;
    checked_ = false;
    share_.prepare(current_.padded(), Threaded ? omp_get_max_threads() : 1);
    share_.rebalance();  // before a rebuild, whose passes follow the same ranges
    if (skin_.needs_rebuild(largest_displacement2_)) rebuild(watch, ForceOutputs::recomputed);
    const KernelConstants<float> K(mass_, params_);
    traversal_.forces(current_, K, share_, watch, std::bool_constant<Threaded>{});
  }

  void integrate(bool first, double dt, PhaseTimes& times) override {
    PhaseStopwatch watch(times);
    SoaParticles& p = current_;
    const CheckLimits limits = params_.check_limits();
    const FilterLimits filter = FilterLimits::from(limits);
    const std::size_t n = p.n;
    double largest = largest_displacement2_;
    // The exact check's failure with the smallest original index, as a rung that checks in original order
    // reports it (and the same at any thread or rank count: the MPI rung's slabs hold another order).
    std::size_t first_bad = std::numeric_limits<std::size_t>::max();
    std::optional<CheckFailure> failure;
    share_.prepare(p.padded(), Threaded ? omp_get_max_threads() : 1);
    // The SIMD traversals' records for the next force pass, written by this pass (taken once, before the threads).
    float* records = nullptr;
    if constexpr (Traversal::kSimdIntegrate) records = traversal_.records_to_write(p);
    with_walls(params_.physics().walls, [&](auto walls) {
#pragma omp parallel if (Threaded) num_threads(share_.threads()) reduction(max : largest)
      {
        for_my_share(share_, [&](std::size_t lo, std::size_t hi_padded) {
          const std::size_t hi = std::min(hi_padded, n);
          if (lo >= hi) return;
          float chunk_largest = 0;
          bool any_flagged = false;
          if constexpr (Traversal::kSimdIntegrate) {
            const SoaStreams streams{p.x.data(),  p.y.data(),  p.vx.data(),  p.vy.data(), p.vxh.data(), p.vyh.data(),
                                     p.ax.data(), p.ay.data(), p.rho.data(), p.x0.data(), p.y0.data(),  records};
            const IntegrateResult r = simd_integrate(streams, lo, hi, first, dt, decltype(walls)::value, filter);
            chunk_largest = r.largest_displacement2;
            any_flagged = r.flagged;
          } else {
            // Leapfrog as whole-array passes over the chunk (the starter's per-component arithmetic, so the
            // same bits as integrate_particle), then walls, displacement and the filter.
            const std::size_t m = hi - lo;
            if (first) {
              leapfrog_start_arrays(m, &p.x[lo], &p.vxh[lo], &p.vx[lo], &p.ax[lo], dt);
              leapfrog_start_arrays(m, &p.y[lo], &p.vyh[lo], &p.vy[lo], &p.ay[lo], dt);
            } else {
              leapfrog_step_arrays(m, &p.x[lo], &p.vxh[lo], &p.vx[lo], &p.ax[lo], dt);
              leapfrog_step_arrays(m, &p.y[lo], &p.vyh[lo], &p.vy[lo], &p.ay[lo], dt);
            }
            for (std::size_t i = lo; i < hi; ++i) {
              if constexpr (decltype(walls)::value) {
                // reflect_walls tests the four walls in the starter's order; inside the box it does nothing.
                if (!(p.x[i] >= 0 && p.x[i] <= 1 && p.y[i] >= 0 && p.y[i] <= 1))
                  reflect_walls<float>({{&p.x[i], &p.y[i]}, {&p.vx[i], &p.vy[i]}, {&p.vxh[i], &p.vyh[i]}});
              }
              const float dx = p.x[i] - p.x0[i], dy = p.y[i] - p.y0[i];
              const float moved = dx * dx + dy * dy;
              chunk_largest = moved > chunk_largest ? moved : chunk_largest;
              any_flagged |= !filter.surely_fine(p.x[i], p.y[i], p.vx[i], p.vy[i], p.vxh[i], p.vyh[i], p.ax[i], p.ay[i],
                                                 p.rho[i]) ||
                             !(moved == moved);
            }
          }
          // A NaN position fails the filter, so the exact check below reports it (a NaN displacement is
          // never the largest, but the run stops at that check).
          largest = std::max(largest, static_cast<double>(chunk_largest));
          if (any_flagged)
            for (std::size_t i = lo; i < hi; ++i)
              if (!filter.surely_fine(p.x[i], p.y[i], p.vx[i], p.vy[i], p.vxh[i], p.vyh[i], p.ax[i], p.ay[i], p.rho[i]))
                note_exact_check(i, limits, first_bad, failure);
        });
      }
    });
    largest_displacement2_ = largest;
    failure_ = std::move(failure);
    checked_ = true;
    watch.lap(Phase::integrate);
  }

  [[nodiscard]] std::optional<CheckFailure> check() const override {
    if (checked_) return failure_;  // run inside integrate's pass
    const CheckLimits limits = params_.check_limits();
    const SoaParticles& p = current_;
    std::optional<CheckFailure> first;  // the failure with the smallest original index, as in integrate
    for (std::size_t i = 0; i < p.n; ++i) {
      if (first && p.ids[i] > first->particle) continue;
      if (auto failure = check_particle(p.ids[i], p.x[i], p.y[i], p.vx[i], p.vy[i], p.vxh[i], p.vyh[i], p.ax[i],
                                        p.ay[i], p.rho[i], limits))
        first = std::move(failure);
    }
    return first;
  }

  void store(ParticleState<float>& out) const override {
    const SoaParticles& p = current_;
    out.resize(p.n);
    out.mass = mass_;
    for (std::size_t s = 0; s < p.n; ++s) {
      const std::uint32_t i = p.ids[s];
      out.x[2 * i] = p.x[s], out.x[2 * i + 1] = p.y[s];
      out.v[2 * i] = p.vx[s], out.v[2 * i + 1] = p.vy[s];
      out.vh[2 * i] = p.vxh[s], out.vh[2 * i + 1] = p.vyh[s];
      out.a[2 * i] = p.ax[s], out.a[2 * i + 1] = p.ay[s];
      out.rho[i] = p.rho[s];
    }
  }

  void positions(std::vector<float>& xy) const override {
    const SoaParticles& p = current_;
    xy.resize(2 * p.n);
    for (std::size_t s = 0; s < p.n; ++s) xy[2 * p.ids[s]] = p.x[s], xy[2 * p.ids[s] + 1] = p.y[s];
  }

  [[nodiscard]] std::vector<std::pair<std::uint32_t, std::uint32_t>> interacting_pairs() override {
    PhaseTimes ignored;
    PhaseStopwatch watch(ignored);
    if (skin_.needs_rebuild(largest_displacement2_)) rebuild(watch);
    const float h2 = params_.h * params_.h;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
    const SoaParticles& p = current_;
    traversal_.for_each_listed([&](std::size_t s, std::size_t t) {
      if (s >= t && Traversal::kFullLists) return;  // a full list holds each pair twice
      const float dx = p.x[s] - p.x[t], dy = p.y[s] - p.y[t];
      if (dx * dx + dy * dy < h2) out.emplace_back(std::min(p.ids[s], p.ids[t]), std::max(p.ids[s], p.ids[t]));
    });
    return out;
  }

  [[nodiscard]] ListStats list_stats() const override {
    ListStats stats = stats_;
    stats.listed = traversal_.listed();
    stats.slots = traversal_.slots();
    if constexpr (requires { traversal_.wide_slots(); }) stats.wide_slots = traversal_.wide_slots();
    std::size_t bytes = 0;
    for (const std::vector<float>* f :
         {&current_.x, &current_.y, &current_.vx, &current_.vy, &current_.vxh, &current_.vyh, &current_.ax,
          &current_.ay, &current_.rho, &current_.x0, &current_.y0, &scratch_})
      bytes += f->capacity() * sizeof(float);
    bytes += (current_.ids.capacity() + scratch_ids_.capacity() + box_start_.capacity() + slot_of_.capacity() +
              box_counts_.capacity()) *
             sizeof(std::uint32_t);
    bytes += (column_.capacity() + row_.capacity()) * sizeof(std::int32_t) + boxes_.bytes();
    stats.list_bytes = traversal_.bytes();
    stats.bytes = bytes + stats.list_bytes;
    return stats;
  }

 private:
  // Dynamic chunks: small enough that a slower core can hand back work, large enough to amortise the hand-out.
  [[nodiscard]] std::size_t chunk() const {
    const std::size_t threads = Threaded ? static_cast<std::size_t>(omp_get_max_threads()) : 1;
    const std::size_t target = current_.padded() / (threads * 32);
    return std::clamp<std::size_t>(target / kSimdGroup * kSimdGroup, 16 * kSimdGroup, 256 * kSimdGroup);
  }

  void note_exact_check(std::size_t i, const CheckLimits& limits, std::size_t& first_bad,
                        std::optional<CheckFailure>& failure) const {
    const SoaParticles& p = current_;
    auto exact = check_particle(p.ids[i], p.x[i], p.y[i], p.vx[i], p.vy[i], p.vxh[i], p.vyh[i], p.ax[i], p.ay[i],
                                p.rho[i], limits);
    if (!exact) return;
#pragma omp critical(sph_soa_lists_check)
    if (p.ids[i] < first_bad) first_bad = p.ids[i], failure = std::move(exact);
  }

  // What a rebuild does with the force pass's outputs (rho, ax, ay): sort them with the rest (a loaded or exported
  // state reads them back), or leave them, when the force pass that follows rewrites every one before anything
  // reads it (compute_forces): three of the permutation's ten streams.
  enum class ForceOutputs { sorted, recomputed };

  // Stable counting sort of the slots by box rank, the fields permuted, then the Traversal's lists. SimdPar's
  // sort runs on its threads too (per-thread histograms), with the slots of the serial sort.
  void rebuild(PhaseStopwatch& watch, ForceOutputs outputs = ForceOutputs::sorted) {
    SoaParticles& p = current_;
    const std::size_t n = p.n;
    const std::size_t boxes = boxes_.boxes();
    column_.resize(n);
    row_.resize(n);
    slot_of_.resize(n);
    // Stable counting sort by box rank, on the threads: each counts a contiguous range of slots, into
    // counts[box * threads + thread], then takes, in every box, the places after those of the threads before it:
    // the slots of a serial stable sort, at any thread count. The slots are still sorted from the last build, so
    // a thread's particles lie in a contiguous range of boxes: it zeroes, sums and numbers that range itself
    // (first touch and reuse on its own core; this VM's cores share no cache).
    const int threads = Threaded ? omp_get_max_threads() : 1;
    const auto team = static_cast<std::size_t>(threads);
    // The sort and the permutation give each thread its range of the step's partition (measured rates): a slower
    // core rebuilds less, and mostly the particles its own step passes wrote (serially: one range, [0, padded)).
    // The list build, below, follows its own.
    share_.prepare(p.padded(), threads);
    const AdaptivePartition* split = &share_;
    auto first_slot = [&](std::size_t t) { return std::min(n, share_.begin(static_cast<int>(t))); };
    std::vector<std::uint32_t>& rank = scratch_ids_;  // each slot's box rank (scratch until the permutation)
    rank.resize(n);
    box_counts_.resize(team * boxes);
    box_start_.resize(boxes + 1);
    block_.assign(team + 1, 0);
    block_total_.assign(team, 0);
    rank_low_.assign(team, static_cast<std::uint32_t>(boxes));
    rank_high_.assign(team, 0);
#pragma omp parallel if (Threaded) num_threads(threads)
    {
      const auto t = static_cast<std::size_t>(Threaded ? omp_get_thread_num() : 0);
      const std::size_t lo = first_slot(t), hi = std::min(n, share_.end(static_cast<int>(t)));
      std::uint32_t low = static_cast<std::uint32_t>(boxes), high = 0;
      for (std::size_t s = lo; s < hi; ++s) {
        rank[s] = boxes_.rank(boxes_.column_of(p.x[s]), boxes_.column_of(p.y[s]));
        low = std::min(low, rank[s]), high = std::max(high, rank[s]);
      }
      rank_low_[t] = low, rank_high_[t] = high;
#pragma omp barrier
#pragma omp single
      {
        // Only the boxes from the lowest particle's to the highest's are counted and numbered (the empty ones
        // beyond, most of the tank above the water in row order, just get their start below). Thread t's boxes:
        // from its first particle's box (kept increasing) to the next thread's.
        const std::uint32_t lowest = n > 0 ? *std::min_element(rank_low_.begin(), rank_low_.end()) : 0;
        const std::uint32_t end = n > 0 ? *std::max_element(rank_high_.begin(), rank_high_.end()) + 1 : 0;
        block_[0] = lowest;
        for (std::size_t u = 1; u < team; ++u)
          block_[u] = std::clamp(first_slot(u) < n ? rank[first_slot(u)] : end, block_[u - 1], end);
        block_[team] = end;
      }
      // The empty boxes outside [lowest, end): before the first particle's start 0, after the last one's n
      // (box_start_[first, last) = value, this thread's equal share of it).
      const auto fill_share = [&](std::size_t first, std::size_t last, std::uint32_t value) {
        const std::size_t count = last - first;
        std::fill(box_start_.begin() + static_cast<std::ptrdiff_t>(first + count * t / team),
                  box_start_.begin() + static_cast<std::ptrdiff_t>(first + count * (t + 1) / team), value);
      };
      fill_share(0, block_[0], 0);
      fill_share(block_[team], boxes + 1, static_cast<std::uint32_t>(n));
      const std::size_t b_lo = block_[t], b_hi = block_[t + 1];
      std::fill(box_counts_.begin() + static_cast<std::ptrdiff_t>(b_lo * team),
                box_counts_.begin() + static_cast<std::ptrdiff_t>(b_hi * team), 0u);
#pragma omp barrier
      for (std::size_t s = lo; s < hi; ++s) ++box_counts_[rank[s] * team + t];
#pragma omp barrier
      std::uint32_t total = 0;
      for (std::size_t e = b_lo * team; e < b_hi * team; ++e) total += box_counts_[e];
      block_total_[t] = total;
#pragma omp barrier
      std::uint32_t running = 0;  // each (box, thread)'s first slot: boxes in rank order, threads in order
      for (std::size_t u = 0; u < t; ++u) running += block_total_[u];
      for (std::size_t b = b_lo; b < b_hi; ++b) {
        box_start_[b] = running;
        for (std::size_t u = 0; u < team; ++u) running += std::exchange(box_counts_[b * team + u], running);
      }
#pragma omp barrier
      for (std::size_t s = lo; s < hi; ++s) slot_of_[s] = box_counts_[rank[s] * team + t]++;
      // The permutation, in the same region (each permute starts with a barrier): each stream scattered to its new
      // slots, then the build positions copied and each slot's box taken from its new position (the values the
      // sort ranked it by; cheaper than permuting them too).
      permute(p.ids, scratch_ids_);  // rank's storage: every slot_of_ is taken when the permute's barrier passes
      for (std::vector<float>* field : p.carried()) permute(*field, scratch_);
      if (outputs == ForceOutputs::sorted)
        for (std::vector<float>* field : p.force_outputs()) permute(*field, scratch_);
      for_chunks<Threaded>(
          n, chunk(),
          [&](std::size_t first, std::size_t end) {
            for (std::size_t s = first; s < end; ++s) {
              p.x0[s] = p.x[s], p.y0[s] = p.y[s];
              column_[s] = boxes_.column_of(p.x[s]), row_[s] = boxes_.column_of(p.y[s]);
            }
          },
          split);
    }
    watch.lap(Phase::bin);
    const float r2_list = static_cast<float>(skin_.list_radius * skin_.list_radius);
    list_share_.prepare(p.padded(), threads);
    list_share_.rebalance();
    traversal_.build(ListBuildInput{p, boxes_, box_start_, column_, row_, r2_list, &list_share_}, chunk(),
                     std::bool_constant<Threaded>{});
    largest_displacement2_ = 0;
    ++stats_.rebuilds;
    watch.lap(Phase::lists);
  }

  // field[slot_of[s]] = field[s] for the n real particles, through a scratch array (padding copied), on the
  // threads of the enclosing region.
  template <class T>
  void permute(std::vector<T>& field, std::vector<T>& scratch) {
    const std::size_t n = current_.n;
#pragma omp single
    scratch.resize(field.size());
    for_chunks<Threaded>(
        n, chunk(),
        [&](std::size_t lo, std::size_t hi) {
          for (std::size_t s = lo; s < hi; ++s) scratch[slot_of_[s]] = field[s];
        },
        &share_);
#pragma omp single
    {
      std::copy(field.begin() + static_cast<std::ptrdiff_t>(n), field.end(),
                scratch.begin() + static_cast<std::ptrdiff_t>(n));
      field.swap(scratch);
    }
  }

  Params params_;
  SkinRule skin_;
  BoxRanks boxes_;
  float mass_ = 1;
  SoaParticles current_;
  Traversal traversal_;
  AdaptivePartition share_;       // the step's passes and the sort, measured by the force pass
  AdaptivePartition list_share_;  // the list build's, measured by its candidate pass
  std::vector<float> scratch_;
  std::vector<std::uint32_t> scratch_ids_, box_start_, slot_of_;
  std::vector<std::uint32_t> box_counts_;            // the sort's histograms: box x thread
  std::vector<std::uint32_t> block_, block_total_;   // the sort's box range per thread, and its count
  std::vector<std::uint32_t> rank_low_, rank_high_;  // the lowest and highest box rank of each thread's particles
  std::vector<std::int32_t> column_, row_;           // each slot's box at the last build
  double largest_displacement2_ = 0;
  bool checked_ = false;
  std::optional<CheckFailure> failure_;
  ListStats stats_;
};

// ---- the traversals ---------------------------------------------------------------------------------

/// CSR lists (offsets per particle, one array of neighbours), built from the runs of one candidate pass;
/// Keep decides which candidates a particle's list takes.
template <class Keep>
struct CsrLists {
  ChunkedRuns runs;
  std::vector<std::uint32_t> offsets, neighbours;

  template <class ThreadedTag>
  void build(const ListBuildInput& in, std::size_t chunk, ThreadedTag) {
    build_csr<ThreadedTag::value>(in, chunk, Keep{}, runs, offsets, neighbours);
  }
  template <class Visit>
  void for_each_listed(Visit&& visit) const {
    for (std::size_t s = 0; s + 1 < offsets.size(); ++s)
      for (std::uint32_t k = offsets[s]; k < offsets[s + 1]; ++k) visit(s, neighbours[k]);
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

/// SoA: CSR half lists (each pair once, under its smaller slot), the shared kernels, updates to both.
struct HalfListTraversal : CsrLists<LaterSlots> {
  static constexpr bool kFullLists = false;
  static constexpr bool kSimdIntegrate = false;

  template <class ThreadedTag>
  void forces(SoaParticles& p, const KernelConstants<float>& K, AdaptivePartition&, PhaseStopwatch& watch,
              ThreadedTag) {
    static_assert(!ThreadedTag::value, "half lists scatter to both particles: serial only");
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

/// Gather: CSR full lists (each pair twice); each particle sums its own list and writes only itself.
struct FullListTraversal : CsrLists<OtherSlots> {
  static constexpr bool kFullLists = true;
  static constexpr bool kSimdIntegrate = false;

  template <class ThreadedTag>
  void forces(SoaParticles& p, const KernelConstants<float>& K, AdaptivePartition& share, PhaseStopwatch& watch,
              ThreadedTag) {
    constexpr bool threaded = ThreadedTag::value;
    const std::size_t n = p.n;
    const float *x = p.x.data(), *y = p.y.data(), *vx = p.vx.data(), *vy = p.vy.data();
    float *rho = p.rho.data(), *ax = p.ax.data(), *ay = p.ay.data();
#pragma omp parallel if (threaded) num_threads(share.threads())
    {
      for_my_share(share, [&](std::size_t lo, std::size_t hi_padded) {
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
#pragma omp barrier
#pragma omp master
      watch.lap(Phase::density);
      with_pair_terms(K.viscous, [&](auto terms) {
        for_my_share(share, [&](std::size_t lo, std::size_t hi_padded) {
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
    }
    watch.lap(Phase::force);
  }
};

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

/// Sorts every particle's run by its neighbours' original indices (insertion sort: runs are a few to a few
/// dozen entries), so that each particle's sums run in an order that depends on who its neighbours are, not on
/// where they sit in memory (IdOrder; the MPI rung, whose slabs hold the particles in another order).
template <bool Threaded>
inline void sort_runs_by_identity(ChunkedRuns& runs, const std::uint32_t* ids, std::size_t n, std::size_t chunk) {
#pragma omp parallel if (Threaded)
  for_chunks<Threaded>(n, chunk, [&](std::size_t lo, std::size_t hi) {
    for (std::size_t s = lo; s < hi; ++s) {
      std::uint32_t* run = runs.run(s);
      for (std::int32_t k = 1; k < runs.length[s]; ++k) {
        const std::uint32_t t = run[k];
        std::int32_t m = k;
        for (; m > 0 && ids[run[m - 1]] > ids[t]; --m) run[m] = run[m - 1];
        run[m] = t;
      }
    }
  });
}

/// Lays the runs of particles [0, n) out as sliced ELLPACK over `padded` slots (whole groups): each group as
/// wide as its longest run, shorter lists padded with the particle's own slot (masked by length), in the narrow
/// stream when the group's span (ChunkedRuns::lowest, highest: its candidates and its own slots) lies within
/// `reach` slots of its first slot, else in the wide one (SellLists; tests pass a smaller reach to make groups
/// wide). Returns the number of real entries.
template <bool Threaded>
inline std::size_t lay_out_sell(const ChunkedRuns& runs, std::size_t n, std::size_t padded, std::size_t chunk,
                                SellLists& lists, std::int32_t reach = kNarrowReach,
                                const AdaptivePartition* split = nullptr) {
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
#pragma omp parallel if (Threaded)
  {
    std::size_t entries = 0;
    for_chunks<Threaded>(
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
#pragma omp atomic
    real_entries += entries;
#pragma omp single
    {
      std::size_t narrow_slots = 0;
      for (SellLists::Group& group : lists.group)
        group.start = static_cast<std::uint32_t>(narrow_slots), narrow_slots += group.width * kSimdGroup;
      lists.narrow.resize(narrow_slots);
    }
    for_chunks<Threaded>(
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
  }
  std::size_t wide_slots = 0;
  for (SellLists::Group& group : lists.group)
    if (group.wide) group.start = static_cast<std::uint32_t>(wide_slots), wide_slots += group.width * kSimdGroup;
  lists.wide.resize(wide_slots);
  for (std::size_t g = 0; g < groups; ++g)
    if (lists.group[g].wide)
      for (std::size_t lane = 0; lane < kSimdGroup; ++lane) fill(g, lane, lists.wide.data() + lists.group[g].start, 0);
  return real_entries;
}

/// SIMD: full lists in sliced ELLPACK (common/simd_kernels.hpp), walked by the Highway kernels. ByIdentity
/// (IdOrder): each list sorted by the neighbours' original indices before it is laid out.
template <bool ByIdentity>
struct SellTraversalT {
  static constexpr bool kFullLists = true;
  static constexpr bool kSimdIntegrate = true;  // the integrate-and-check pass in Highway too
  ChunkedRuns runs;
  SellLists lists;
  std::vector<float> records;    // (x, y, vx, vy) per particle, padding included (simd_kernels.hpp)
  bool records_current = false;  // written by the last integrate pass (else refreshed before the density pass)
  std::size_t real_entries = 0;

  template <class ThreadedTag>
  void build(const ListBuildInput& in, std::size_t chunk, ThreadedTag) {
    constexpr bool threaded = ThreadedTag::value;
    const std::size_t n = in.particles.n, padded = in.particles.padded();
    runs.collect_full_vectorised<threaded>(in, chunk);
    records_current = false;  // the particles were permuted
    if constexpr (ByIdentity) sort_runs_by_identity<threaded>(runs, in.particles.ids.data(), n, chunk);
    real_entries = lay_out_sell<threaded>(runs, n, padded, chunk, lists, kNarrowReach, in.split);
  }

  template <class ThreadedTag>
  void forces(SoaParticles& p, const KernelConstants<float>& K, AdaptivePartition& share, PhaseStopwatch& watch,
              ThreadedTag) {
    constexpr bool threaded = ThreadedTag::value;
    const SimdConstants S = simd_constants(K);
    records.resize(4 * p.padded());
    const bool refresh = !records_current;
    records_current = false;  // until the next integrate pass writes them
#pragma omp parallel if (threaded) num_threads(share.threads())
    {
      if (refresh) {
        for_my_share(share, [&](std::size_t lo, std::size_t hi) {
          fill_records(p.x.data(), p.y.data(), p.vx.data(), p.vy.data(), lo, hi, records.data());
        });
#pragma omp barrier  // the neighbours' records are read across ranges
      }
      for_my_share(share, [&](std::size_t lo, std::size_t hi) {
        simd_density(lists, records.data(), p.rho.data(), lo / kSimdGroup, hi / kSimdGroup, S);
      });
#pragma omp barrier
#pragma omp master
      watch.lap(Phase::density);
      for_my_share(share, [&](std::size_t lo, std::size_t hi) {
        simd_forces(lists, records.data(), p.rho.data(), p.ax.data(), p.ay.data(), lo / kSimdGroup, hi / kSimdGroup, S);
      });
    }
    watch.lap(Phase::force);
  }

  /// Where the integrate pass writes the next force pass's records (SoaStreams::records): they are then current.
  float* records_to_write(const SoaParticles& p) {
    records.resize(4 * p.padded());
    records_current = true;
    return records.data();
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
};

using SellTraversal = SellTraversalT<false>;

}  // namespace sph
