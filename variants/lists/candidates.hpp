// The list family's candidate pass (variants/lists/): for every particle, the slots of the 3 x 3 boxes around its
// own that lie closer than R, appended to a buffer per chunk of particles as one run per particle. A list layout
// (CSR, variants/lists/csr.hpp; sliced ELLPACK, variants/lists/sell.hpp) then copies the runs into place. Two tests
// fill the same runs: the scalar one (SoA, Gather) and the vector one (SIMD and after: a box's candidates copied
// once into one contiguous stream, then tested a vector at a time). Exec is the rung's execution policy
// (variants/lists/serial.hpp, variants/simdpar.hpp).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "common/timer.hpp"
#include "variants/lists/boxes.hpp"
#include "variants/lists/particles.hpp"
#include "variants/lists/simd_kernels.hpp"

namespace sph {

/// What a Traversal is given to build its lists: the sorted particles, each one's box (column, row), the
/// box starts in rank order, and the list radius squared.
struct ListBuildInput {
  const SoaParticles& particles;
  const BoxRanks& boxes;
  const std::vector<std::uint32_t>& box_start;  // box b's first slot (rank order)
  const std::vector<std::int32_t>& column;
  const std::vector<std::int32_t>& row;
  float r2_list;
  // Where each box's slots end; null: where the next box's start (the slots are sorted by box). A rung whose boxes do
  // not tile the slots in rank order (the MPI rung: own boxes, then its ghosts' boxes) gives both ends.
  const std::vector<std::uint32_t>* box_end = nullptr;

  [[nodiscard]] std::uint32_t end_of(std::uint32_t b) const { return box_end ? (*box_end)[b] : box_start[b + 1]; }
};

/// Calls visit(b) for each of the (up to) 3 x 3 boxes around slot s's box, in a fixed order.
template <class Visit>
inline void for_each_candidate_box(const ListBuildInput& in, std::size_t s, Visit&& visit) {
  const int c = in.column[s], r = in.row[s], top = in.boxes.columns() - 1;
  for (int cc = std::max(0, c - 1); cc <= std::min(top, c + 1); ++cc)
    for (int rr = std::max(0, r - 1); rr <= std::min(top, r + 1); ++rr) visit(in.boxes.rank(cc, rr));
}

/// One pass over every particle's candidates (for_each_candidate_box's slots): each chunk of particles appends the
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
  template <class Exec, class Keep>
  void collect(const ListBuildInput& in, std::size_t chunk_size, Keep&& keep,
               typename Exec::Partition* split = nullptr) {
    const float* x = in.particles.x.data();
    const float* y = in.particles.y.data();
    walk_boxes<Exec>(
        in, chunk_size, split,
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
  /// time (variants/lists/simd_kernels.hpp, simd_select_near): no short inner loops, whose exits the scalar build
  /// mispredicts several times a particle.
  template <class Exec>
  void collect_full_vectorised(const ListBuildInput& in, std::size_t chunk_size,
                               typename Exec::Partition* split = nullptr) {
    walk_boxes<Exec>(
        in, chunk_size, split,
        [&](const CandidateRanges& c, std::size_t s, std::size_t box_end, std::uint32_t* out, std::size_t used) {
          thread_local std::vector<float> cx, cy;
          thread_local std::vector<std::uint32_t> slot;
          const std::size_t room = c.candidates + 2 * kSimdGroup;
          if (cx.size() < room) cx.resize(2 * room), cy.resize(2 * room), slot.resize(2 * room);
          return simd_select_near(c, in.particles.x.data(), in.particles.y.data(), in.particles.local(), s, box_end,
                                  in.r2_list, cx.data(), cy.data(), slot.data(), out, used, local_start.data(),
                                  length.data());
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
  // The scaffolding both tests share: the chunks (on a team: each thread a block, following `split` when given, which
  // is charged each thread's time in its chunks), each chunk's buffer, and per box of consecutive slots its candidate
  // ranges; per_box(ranges, first slot, end slot, buffer, used) appends the box's runs and returns the new end of the
  // buffer's used part.
  template <class Exec, class PerBox>
  void walk_boxes(const ListBuildInput& in, std::size_t chunk_size, typename Exec::Partition* split, PerBox&& per_box) {
    const std::size_t n = in.particles.n;
    chunk = chunk_size;
    buffers.resize((n + chunk - 1) / chunk);
    local_start.resize(n);
    length.resize(in.particles.padded());  // every real particle's is written below; the padding's are 0
    std::fill(length.begin() + static_cast<std::ptrdiff_t>(n), length.end(), 0);
    lowest.resize(in.particles.padded() / kSimdGroup);
    highest.resize(lowest.size());
    Exec::region(Exec::team(), [&] {
      double busy = 0;  // this thread's time in its chunks, for the partition (the barrier's wait excluded)
      const bool followed = Exec::for_chunks(
          n, chunk,
          [&](std::size_t lo, std::size_t hi) {
            const WallClock::time_point start = WallClock::now();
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
                const std::uint32_t first = in.box_start[b], last = in.end_of(b);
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
            busy += seconds_since(start);
          },
          split);
      if (followed) split->charge(Exec::thread(), busy);
    });
  }
};

}  // namespace sph
