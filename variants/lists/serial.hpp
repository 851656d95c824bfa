// The list family's execution policy for one core (SoA, Gather, SIMD): every pass in order on the calling thread.
// The family's passes are written once against a policy's few operations (a region of a team, its barriers, each
// thread's share of the particles, chunks of a range); this one has no OpenMP in it, so a serial rung compiles no
// parallel path. SimdPar's policy, Threads (variants/simdpar.hpp), runs the same passes on every core.
#pragma once

#include <cstddef>

#include "variants/lists/counting_sort.hpp"

namespace sph {

/// A serial rung's partition of the particles: one range, [0, particles).
class WholeRange {
 public:
  void prepare(std::size_t particles, int) { particles_ = particles; }
  void rebalance() {}
  [[nodiscard]] int threads() const { return 1; }
  [[nodiscard]] std::size_t begin(int) const { return 0; }
  [[nodiscard]] std::size_t end(int) const { return particles_; }
  void charge(int, double) {}

 private:
  std::size_t particles_ = 0;
};

struct Serial {
  using Partition = WholeRange;
  using Sort = CountingSort;  // the rebuild's stable counting sort by box (variants/lists/counting_sort.hpp)

  /// Threads a pass runs on, and the calling thread's number in its team.
  [[nodiscard]] static int team() { return 1; }
  [[nodiscard]] static int thread() { return 0; }
  /// Runs body() on a team of `threads` (here: once, on this thread).
  template <class Body>
  static void region(int /*threads*/, Body&& body) {
    body();
  }
  static void barrier() {}
  /// f() on one thread of the team, the others waiting at its end (single) or not (master).
  template <class F>
  static void single(F&& f) {
    f();
  }
  template <class F>
  static void master(F&& f) {
    f();
  }
  /// f() by one thread at a time.
  template <class F>
  static void critical(F&& f) {
    f();
  }
  /// body(begin, end) over the calling thread's range of the partition.
  template <class Body>
  static void for_my_share(Partition& partition, Body&& body) {
    body(partition.begin(0), partition.end(0));
  }
  /// body(begin, end) over [0, n) in chunks of `chunk`, in order. Returns whether the chunks followed `split`
  /// (never: there is nothing to charge a serial partition).
  template <class Body>
  static bool for_chunks(std::size_t n, std::size_t chunk, Body&& body, const Partition* /*split*/ = nullptr) {
    for (std::size_t lo = 0; lo < n; lo += chunk) body(lo, lo + chunk < n ? lo + chunk : n);
    return false;
  }
};

}  // namespace sph
