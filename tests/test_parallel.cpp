// The parallel ladder: agreement with Naive at 1-4 threads, reproducibility (and independence of the
// thread count, which the phase order guarantees), degenerate partitions, and LoadBal's partitionJobs.
#include <gtest/gtest.h>
#include <omp.h>

#include <numeric>

#include "common/scene.hpp"
#include "common/validate.hpp"
#include "support.hpp"
#include "variants/loadbal.hpp"

namespace sph::test {
namespace {

std::vector<std::string> parallel_idents() {
  std::vector<std::string> idents;
  for (const RungEntry& entry : rungs_of(Model::starter))
    if (entry.info->kind == RungKind::parallel) idents.push_back(entry.info->ident);
  return idents;
}

class Parallel : public ::testing::TestWithParam<std::string> {
 protected:
  [[nodiscard]] const RungEntry& entry() const { return rung_entry(GetParam()); }
};

TEST_P(Parallel, SameStateMatchesNaiveAtOneToFourThreads) {
  const ThreadCount threads;
  Params p;
  const ParticleState<float> fallen = fallen_dam<float>(p);
  Params fine;
  fine.h = 0.01f;
  const ParticleState<float> lattice = initial_state<float>(fine);
  for (int t = 1; t <= 4; ++t) {
    threads.set(t);
    auto sim = make_rung<float>(entry(), p);
    const SameStateErrors e = gated_state_errors(entry().info->gate, *sim, fallen, p);
    EXPECT_TRUE(e.pass()) << t << " threads, fallen dam: " << e.describe();
    auto fine_sim = make_rung<float>(entry(), fine);
    const SameStateErrors f = gated_state_errors(entry().info->gate, *fine_sim, lattice, fine);
    EXPECT_TRUE(f.pass()) << t << " threads, lattice h = 0.01: " << f.describe();
  }
}

TEST_P(Parallel, OutputIsReproducibleAndIndependentOfTheThreadCount) {
  // 20 frames (1901 steps): a reordered sum shows as ~1e-3 position differences by frame 10
  // (docs/physics.md: facts used for validation), so any dependence on the thread count would change the bits long
  // before frame 20. 3 and 4 threads oversubscribe this 2-core machine; they must still give the same bits.
  TempDir dir;
  std::string first_sha;
  for (int t : {2, 2, 1, 3, 4}) {
    const std::string out = dir.file("t" + std::to_string(t) + ".out");
    const CommandResult r =
        run_command(bin("sph-" + GetParam()) + " -F 20 --threads " + std::to_string(t) + " -o " + out);
    ASSERT_EQ(r.exit_status, 0) << r.output;
    const std::string sha = sha256_of(out);
    if (first_sha.empty()) first_sha = sha;
    EXPECT_EQ(sha, first_sha) << t << " threads gave other bits than 2 threads";
  }
}

TEST(ParallelLadder, EveryParallelRungGivesTheSameBits) {
  // All of the report's parallel rungs (and ParBin) fix the same summation order (variants/parallel_rung.hpp):
  // padding and scheduling move data and work, not arithmetic. Rungs with the f64 gate change the
  // arithmetic itself, so they are held to their own thread-count independence above instead.
  TempDir dir;
  std::string first_sha, first;
  for (const std::string& ident : parallel_idents()) {
    if (find_rung(ident).gate != Gate::naive) continue;
    const std::string out = dir.file(ident + ".out");
    ASSERT_EQ(run_command(bin("sph-" + ident) + " -F 50 --threads 2 -o " + out).exit_status, 0);
    if (first_sha.empty()) first_sha = sha256_of(out), first = ident;
    EXPECT_EQ(sha256_of(out), first_sha) << ident << " differs from " << first;
  }
}

TEST_P(Parallel, MoreThreadsThanColumnsAndAllParticlesInOneColumn) {
  const ThreadCount threads;
  threads.set(4);
  // h = 0.6: the grid is one column (one box); three of the four threads get nothing.
  Params wide;
  wide.h = 0.6f;
  const ParticleState<float> lattice = initial_state<float>(wide);
  auto sim = make_rung<float>(entry(), wide);
  EXPECT_TRUE(gated_state_errors(entry().info->gate, *sim, lattice, wide).pass());

  // h = 0.05 (19 columns), every particle inside column 5.
  Params p;
  ParticleState<float> column = fallen_dam<float>(p, 10);
  for (std::size_t i = 0; i < column.n; ++i) column.x[2 * i] = 5.2f / 19 + 0.5f * (column.x[2 * i] / 0.55f) / 19;
  auto packed = make_rung<float>(entry(), p);
  EXPECT_TRUE(gated_state_errors(entry().info->gate, *packed, column, p).pass());
  PhaseTimes times;
  for (int s = 0; s < 5; ++s) {
    packed->compute_forces(times);
    packed->integrate(false, p.dt, times);
  }
  EXPECT_FALSE(packed->check());
}

INSTANTIATE_TEST_SUITE_P(Registry, Parallel, ::testing::ValuesIn(parallel_idents()), rung_param_name);

// ---- LoadBal's partitionJobs (Code Block 6) ---------------------------------------------------------

std::size_t range_sum(const std::vector<std::size_t>& counts, int from, int to) {
  return std::accumulate(counts.begin() + from, counts.begin() + to, std::size_t{0});
}

TEST(PartitionJobs, SplitsUniformColumnsEvenly) {
  const std::vector<std::size_t> counts(8, 10);
  EXPECT_EQ(partition_jobs(counts, 2), (std::vector<int>{0, 4, 8}));
  EXPECT_EQ(partition_jobs(counts, 4), (std::vector<int>{0, 2, 4, 6, 8}));
  EXPECT_EQ(partition_jobs(counts, 1), (std::vector<int>{0, 8}));
}

TEST(PartitionJobs, GivesBackTheLastColumnWhenTheShareWasCloserWithoutIt) {
  // Share 105 / 2 = 52: columns 0-2 make 45, column 3 brings 105, 53 over; 53 > 60 / 2: it goes back.
  EXPECT_EQ(partition_jobs({20, 20, 5, 60, 0, 0, 0, 0, 0, 0}, 2), (std::vector<int>{0, 3, 10}));
  // Share 50: 40, then 55 with column 1 (15); 5 over is <= 15 / 2: keep it.
  EXPECT_EQ(partition_jobs({40, 15, 45}, 2), (std::vector<int>{0, 2, 3}));
}

TEST(PartitionJobs, RecomputesTheShareAfterEachThread) {
  // 4 threads, 100 particles: share 25. Thread 0 takes 30 (one column); the share for the other three
  // is recomputed as 70 / 3 = 23, not kept at 25 (Eq. 3).
  const std::vector<std::size_t> counts = {30, 10, 10, 10, 10, 10, 10, 10};
  const std::vector<int> first = partition_jobs(counts, 4);
  ASSERT_EQ(first.size(), 5u);
  EXPECT_EQ(first[1], 1);
  EXPECT_EQ(range_sum(counts, first[1], first[2]), 20u);  // 23: 20 is closer than 30
  EXPECT_EQ(first[4], 8);
}

TEST(PartitionJobs, AllParticlesInOneColumnLeavesOtherThreadsEmpty) {
  std::vector<std::size_t> counts(19, 0);
  counts[5] = 169;
  const std::vector<int> first = partition_jobs(counts, 4);
  ASSERT_EQ(first.size(), 5u);
  EXPECT_EQ(first.front(), 0);
  EXPECT_EQ(first.back(), 19);
  for (std::size_t t = 0; t + 1 < first.size(); ++t) EXPECT_LE(first[t], first[t + 1]) << "ranges must not overlap";
  int owners = 0;
  for (std::size_t t = 0; t + 1 < first.size(); ++t) owners += first[t] <= 5 && 5 < first[t + 1];
  EXPECT_EQ(owners, 1);
}

TEST(PartitionJobs, FewerParticlesThanThreadsAndEmptyGrids) {
  // The report's code reads columnCount[-1] here (share 0, no column taken); ours must not.
  const std::vector<int> first = partition_jobs({0, 1, 0, 1}, 4);
  EXPECT_EQ(first.front(), 0);
  EXPECT_EQ(first.back(), 4);
  for (std::size_t t = 0; t + 1 < first.size(); ++t) EXPECT_LE(first[t], first[t + 1]);
  EXPECT_EQ(partition_jobs(std::vector<std::size_t>(5, 0), 3), (std::vector<int>{0, 0, 0, 5}));
}

}  // namespace
}  // namespace sph::test
