// KdTree (after the report: section IX, "flexible partitioning ... boxes of varying size"): NoState with the
// grid of h-boxes replaced by the leaves of a k-d tree rebuilt from the particles at every step.
//
// Delta against NoState: instead of the counting sort into a fixed grid, every step builds a k-d tree over
// the particles (variants/kdtree.hpp): recursive median splits along the longer side of each node's bounding
// box, down to leaves of at most L = --leaf-size particles (between about L / 2 and L each, whatever the
// distribution). The particles are stored contiguously leaf by leaf in the tree's depth-first order (NoState's
// two swapped particle arrays, the leaves as its boxes), each leaf's rectangle is the bounding box of its
// particles, and each leaf meets the leaves of higher index whose rectangles come within h + 1e-6 of its own
// (one pruned descent of the tree per leaf). The pair loops are NoState's half-shell with leaves for boxes:
// pairs inside a leaf (i < j), then with each higher neighbour leaf, each pair once, updating both, through
// the shared kernels (variants/grids/box_pairs.hpp). A k-d tree rather than a quadtree: a median split always halves
// the count, so crowded corners and coincident particles cannot make leaves overflow or the tree deep
// (variants/kdtree.hpp says more).
//
// What it costs: the tree is rebuilt from scratch every step, as NoState re-bins every step (the faithful
// version of section IX's idea, with no reuse between steps): O(n log(n / L)) for the splits (nth_element
// on every level) and a tree descent per leaf for its neighbours, against NoState's O(n + boxes) counting
// sort. What it can save: the 3x3 neighbourhood of h-boxes tests about 9 x 1.69 ~ 15 candidates per
// particle at the starter's spacing (about 4 of them within h); a leaf's rectangle hugs its particles, so
// empty space costs nothing (BBox's gain, everywhere and at every scale) and small leaves test fewer
// candidates (L = 1: only particles within h + 1e-6 of each other), at the price of more leaves to visit and
// more tree per particle. Large leaves test more candidates than the h-grid: a leaf's neighbours come whole.
// The candidates are counted (Simulation::candidate_pairs, not timed) beside the times in docs/future.md's
// kdtree table: no L above 1 tests fewer than the grid (L = 1: exactly the pairs within h + 1e-6).
//
// Leaf size default: 8, between the per-leaf overheads (tree nodes, neighbour lists, loop set-up) of small
// leaves and the candidates of large ones; make bench-kdtree times L = 2 to 32, and 8 is within the noise of
// the best, so it stays.
//
// Report: proposed, not built. Expect: slower than NoState on the dam, the binning several times dearer
// (a log factor and a data-dependent sort instead of one counting pass), the pair loops perhaps a little
// faster at small leaves (fewer candidates, storage along a k-d curve); results equal to NoState's to
// rounding (another summation order).
// Measured: docs/future.md's kdtree table (results/kdtree.csv, make bench-kdtree).

#include "variants/kdtree.hpp"

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "variants/nostate.hpp"

namespace sph {

/// NoState's binning with the tree for a grid: the whole tree built again from the particles' positions (the
/// first time from the state, then at every rebin), the particles then stored leaf by leaf in its order.
struct TreeBinning {
  template <class Real, class P>
  static void load(KdTree& tree, const ParticleState<Real>& state, ParticleGrid<P>& to, std::vector<P*>&) {
    tree.build(state.n, [&](std::size_t i) { return std::pair{state.x[2 * i], state.x[2 * i + 1]}; });
    store_in_tree_order(tree, to, [&](std::uint32_t i, P& p) {
      load_particle(p, state, i);
      return i;
    });
  }
  template <class P>
  static void rebin(KdTree& tree, const ParticleGrid<P>& from, ParticleGrid<P>& to, std::vector<P*>&) {
    const P* particles = from.particles.data();
    tree.build(from.particles.size(), [&](std::size_t k) { return std::pair{particles[k].x, particles[k].y}; });
    store_in_tree_order(tree, to, [&](std::uint32_t k, P& p) {
      p = particles[k];
      return from.ids[k];
    });
  }

 private:
  /// Slot k of `to` gets the source's particle order()[k], through fetch(source index, destination particle),
  /// which returns the particle's original index; the tree's leaves are the boxes.
  template <class P, class Fetch>
  static void store_in_tree_order(const KdTree& tree, ParticleGrid<P>& to, Fetch&& fetch) {
    const std::vector<std::uint32_t>& order = tree.order();
    to.particles.resize(order.size());
    to.ids.resize(order.size());
    to.box_start = tree.leaf_start();
    for (std::size_t k = 0; k < order.size(); ++k) to.ids[k] = fetch(order[k], to.particles[k]);
  }
};

template <class Real>
using KdTreeRung = NoStateRung<Real, KdTree, TreeBinning>;

}  // namespace sph

SPH_RUNG_FLOAT_AND_DOUBLE(kdtree, sph::KdTreeRung)
