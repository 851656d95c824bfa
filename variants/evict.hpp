// Evict's implementation (the report's section IX eviction queue); see variants/evict.cpp for the rung's
// delta and expectations. In a header so that tests/test_evict.cpp can build it with a fault (EvictFault)
// for its negative controls.
//
// Storage. NoState's grid (NoStateStorage): particles sorted by box, box b in [box_start[b], box_start[b+1]).
// Between re-grids a box's slots are split in two: its live particles first (live_[b] of them), then the
// ones evicted from it since the last re-grid. An eviction swaps the particle with the last live one of its
// box and shortens the live prefix by one, so evicted particles never move again until the re-grid and the
// eviction list (queue_) holds their slots. The half-shell (variants/grids/box_pairs.hpp) runs over the live
// prefixes only (LiveBoxes); the list is then checked by every box, as the report proposes.
//
// Why no pair within h is missed. Boxes have side s >= h (1 + M) + epsilon (GridGeometry with margin M,
// epsilon = kBoxEpsilon = 1e-6). Column c's rectangle is [c s, (c + 1) s], widened to -infinity for the
// first column and to +infinity for the last (GridGeometry clamps positions outside the square into the
// edge boxes); rows likewise. A particle stays live while it lies within reach = M h / 2 of its box's
// rectangle on each axis, i.e. inside the rectangle grown by M h / 2 on every side; otherwise it is evicted.
// Take two live particles i, j whose columns differ by two or more, c_j >= c_i + 2. Then c_i is not the last
// column and c_j not the first, so both bounds used are finite: x_i <= (c_i + 1) s + reach and
// x_j >= c_j s - reach >= (c_i + 2) s - reach, hence x_j - x_i >= s - 2 reach = s - M h >= h + epsilon. The
// same holds for rows. So two live particles closer than h + epsilon on both axes sit in the same or in
// adjacent boxes (of the eight around), and the half-shell meets that pair exactly once. Every other pair
// has an evicted particle in it: live x evicted pairs are met when each box checks the whole list, evicted x
// evicted pairs once each in a triangle over the list. The three sets are disjoint (live/live, live/evicted,
// evicted/evicted), so each pair is counted exactly once. Right after a re-grid the list is empty and the
// grid is NoState's argument (common/grid.hpp) with wider boxes.
//
// Rounding budget (as in common/grid.hpp). The live test compares the float (or double) position, exact
// in double, with bounds computed in double (c s and reach: relative error ~1e-16, i.e. ~1e-16 in length),
// so a live particle is within reach of its rectangle to ~1e-16. Which box a particle was put in at the
// re-grid is GridGeometry's float index, up to 6e-8 off the exact boundaries; that does not enter the
// argument, which uses only the bounds tested (a particle put 6e-8 outside its rectangle is still live for
// any M > 0; with M = 0 it is evicted at the next step, which costs time, never a pair). The pair test
// r2 < h2 in float accepts true distances up to h (1 + ~2^-22), < 3e-7 beyond h for h <= 1. Two live
// particles in non-adjacent boxes are at least h + epsilon - 1e-15 apart on one axis: more than 3x the 3e-7
// the pair test can reach past h, so the half-shell loses none of the pairs the float test accepts.
//
// Re-grid period: faithfully every K steps (--evict-every), whatever the list's length; no early re-grid
// when the list grows. A particle once evicted stays on the list until the re-grid, even if it wanders back.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "variants/nostate.hpp"

namespace sph {

/// Test hooks (tests/test_evict.cpp's negative controls): what a broken Evict would do.
///  skip_queue: the eviction list is kept but no box checks it (pairs with an evicted particle are lost);
///  never_evict: the margin test is skipped, every particle counts as inside its box until the re-grid;
///  double_reach: the margin test lets particles wander M h (not M h / 2) out of their boxes, one margin too far.
enum class EvictFault { none, skip_queue, never_evict, double_reach };

/// The Boxes view (variants/grids/box_pairs.hpp) of a ParticleGrid that shows only each box's live prefix.
template <class P>
struct LiveBoxes : ContiguousBoxes<P> {
  const std::uint32_t* live;

