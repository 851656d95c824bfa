// LoadBal's work partition (report VIII-B, Code Block 6), in a header so the tests can call it.
#pragma once

#include <omp.h>

#include <cstddef>
#include <vector>

namespace sph {

/// partitionJobs: contiguous column ranges with about n / p particles each. Returns p + 1 column
/// boundaries: thread t gets columns [first[t], first[t+1]).
/// As Code Block 6: assign columns to a thread until it has at least its share; give the last column back
/// if the share was closer without it; then recompute the share from the particles and threads left
/// (Eq. 3: without that, the rounding of every earlier thread would pile up on the last one).
/// Two guards the report's code lacks: the give-back test reads columnCount[columnIndex - 1], which is out
/// of bounds when a thread took no column (share 0, e.g. fewer particles than threads), and its unsigned
/// difference threadSum - particlesPerThread wraps when the columns ran out below the share. Signed
/// arithmetic and a columnIndex > 0 test keep the report's intent in both cases.
inline std::vector<int> partition_jobs(const std::vector<std::size_t>& column_count, int threads) {
  const int columns = static_cast<int>(column_count.size());
  long long num_particles = 0;
  for (std::size_t c : column_count) num_particles += static_cast<long long>(c);
  std::vector<int> first(static_cast<std::size_t>(threads) + 1, 0);
  long long particles_per_thread = num_particles / threads;
  long long particles_left = num_particles;
  long long thread_sum = 0;
  int column_index = 0;
  for (int t = 1; t < threads; ++t) {
    while (thread_sum < particles_per_thread && column_index < columns)
      thread_sum += static_cast<long long>(column_count[column_index++]);
    if (column_index > first[t - 1] &&
        (thread_sum - particles_per_thread) > static_cast<long long>(column_count[column_index - 1] / 2))
      thread_sum -= static_cast<long long>(column_count[--column_index]);
    first[t] = column_index;  // the report stores columnIndex * numGridRows, a box index
    particles_left -= thread_sum;
    particles_per_thread = particles_left / (threads - t);
    thread_sum = 0;
  }
  first[threads] = columns;
  return first;
}

/// Fig. 8d: each thread works on its own contiguous column range, even columns then odd, with an explicit
/// barrier after each phase (the pragma schedules get theirs from omp for).
struct BalancedColumnRanges {
  static constexpr bool kNeedsColumnCounts = true;
  std::vector<int> first;  // threads + 1 column boundaries, from the last plan

  /// Column c's weight in the plan: its particle count (partitionJobs' columnCount).
  template <class Layout, class Grid>
  static std::size_t column_weight(const Layout& layout, const Grid& grid, int c) {
    return layout.column_count(grid, c);
  }

  void plan(const std::vector<std::size_t>& column_count, int threads) {
    first = partition_jobs(column_count, threads);
  }

  template <class F>
  void for_parity(int parity, int columns, F&& f) const {
    for_range(columns, f, [parity](int c) { return (c & 1) == parity; });
  }
  template <class F>
  void for_all(int columns, F&& f) const {
    for_range(columns, f, [](int) { return true; });
  }

 private:
  template <class F, class Keep>
  void for_range(int columns, F&& f, Keep&& keep) const {
    const int team = omp_get_num_threads();
    if (team + 1 != static_cast<int>(first.size())) {
      // The region got a different team than planned for (OMP_DYNAMIC): fall back to contiguous blocks.
#pragma omp for schedule(static)
      for (int c = 0; c < columns; ++c)
        if (keep(c)) f(c);
      return;
    }
    const int t = omp_get_thread_num();
    for (int c = first[t]; c < first[t + 1]; ++c)
      if (keep(c)) f(c);
#pragma omp barrier
  }
};

}  // namespace sph
