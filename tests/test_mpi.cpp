// The MPI rung in-process, on one rank (no MPI library; variants/mpi/ranks.hpp's OneRank): IdOrder's bits, the state
// round trip, its --slabs parser. Its runs at 1-4 ranks under mpirun are tests/mpi_ranks.sh.
#include <gtest/gtest.h>

#include <cstring>

#include "support.hpp"
#include "variants/mpi.hpp"

namespace sph::test {
namespace {

TEST(SlabEdges, OneNondecreasingEdgePerPairOfNeighbouringRanks) {
  EXPECT_EQ(parse_slab_edges("0.3,0.3,0.6", 4), (std::vector<double>{0.3, 0.3, 0.6}));
  EXPECT_EQ(parse_slab_edges("0,1", 3), (std::vector<double>{0, 1}));
  EXPECT_TRUE(parse_slab_edges("", 1).empty());
}

TEST(SlabEdges, RefusesWhatDoesNotCutTheSquareIntoOneSlabPerRank) {
  const std::vector<std::pair<std::string, int>> bad = {{"0.5,0.4,0.9", 4}, {"0.5", 4}, {"0.2,x,0.9", 4}, {"1.5", 2},
                                                        {"-0.1", 2},        {"", 2},    {"0.5", 1},       {"0.5,", 2},
                                                        {",0.5", 2},        {"nan", 2}, {"0.5 ", 2}};
  for (const auto& [text, ranks] : bad) EXPECT_THROW(parse_slab_edges(text, ranks), BadInput) << text << " " << ranks;
}

TEST(MpiRung, OneRankInProcessWritesIdOrdersBits) {
  Params p;
  p.h = 0.02f;
  p.dt = 1e-4f;
  auto twin = make_rung<float>(rung_entry("idorder"), p);
  auto mpi = make_rung<float>(rung_entry("mpi"), p);
  const ParticleState<float> start = initial_state<float>(p);
  twin->load(start);
  mpi->load(start);
  PhaseTimes times;
  std::vector<float> a, b;
  for (int step = 0; step < 800; ++step) {  // 0.08 s: the column starts to fall, lists are rebuilt
    ASSERT_FALSE(timed_step(*twin, step == 0, p.dt, times));
    ASSERT_FALSE(timed_step(*mpi, step == 0, p.dt, times));
  }
  twin->positions(a);
  mpi->positions(b);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(float)), 0);
  EXPECT_GT(mpi->counters().at("rebuilds_total"), 10);
  EXPECT_EQ(mpi->counters().at("rebuilds_total"), twin->counters().at("rebuilds_total"));
  // And the comparison can fail: SimdPar, lists in memory order, does not give these bits.
  auto other = make_rung<float>(rung_entry("simdpar"), p);
  other->load(start);
  for (int step = 0; step < 800; ++step) ASSERT_FALSE(timed_step(*other, step == 0, p.dt, times));
  other->positions(a);
  EXPECT_NE(std::memcmp(a.data(), b.data(), a.size() * sizeof(float)), 0);
}

TEST(MpiRung, StoreGivesBackTheLoadedStateInOriginalOrder) {
  Params p;
  p.h = 0.02f;
  const ParticleState<float> start = fallen_dam<float>(p, 500);
  auto mpi = make_rung<float>(rung_entry("mpi"), p);
  mpi->load(start);
  ParticleState<float> back;
  mpi->store(back);
  ASSERT_EQ(back.n, start.n);
  EXPECT_EQ(back.x, start.x);
  EXPECT_EQ(back.v, start.v);
  EXPECT_EQ(back.vh, start.vh);
  EXPECT_EQ(back.rho, start.rho);
  const Counters counters = mpi->counters();
  EXPECT_EQ(counters.at("ranks"), 1);
  EXPECT_EQ(counters.at("ghosts"), 0);
  EXPECT_EQ(counters.at("first_column_0"), 0);
}

}  // namespace
}  // namespace sph::test
