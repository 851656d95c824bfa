// PadBox (report section VII-C): boxes, not particles, padded to cache-line boundaries.
//
// Delta against Static (PadBox is PadPart's alternative, not its successor): particles stay 36-byte
// particle_t records, contiguous within a box, but every box starts on a 64-byte boundary of one aligned
// buffer, found through a table of box head pointers (PaddedBoxLayout below), so adjoining boxes owned by
// different threads never share a line (leapfrog has no barrier between columns).
// The cost the report names: the pointer table and the offset computation when rebinning, and pointer
// arithmetic that can no longer run across box boundaries.
//
// Report: no gain at 4225 particles, worse from 4 threads (Fig. 7); dropped in favour of PadPart.
// Expect: close to Static; the rebin is a little slower (two passes and a gather).
// Measured: docs/ladder.md's tables (results/sweep.csv, make sweep).

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <utility>
#include <vector>

#include "variants/parallel_rung.hpp"

namespace sph {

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

  /// Bins particles given in storage order as reshuffle() would have (a restart: ParallelNoState::resume).
  void rebin_in_order(const GridGeometry& grid, const std::vector<P>& particles,
                      const std::vector<std::uint32_t>& ids) {
    fill_boxes(
        grid, current_, particles.size(), [&](std::size_t i) { return grid.box_of(particles[i].x, particles[i].y); },
        [&](P& p, std::uint32_t& id, std::size_t i) {
          p = particles[i];
          id = ids[i];
        });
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

template <class Real>
using PadBox = ParallelNoState<Real, PaddedBoxLayout<Particle<Real>>, StripedColumns>;

}  // namespace sph

SPH_RUNG_FLOAT_AND_DOUBLE(padbox, sph::PadBox)
