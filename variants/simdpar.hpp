// SimdPar's idea (variants/simdpar.cpp): the list family's passes on every core. Three pieces, each SimdPar's own:
//
// - AdaptivePartition: each thread's share of the step's passes, one contiguous range of particles per thread,
//   resized before each force pass in proportion to the rate each thread measured, so that a core that delivers less
//   (this VM's two cores differ, and which is slower changes: results/limit_cores.json) gets less and neither waits
//   for the other at the barrier; a fixed split of equal halves would be capped by the slower core.
// - Threads: the execution policy (the operations variants/lists/serial.hpp defines for one core) on an OpenMP team.
//   The rebuild's passes give each thread the chunks that start in its range of the same partition (for_chunks),
//   so that each core rebuilds what it last wrote, and the slower core less. The list build has a partition of its
//   own, charged by its candidate pass: its cost per particle is not the force pass's (on the force pass's ranges one
//   thread waited about 15% of the build for the other in a development run at 67,600).
// - ThreadedCountingSort: the rebuild's stable counting sort (variants/lists/counting_sort.hpp) on the team, with
//   per-thread histograms: the slots of the serial sort at any thread count.
//
// With full lists every pass writes only its own particles: no colouring, no atomics, and ranges and chunk
// boundaries change no result, so the same bits at 1, 2, 3 or 4 threads (tests/test_parallel.cpp).
#pragma once

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "variants/lists/boxes.hpp"
#include "variants/lists/counting_sort.hpp"
#include "variants/lists/particles.hpp"

namespace sph {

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

class ThreadedCountingSort;

/// The execution policy of SimdPar and its children: the family's passes on the threads of one OpenMP team.
struct Threads {
  using Partition = AdaptivePartition;
  using Sort = ThreadedCountingSort;

  [[nodiscard]] static int team() { return omp_get_max_threads(); }
  [[nodiscard]] static int thread() { return omp_get_thread_num(); }
  /// Runs body() on a team of `threads`. The operations below are called from inside it (orphaned directives bind
  /// to the enclosing region).
  template <class Body>
  static void region(int threads, Body&& body) {
#pragma omp parallel num_threads(threads)
    body();
  }
  static void barrier() {
#pragma omp barrier
  }
  template <class F>
  static void single(F&& f) {
#pragma omp single
    f();
  }
  template <class F>
  static void master(F&& f) {
#pragma omp master
    f();
  }
  template <class F>
  static void critical(F&& f) {
#pragma omp critical(sph_threads_critical)
    f();
  }

  /// Runs body(begin, end) over the calling thread's range of `partition` (inside a region of partition.threads()
  /// threads, or serially with one), timing it for the next rebalance.
  template <class Body>
  static void for_my_share(AdaptivePartition& partition, Body&& body) {
    const int t = partition.threads() > 1 ? omp_get_thread_num() : 0;
    const double start = omp_get_wtime();
    body(partition.begin(t), partition.end(t));
    partition.charge(t, omp_get_wtime() - start);
  }

