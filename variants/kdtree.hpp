// A k-d tree partition of the particles into leaves of about equal count (after the report: section IX's
// "flexible partitioning" with boxes of varying size), used by variants/kdtree.cpp.
//
// Why a k-d tree and not a quadtree: a quadtree cuts space at the middle of a square, so its leaves hold
// anything from 0 to the capacity, its depth grows with how crowded a corner is (a pile of particles 1e-7
// apart needs some 20 levels), and particles at one point cannot be separated at all: the split never
// ends unless its depth is capped, and a capped leaf exceeds the capacity. A k-d tree cuts at the median
// of the particles themselves, by rank: every split halves the count, so the depth is ceil(log2(n / L)),
// every leaf holds between about L / 2 and L particles whatever the distribution, and coincident
// particles or particles exactly on a split coordinate are simply divided by rank (nth_element decides
// which side a tie goes to; nothing depends on it). Each split is along the longer side of the node's
// bounding box, so leaves stay close to square, which keeps the candidates of a leaf low (a long thin leaf
// has more leaves within h of it).
//
// Leaves: slot ranges of one array in depth-first order (left before right), so a node owns a contiguous
// range of leaves and storage order follows the tree (a k-d curve: neighbouring leaves are mostly near in
// memory). Each leaf's rectangle is the tight bounding box of its particles' stored coordinates: two
// particles within h lie in leaves whose rectangles are within h of each other, so a leaf meets only the
// leaves whose rectangles come within reach of its own.
//
// Reach and rounding. The pair test is the rung's own r2 < h2 in Real, which accepts a pair whose true
// distance is up to h (1 + ~2^-22) (common/grid.hpp: < 3e-8 beyond h for h <= 0.1, < 3e-7 for h <= 1).
// The rectangles hold the stored coordinates exactly (floats and doubles convert to double exactly), and
// the gap between two rectangles is at most the true distance of any pair drawn from them, computed here in
// double (error ~1e-16 relative). So "gap < h + margin" with margin = kBoxEpsilon (1e-6) keeps every pair the
// float test accepts, with a margin of more than 3x at every h <= 1, exactly as the grid's boxes of side
// h + epsilon do. The margin is a constructor argument only so that a test can remove it and show that
// pairs are then lost (tests/test_kdtree.cpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "common/grid.hpp"
#include "common/params.hpp"

namespace sph {

/// An axis-aligned rectangle in double (the bounding box of some particles).
struct LeafRect {
  double x_lo = 0, y_lo = 0, x_hi = 0, y_hi = 0;

  /// The squared distance between two rectangles (0 when they overlap or touch).
  [[nodiscard]] double gap_squared(const LeafRect& o) const {
    const double gx = std::max({0.0, o.x_lo - x_hi, x_lo - o.x_hi});
    const double gy = std::max({0.0, o.y_lo - y_hi, y_lo - o.y_hi});
    return gx * gx + gy * gy;
  }
};

class KdTree {
 public:
  /// h: the interaction radius; leaf_capacity: the most particles a leaf holds (>= 1); margin: what the
  /// reach adds to h against rounding (see above; only a test passes anything but the default).
  KdTree(float h, std::size_t leaf_capacity, double margin = kBoxEpsilon)
      : reach_squared_((static_cast<double>(h) + margin) * (static_cast<double>(h) + margin)),
        capacity_(std::max<std::size_t>(1, leaf_capacity)) {}
  /// The run's tree: its h and --leaf-size (how NoStateRung constructs a partition, variants/nostate.hpp).
  explicit KdTree(const Params& p) : KdTree(p.h, static_cast<std::size_t>(p.leaf_size)) {}

  /// Builds the tree over n particles at position(i) = {x, y}: order() is then the permutation that stores
  /// them leaf by leaf (slot k holds input particle order()[k]), leaf_start() the leaves' slot offsets, and
  /// each leaf's higher neighbours are known. O(n log(n / L)) for the splits, plus one query per leaf.
  template <class Position>
  void build(std::size_t n, Position&& position) {
    items_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const auto [x, y] = position(i);
      // A NaN would break nth_element's ordering; such a particle goes to 0 here (the state check reports it).
      items_[i] = {nan_to_zero(x), nan_to_zero(y), static_cast<std::uint32_t>(i)};
    }
    nodes_.clear();
    leaf_start_.assign(1, 0);
    leaf_rect_.clear();
    if (n > 0) split(0, n);
    order_.resize(n);
    for (std::size_t k = 0; k < n; ++k) order_[k] = items_[k].index;
    find_neighbours();
  }

  [[nodiscard]] std::size_t leaves() const { return leaf_rect_.size(); }
  [[nodiscard]] const std::vector<std::uint32_t>& order() const { return order_; }
  [[nodiscard]] const std::vector<std::uint32_t>& leaf_start() const { return leaf_start_; }
  [[nodiscard]] const LeafRect& leaf_rect(std::size_t leaf) const { return leaf_rect_[leaf]; }

  /// The leaves of higher index whose rectangles come within reach of leaf's, in increasing order.
  [[nodiscard]] const std::uint32_t* neighbours_begin(std::size_t leaf) const {
    return neighbours_.data() + neighbour_start_[leaf];
  }
  [[nodiscard]] const std::uint32_t* neighbours_end(std::size_t leaf) const {
    return neighbours_.data() + neighbour_start_[leaf + 1];
  }