  LiveBoxes(ParticleGrid<P>& g, const std::vector<std::uint32_t>& live_counts)
      : ContiguousBoxes<P>(g), live(live_counts.data()) {}

  [[nodiscard]] std::size_t count(std::size_t b) const { return live[b]; }
};

template <class Real>
class EvictRung final : public NoStateStorage<Real, GridGeometry> {
  using Base = NoStateStorage<Real, GridGeometry>;
  using typename Base::P;

 public:
  explicit EvictRung(const RungConfig& config, EvictFault fault = EvictFault::none)
      : Base(config, GridGeometry(config.params.h, static_cast<double>(config.params.evict_margin))),
        every_(config.params.evict_every),
        fault_(fault) {
    const double reach = static_cast<double>(config.params.evict_margin) * static_cast<double>(config.params.h) /
                         (fault == EvictFault::double_reach ? 1 : 2);
    axis_bounds(this->grid_.columns(), reach, column_lo_, column_hi_);
    axis_bounds(this->grid_.rows(), reach, row_lo_, row_hi_);
  }

  void load(const ParticleState<Real>& state) override {
    Base::load(state);
    start_list();
  }

  // Beside the grid: which slots are live, the eviction list, and where the run is in its K steps.
  void save(SnapshotWriter& out) const override {
    Base::save(out);
    out.put(live_);
    out.put(queue_);
    out.put(steps_since_regrid_);
  }
  void resume(SnapshotReader& in) override {
    Base::resume(in);
    get_sized(in, live_, this->grid_.boxes(), "the live counts");
    in.get(queue_);
    in.get(steps_since_regrid_);
  }

  void integrate(bool first, double dt, PhaseTimes& times) override {
    Base::integrate(first, dt, times);
    ++steps_since_regrid_;
  }

  void compute_forces(PhaseTimes& times) override {
    PhaseStopwatch watch(times);
    update_boxes();
    watch.lap(Phase::bin);
    ++force_passes_;
    listed_total_ += static_cast<double>(queue_.size());
    const KernelConstants<Real> K = this->constants();
    LiveBoxes<P> view(this->current_, live_);
    P* p = this->current_.particles.data();
    grid_forces_with(
        this->grid_, this->current_, view, K, watch,
        [&] {
          for (std::uint32_t e : queue_) add_self_density(p[e].rho, K);
          visit_list_pairs([&](std::uint32_t i, std::uint32_t j) { density_pair(p[i], p[j], K); });
        },
        [&](auto terms) {
          visit_list_pairs([&](std::uint32_t i, std::uint32_t j) { force_pair(terms, p[i], p[j], K); });
        });
  }

  [[nodiscard]] std::vector<std::pair<std::uint32_t, std::uint32_t>> interacting_pairs() override {
    update_boxes();
    const Real h2 = static_cast<Real>(this->params_.h) * static_cast<Real>(this->params_.h);
    auto out = collect_pairs(this->grid_, LiveBoxes<P>(this->current_, live_), h2);
    const P* p = this->current_.particles.data();
    const std::uint32_t* id = this->current_.ids.data();
    visit_list_pairs([&](std::uint32_t i, std::uint32_t j) { collect_pair(p[i], p[j], id[i], id[j], h2, out); });
    return out;
  }

  [[nodiscard]] Counters counters() override {
    return {{"evict_every", static_cast<double>(every_)},
            {"evict_margin", static_cast<double>(this->params_.evict_margin)},
            {"force_passes_total", static_cast<double>(force_passes_)},
            {"regrids_total", static_cast<double>(regrids_)},
            {"evictions_total", static_cast<double>(evictions_)},
            {"evicted_total", listed_total_}};
  }

  /// The eviction list's length now (tests).
  [[nodiscard]] std::size_t eviction_list_length() const { return queue_.size(); }