  /// Runs body(begin, end) over [0, n) in chunks, on the threads of the enclosing region, each thread one contiguous
  /// block of chunks (the cores share no cache, so a thread should rebuild the particles it last wrote). The blocks
  /// follow `split`, the step's measured ranges, when it is given for this many threads (each thread the chunks that
  /// start in its range: a slower core rebuilds less, and the particles its step passes wrote); else they are equal
  /// (static). Ends with a barrier. Returns whether the blocks followed `split` (so a caller may charge it this
  /// thread's time).
  template <class Body>
  static bool for_chunks(std::size_t n, std::size_t chunk, Body&& body, const AdaptivePartition* split = nullptr) {
    const std::size_t chunks = (n + chunk - 1) / chunk;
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
    return false;
  }
};

/// The rebuild's stable counting sort on the team. Stable counting sort by box rank: each thread counts a contiguous
/// range of slots, into counts[box * threads + thread], then takes, in every box, the places after those of the
/// threads before it: the slots of a serial stable sort, at any thread count. The slots are still sorted from the
/// last build, so a thread's particles lie in a contiguous range of boxes: it zeroes, sums and numbers that range
/// itself (first touch and reuse on its own core; this VM's cores share no cache).
class ThreadedCountingSort {
 public:
  void sort(SoaParticles& p, const BoxRanks& box_ranks, AdaptivePartition& share, ForceOutputs outputs,
            std::size_t chunk) {
    const std::size_t n = p.n;
    const std::size_t boxes = box_ranks.boxes();
    slots_.column.resize(n);
    slots_.row.resize(n);
    slot_of_.resize(n);
    // Stable counting sort by box rank, on the threads: each counts a contiguous range of slots, into
    // counts[box * threads + thread], then takes, in every box, the places after those of the threads before it:
    // the slots of a serial stable sort, at any thread count. The slots are still sorted from the last build, so
    // a thread's particles lie in a contiguous range of boxes: it zeroes, sums and numbers that range itself
    // (first touch and reuse on its own core; this VM's cores share no cache).
    const int threads = omp_get_max_threads();
    const auto team = static_cast<std::size_t>(threads);
    // The sort and the permutation give each thread its range of the step's partition (measured rates): a slower
    // core rebuilds less, and mostly the particles its own step passes wrote. The list build follows its own.
    share.prepare(p.padded(), threads);
    const AdaptivePartition* split = &share;
    auto first_slot = [&](std::size_t t) { return std::min(n, share.begin(static_cast<int>(t))); };
    // Each slot's box rank, then the ids' permutation scratch: sized for the ids here, before the team starts, since
    // a permutation's scratch is sized by whichever thread comes first (permute's single) while others may still
    // read the ranks (the MPI rung's ids run past n, over the padding and the ghosts).
    std::vector<std::uint32_t>& rank = scratch_ids_;
    rank.resize(p.ids.size());
    box_counts_.resize(team * boxes);
    slots_.box_start.resize(boxes + 1);
    block_.assign(team + 1, 0);
    block_total_.assign(team, 0);
    rank_low_.assign(team, static_cast<std::uint32_t>(boxes));
    rank_high_.assign(team, 0);
#pragma omp parallel num_threads(threads)
    {
      const auto t = static_cast<std::size_t>(omp_get_thread_num());
      const std::size_t lo = first_slot(t), hi = std::min(n, share.end(static_cast<int>(t)));
      std::uint32_t low = static_cast<std::uint32_t>(boxes), high = 0;
      for (std::size_t s = lo; s < hi; ++s) {
        rank[s] = box_ranks.rank(box_ranks.column_of(p.x[s]), box_ranks.column_of(p.y[s]));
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
      // (slots_.box_start[first, last) = value, this thread's equal share of it).
      const auto fill_share = [&](std::size_t first, std::size_t last, std::uint32_t value) {
        const std::size_t count = last - first;
        std::fill(slots_.box_start.begin() + static_cast<std::ptrdiff_t>(first + count * t / team),
                  slots_.box_start.begin() + static_cast<std::ptrdiff_t>(first + count * (t + 1) / team), value);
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
        slots_.box_start[b] = running;
        for (std::size_t u = 0; u < team; ++u) running += std::exchange(box_counts_[b * team + u], running);
      }
#pragma omp barrier
      for (std::size_t s = lo; s < hi; ++s) slot_of_[s] = box_counts_[rank[s] * team + t]++;
      // The permutation, in the same region (each permute starts with a barrier): each stream scattered to its new
      // slots, then the build positions copied and each slot's box taken from its new position (the values the
      // sort ranked it by; cheaper than permuting them too).
      permute(p.ids, scratch_ids_, n, chunk, share);  // rank's storage: its size is already the ids'; every slot_of_
                                                      // is taken before the chunks' barrier inside
      for (std::vector<float>* field : p.carried()) permute(*field, scratch_, n, chunk, share);
      if (outputs == ForceOutputs::sorted)
        for (std::vector<float>* field : p.force_outputs()) permute(*field, scratch_, n, chunk, share);
      Threads::for_chunks(
          n, chunk,
          [&](std::size_t first, std::size_t end) {
            for (std::size_t s = first; s < end; ++s) {
              p.x0[s] = p.x[s], p.y0[s] = p.y[s];
              slots_.column[s] = box_ranks.column_of(p.x[s]), slots_.row[s] = box_ranks.column_of(p.y[s]);
            }
          },
          split);
    }
  }

  [[nodiscard]] const BoxSlots& slots() const { return slots_; }
  [[nodiscard]] std::size_t bytes() const {
    return scratch_.capacity() * sizeof(float) +
           (scratch_ids_.capacity() + slots_.box_start.capacity() + slot_of_.capacity() + box_counts_.capacity()) *
               sizeof(std::uint32_t) +
           (slots_.column.capacity() + slots_.row.capacity()) * sizeof(std::int32_t);
  }

 private:
  // field[slot_of[s]] = field[s] for the n real particles, through a scratch array (padding copied), on the
  // threads of the enclosing region.
  template <class T>
  void permute(std::vector<T>& field, std::vector<T>& scratch, std::size_t n, std::size_t chunk,
               const AdaptivePartition& share) {
#pragma omp single
    scratch.resize(field.size());
    Threads::for_chunks(
        n, chunk,
        [&](std::size_t lo, std::size_t hi) {
          for (std::size_t s = lo; s < hi; ++s) scratch[slot_of_[s]] = field[s];
        },
        &share);
#pragma omp single
    {
      std::copy(field.begin() + static_cast<std::ptrdiff_t>(n), field.end(),
                scratch.begin() + static_cast<std::ptrdiff_t>(n));
      field.swap(scratch);
    }
  }

  BoxSlots slots_;
  std::vector<float> scratch_;
  std::vector<std::uint32_t> scratch_ids_, slot_of_;
  std::vector<std::uint32_t> box_counts_;            // the sort's histograms: box x thread
  std::vector<std::uint32_t> block_, block_total_;   // the sort's box range per thread, and its count
  std::vector<std::uint32_t> rank_low_, rank_high_;  // the lowest and highest box rank of each thread's particles
};

}  // namespace sph