  /// The half-shell traversal over the leaves (box_pairs.hpp's visit_all contract, a leaf being a box):
  /// self(a, i) once per particle, pair(a, i, b, j) once per pair inside a leaf (i < j) and once per pair
  /// of a leaf with each of its higher neighbours.
  template <class Boxes, class Self, class Pair>
  void visit_pairs(const Boxes& boxes, Self&& self, Pair&& pair) const {
    for (std::size_t a = 0; a < leaves(); ++a) {
      const std::size_t na = boxes.count(a);
      for (std::size_t i = 0; i < na; ++i) {
        self(a, i);
        for (std::size_t j = i + 1; j < na; ++j) pair(a, i, a, j);
      }
      for (const std::uint32_t* q = neighbours_begin(a); q != neighbours_end(a); ++q) {
        const std::size_t nb = boxes.count(*q);
        for (std::size_t i = 0; i < na; ++i)
          for (std::size_t j = 0; j < nb; ++j) pair(a, i, *q, j);
      }
    }
  }

  /// The candidate pairs visit_pairs tests, from the leaves' sizes (box_pairs.hpp count_candidate_pairs).
  template <class Boxes>
  [[nodiscard]] double candidate_pairs(const Boxes& boxes) const {
    double pairs = 0;
    for (std::size_t a = 0; a < leaves(); ++a) {
      const double na = static_cast<double>(boxes.count(a));
      pairs += na * (na - 1) / 2;
      for (const std::uint32_t* q = neighbours_begin(a); q != neighbours_end(a); ++q)
        pairs += na * static_cast<double>(boxes.count(*q));
    }
    return pairs;
  }

 private:
  struct Item {
    double x, y;
    std::uint32_t index;
  };
  struct Node {
    LeafRect rect;
    std::uint32_t first_leaf = 0, end_leaf = 0;  // the leaves below it: [first_leaf, end_leaf)
    std::uint32_t right = 0;                     // the right child's node (the left one is the next node); 0: a leaf
  };

  template <class Real>
  static double nan_to_zero(Real v) {
    return std::isnan(v) ? 0.0 : static_cast<double>(v);
  }

  [[nodiscard]] LeafRect bounds(std::size_t lo, std::size_t hi) const {
    LeafRect r{items_[lo].x, items_[lo].y, items_[lo].x, items_[lo].y};
    for (std::size_t k = lo + 1; k < hi; ++k) {
      r.x_lo = std::min(r.x_lo, items_[k].x), r.x_hi = std::max(r.x_hi, items_[k].x);
      r.y_lo = std::min(r.y_lo, items_[k].y), r.y_hi = std::max(r.y_hi, items_[k].y);
    }
    return r;
  }

  // Node over items_[lo, hi) (hi > lo): a leaf when it fits, else split at the median of its longer side.
  void split(std::size_t lo, std::size_t hi) {
    const std::size_t node = nodes_.size();
    nodes_.push_back({bounds(lo, hi), static_cast<std::uint32_t>(leaves()), 0, 0});
    if (hi - lo <= capacity_) {
      leaf_rect_.push_back(nodes_[node].rect);
      leaf_start_.push_back(static_cast<std::uint32_t>(hi));
    } else {
      const LeafRect& r = nodes_[node].rect;
      const bool along_x = r.x_hi - r.x_lo >= r.y_hi - r.y_lo;
      const std::size_t mid = lo + (hi - lo) / 2;
      std::nth_element(items_.begin() + static_cast<std::ptrdiff_t>(lo),
                       items_.begin() + static_cast<std::ptrdiff_t>(mid),
                       items_.begin() + static_cast<std::ptrdiff_t>(hi),
                       [along_x](const Item& a, const Item& b) { return along_x ? a.x < b.x : a.y < b.y; });
      split(lo, mid);
      nodes_[node].right = static_cast<std::uint32_t>(nodes_.size());
      split(mid, hi);
    }
    nodes_[node].end_leaf = static_cast<std::uint32_t>(leaves());
  }

  // For each leaf, the leaves of higher index within reach: one descent of the tree per leaf, pruning every
  // node that lies out of reach or holds only leaves of index <= the leaf's.
  void find_neighbours() {
    neighbour_start_.assign(1, 0);
    neighbours_.clear();
    std::vector<std::uint32_t> stack;
    for (std::size_t a = 0; a < leaves(); ++a) {
      const LeafRect& ra = leaf_rect_[a];
      if (!nodes_.empty()) stack.assign(1, 0);
      while (!stack.empty()) {
        const Node& node = nodes_[stack.back()];
        const std::uint32_t at = stack.back();
        stack.pop_back();
        if (node.end_leaf <= a + 1 || !(ra.gap_squared(node.rect) < reach_squared_)) continue;
        if (node.right == 0) {
          neighbours_.push_back(node.first_leaf);
        } else {
          stack.push_back(node.right);  // the left child (at + 1) is popped first: neighbours come out ascending
          stack.push_back(at + 1);
        }
      }
      neighbour_start_.push_back(static_cast<std::uint32_t>(neighbours_.size()));
    }
  }

  double reach_squared_;
  std::size_t capacity_;
  std::vector<Item> items_;
  std::vector<Node> nodes_;
  std::vector<std::uint32_t> order_;
  std::vector<std::uint32_t> leaf_start_;  // leaves + 1 slot offsets
  std::vector<LeafRect> leaf_rect_;
  std::vector<std::uint32_t> neighbour_start_;  // leaves + 1 offsets into neighbours_
  std::vector<std::uint32_t> neighbours_;
};

}  // namespace sph