 private:
  // Per column (or row) of `count`, the interval a live particle may occupy: the box's side grown by `reach`,
  // open to infinity at the two edges (positions outside the square are clamped into the edge boxes).
  void axis_bounds(int count, double reach, std::vector<double>& lo, std::vector<double>& hi) const {
    const double side = this->grid_.box_size();
    const double infinity = std::numeric_limits<double>::infinity();
    lo.resize(static_cast<std::size_t>(count));
    hi.resize(static_cast<std::size_t>(count));
    for (int c = 0; c < count; ++c) {
      lo[c] = c == 0 ? -infinity : c * side - reach;
      hi[c] = c == count - 1 ? infinity : (c + 1) * side + reach;
    }
  }

  // After a (re-)grid: every particle live, the list empty.
  void start_list() {
    const std::vector<std::uint32_t>& start = this->current_.box_start;
    live_.resize(this->grid_.boxes());
    for (std::size_t b = 0; b < live_.size(); ++b) live_[b] = start[b + 1] - start[b];
    queue_.clear();
    steps_since_regrid_ = 0;
  }

  // Before a traversal, once the particles have moved: re-grid if K steps have passed, else evict the
  // particles that have gone beyond reach of their boxes.
  void update_boxes() {
    if (!this->stale_) return;
    if (steps_since_regrid_ >= every_) {
      this->rebin();
      ++regrids_;
      start_list();
      return;
    }
    this->stale_ = false;
    if (fault_ != EvictFault::never_evict) evict_strays();
  }

  void evict_strays() {
    P* p = this->current_.particles.data();
    std::uint32_t* id = this->current_.ids.data();
    const std::uint32_t* start = this->current_.box_start.data();
    for (int c = 0; c < this->grid_.columns(); ++c) {
      const double x_lo = column_lo_[c], x_hi = column_hi_[c];
      for (int r = 0; r < this->grid_.rows(); ++r) {
        const double y_lo = row_lo_[r], y_hi = row_hi_[r];
        const std::size_t b = this->grid_.box_index(c, r);
        std::uint32_t& live = live_[b];
        for (std::uint32_t k = start[b]; k < start[b] + live;) {
          const double x = p[k].x, y = p[k].y;
          if (x >= x_lo && x <= x_hi && y >= y_lo && y <= y_hi) {  // false for NaN: evicted
            ++k;
            continue;
          }
          const std::uint32_t last = start[b] + --live;  // the last live slot; k is examined again
          std::swap(p[k], p[last]);
          std::swap(id[k], id[last]);
          queue_.push_back(last);
          ++evictions_;
        }
      }
    }
  }

  // Every pair with an evicted particle in it, once: each box checks the whole list against its live
  // particles (the report's "a box ... would also check all particles in the eviction queue"), then the
  // list against itself.
  template <class Pair>
  void visit_list_pairs(Pair&& pair) const {
    if (queue_.empty() || fault_ == EvictFault::skip_queue) return;
    const std::uint32_t* start = this->current_.box_start.data();
    for (std::size_t b = 0; b < live_.size(); ++b)
      for (std::uint32_t k = start[b], end = start[b] + live_[b]; k < end; ++k)
        for (std::uint32_t e : queue_) pair(k, e);
    for (std::size_t a = 0; a < queue_.size(); ++a)
      for (std::size_t z = a + 1; z < queue_.size(); ++z) pair(queue_[a], queue_[z]);
  }

  int every_;
  EvictFault fault_;
  std::vector<double> column_lo_, column_hi_, row_lo_, row_hi_;
  std::vector<std::uint32_t> live_;   // per box: its particles still within reach, the first slots of the box
  std::vector<std::uint32_t> queue_;  // the eviction list: slots of the particles evicted since the re-grid
  int steps_since_regrid_ = 0;
  long long force_passes_ = 0, regrids_ = 0, evictions_ = 0;
  double listed_total_ = 0;  // the list's length summed over force passes
};

}  // namespace sph
