// The MPI rung's constructor over a chosen set of ranks (variants/mpi.cpp): the registry's factory gives it
// one rank in-process (OneRank); sph-mpi (variants/mpi_main.cpp) gives it MPI_COMM_WORLD.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "common/simulation.hpp"
#include "variants/mpi/ranks.hpp"
#include "variants/mpi/slabs.hpp"

namespace sph {

/// fixed_edges: empty to balance the slabs by particle count; else the x of each edge between rank q and q + 1
/// (ranks - 1 values, nondecreasing in [0, 1]; a slab may be empty), never rebalanced (sph-mpi --slabs).
std::unique_ptr<Simulation<float>> make_slab_rung(const RungConfig& config, Ranks& ranks,
                                                  std::vector<double> fixed_edges = {});

}  // namespace sph
