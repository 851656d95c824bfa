// The MPI rung's decomposition (variants/mpi.cpp): the unit square cut into slabs of whole columns of the list grid
// (boxes of side R = h (1 + skin)), one slab per rank, balanced by particle count with the report's partitionJobs
// (variants/loadbal.hpp, across ranks instead of threads), or at edges the user fixed (sph-mpi --slabs). Every rank
// computes the same slabs from the same column counts, so no rank tells another where the edges are.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <string>
#include <vector>

#include "common/params.hpp"
#include "variants/lists/boxes.hpp"
#include "variants/loadbal.hpp"

namespace sph {

/// A slab rebalances when its particle count passes this multiple of the mean (the report's LoadBal
/// repartitions every step; between list rebuilds the slabs cannot change, so this is checked at each rebuild).
inline constexpr double kSlabRebalanceImbalance = 1.1;

class Slabs {
 public:
  /// fixed_edges: empty to balance by particle count; else the x of each edge between rank q and q + 1.
  Slabs(const BoxRanks& boxes, int ranks, std::vector<double> fixed_edges)
      : boxes_(boxes), ranks_(ranks), fixed_edges_(std::move(fixed_edges)) {}

  /// Slabs from the particle count of every column; counted as a repartition when they move.
  void plan(const std::vector<long long>& counts) {
    std::vector<std::size_t> column_count(counts.size());
    for (std::size_t c = 0; c < counts.size(); ++c) column_count[c] = static_cast<std::size_t>(counts[c]);
    std::vector<int> first;
    if (fixed_edges_.empty()) {
      first = partition_jobs(column_count, ranks_);
    } else {  // the edges the user fixed: the column an edge falls in starts the next slab
      first.push_back(0);
      for (const double x : fixed_edges_)
        first.push_back(x >= 1 ? boxes_.columns() : boxes_.column_of(static_cast<float>(x)));
      first.push_back(boxes_.columns());
    }
    if (first == first_column_) return;
    first_column_ = std::move(first);
    owner_.assign(counts.size(), 0);
    for (int q = 0; q < ranks_; ++q)
      for (int c = first_column_[q]; c < first_column_[q + 1]; ++c) owner_[static_cast<std::size_t>(c)] = q;
    ++repartitions_;
  }

  /// Re-plans when the slabs are balanced by count and the most loaded one passes kSlabRebalanceImbalance.
  void rebalance(const std::vector<long long>& counts) {
    if (fixed_edges_.empty() && imbalance(counts) > kSlabRebalanceImbalance) plan(counts);
  }

  /// The most particles a slab holds over the mean, from the column counts.
  [[nodiscard]] double imbalance(const std::vector<long long>& counts) const {
    long long most = 0, total = 0;
    for (int q = 0; q < ranks_; ++q) {
      long long load = 0;
      for (int c = first_column_[q]; c < first_column_[q + 1]; ++c) load += counts[static_cast<std::size_t>(c)];
      most = std::max(most, load), total += load;
    }
    return total > 0 ? static_cast<double>(most) * ranks_ / static_cast<double>(total) : 1.0;
  }

  [[nodiscard]] std::size_t column_of(float x) const { return static_cast<std::size_t>(boxes_.column_of(x)); }
  [[nodiscard]] std::size_t columns() const { return static_cast<std::size_t>(boxes_.columns()); }
  /// The rank that owns column c, and the one that owns the column of x.
  [[nodiscard]] int owner(std::size_t c) const { return owner_[c]; }
  [[nodiscard]] int owner_of(float x) const { return owner_[column_of(x)]; }
  /// ranks + 1 slab boundaries (list-grid columns): rank q owns [first_columns()[q], first_columns()[q + 1]).
  [[nodiscard]] const std::vector<int>& first_columns() const { return first_column_; }
  [[nodiscard]] long long repartitions() const { return repartitions_; }

 private:
  const BoxRanks& boxes_;
  int ranks_;
  std::vector<double> fixed_edges_;  // --slabs, or empty: balanced by particle count
  std::vector<int> first_column_;
  std::vector<int> owner_;  // column -> rank
  long long repartitions_ = 0;
};

/// Parses --slabs' value for `ranks` ranks; throws BadInput saying what is wrong.
inline std::vector<double> parse_slab_edges(const std::string& text, int ranks) {
  const std::string expect = "--slabs takes " + std::to_string(ranks - 1) +
                             " comma-separated x values in [0, 1], nondecreasing, one per edge between " +
                             std::to_string(ranks) + " ranks";
  std::vector<double> edges;
  std::size_t at = 0;
  while (ranks > 1 && at <= text.size()) {
    const std::size_t comma = std::min(text.find(',', at), text.size());
    const std::string item = text.substr(at, comma - at);
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size() || !(x >= 0 && x <= 1) ||
        (!edges.empty() && x < edges.back()))
      throw BadInput(expect + "; got '" + text + "'");
    edges.push_back(x);
    at = comma + 1;
  }
  if (static_cast<int>(edges.size()) != ranks - 1 || (ranks == 1 && !text.empty()))
    throw BadInput(expect + "; got '" + text + "'");
  return edges;
}

}  // namespace sph
