// The MPI rung's constructor over a chosen set of ranks (variants/mpi.cpp): the registry's factory gives it
// one rank in-process (OneRank); sph-mpi (variants/mpi_main.cpp) gives it MPI_COMM_WORLD.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "variants/mpi/ranks.hpp"
#include "common/simulation.hpp"

namespace sph {

/// A slab rebalances when its particle count passes this multiple of the mean (the report's LoadBal
/// repartitions every step; between list rebuilds the slabs cannot change, so this is checked at each rebuild).
inline constexpr double kSlabRebalanceImbalance = 1.1;

/// fixed_edges: empty to balance the slabs by particle count; else the x of each edge between rank q and q + 1
/// (ranks - 1 values, nondecreasing in [0, 1]; a slab may be empty), never rebalanced (sph-mpi --slabs).
std::unique_ptr<Simulation<float>> make_slab_rung(const RungConfig& config, Ranks& ranks,
                                                  std::vector<double> fixed_edges = {});

/// Parses --slabs' value for `ranks` ranks; throws BadInput saying what is wrong.
std::vector<double> parse_slab_edges(const std::string& text, int ranks);

}  // namespace sph
