// The binned pair traversal of report section IV (Fig. 1), shared by every binned rung.
//
// Symmetric half-shell: box b = (column c, row r) interacts with itself (each pair once, i < j) and with
// its neighbours of higher index only, (c, r+1), (c+1, r-1), (c+1, r), (c+1, r+1); every pair is
// evaluated once and updates both particles. Boxes of lower index have already met b.
//
// The traversal is written per column, because the parallel rungs hand whole columns to threads: a
// column writes only to itself and to the column on its right, which is what makes even/odd striping
// race-free (report VII-A).
//
// A rung describes its storage with a Boxes type:
//   std::size_t count(std::size_t box) const;      particles in the box
//   item(std::size_t box, std::size_t k);          the k-th particle: a Particle& or a proxy with the same
//                                                  field names (rho, x, y, vxh, vyh, vx, vy, ax, ay)
//   std::uint32_t id(std::size_t box, std::size_t k) const;   its original index
// and the kernels below do the rest. Grid is GridGeometry (column-major numbering, the report's) or any
// type with its interface (columns, rows, boxes, box_index, box_of, column_of, row_of), e.g. Morton's; the
// serial passes (density_all, ...) also take a partition with its own visit_pairs (visit_all below).
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "common/grid.hpp"
#include "common/kernels.hpp"

namespace sph {

/// Calls visit(neighbour_box) for the (up to four) neighbours of (c, r) with a higher box index.
template <class Grid, class Visit>
inline void for_each_higher_neighbour(const Grid& grid, int c, int r, Visit&& visit) {
  if (r + 1 < grid.rows()) visit(grid.box_index(c, r + 1));
  if (c + 1 < grid.columns()) {
    if (r > 0) visit(grid.box_index(c + 1, r - 1));
    visit(grid.box_index(c + 1, r));
    if (r + 1 < grid.rows()) visit(grid.box_index(c + 1, r + 1));
  }
}

/// The half-shell of one box (c, r): self(b, i) once per particle, pair(b, i, b, j) for i < j, and
/// pair(b, i, q, j) with each higher neighbour q. Any order of visiting the boxes meets every pair once.
template <class Grid, class Boxes, class Self, class Pair>
inline void visit_box(const Grid& grid, const Boxes& boxes, int c, int r, Self&& self, Pair&& pair) {
  const std::size_t b = grid.box_index(c, r);
  const std::size_t nb = boxes.count(b);
  for (std::size_t i = 0; i < nb; ++i) {
    self(b, i);
    for (std::size_t j = i + 1; j < nb; ++j) pair(b, i, b, j);
  }
  for_each_higher_neighbour(grid, c, r, [&](std::size_t q) {
    const std::size_t nq = boxes.count(q);
    for (std::size_t i = 0; i < nb; ++i)
      for (std::size_t j = 0; j < nq; ++j) pair(b, i, q, j);
  });
}

/// The half-shell traversal of one column: self(b, i) once per particle, pair(b, i, q, j) once per
/// candidate pair (same box or a higher neighbour).
template <class Grid, class Boxes, class Self, class Pair>
inline void visit_column(const Grid& grid, const Boxes& boxes, int c, Self&& self, Pair&& pair) {
  for (int r = 0; r < grid.rows(); ++r) visit_box(grid, boxes, c, r, self, pair);
}

/// One candidate pair's density term, added to both particles when they are within h. pi is the
/// traversal's outer particle, pj the inner one (Particle& or a proxy with the same field names).
template <class A, class B, class Real>
inline void density_pair(A&& pi, B&& pj, const KernelConstants<Real>& K) {
  Real rho_ij;
  if (density_contribution(pi.x - pj.x, pi.y - pj.y, K, rho_ij)) {
    pi.rho += rho_ij;
    pj.rho += rho_ij;
  }
}

/// One candidate pair's pressure (and viscosity) term: added to pi, subtracted from pj. Which particle
/// is "i" matters at the bit level (force_contribution).
template <class Terms, class A, class B, class Real>
inline void force_pair(Terms terms, A&& pi, B&& pj, const KernelConstants<Real>& K) {
  Real fx, fy;
  if (force_contribution(terms, pi.x - pj.x, pi.y - pj.y, pi.vx - pj.vx, pi.vy - pj.vy, pi.rho, pj.rho, K, fx, fy)) {
    pi.ax += fx;
    pi.ay += fy;
    pj.ax -= fx;
    pj.ay -= fy;
  }
}

/// One candidate pair for the neighbour-set tests: recorded as (smaller id, larger id) when within h.
template <class A, class B, class Real>
inline void collect_pair(const A& pi, const B& pj, std::uint32_t a, std::uint32_t z, Real h2,
                         std::vector<std::pair<std::uint32_t, std::uint32_t>>& out) {
  const Real dx = pi.x - pj.x;
  const Real dy = pi.y - pj.y;
  if (dx * dx + dy * dy < h2) out.emplace_back(std::min(a, z), std::max(a, z));
}

/// Every box's half-shell pairs: the grid's columns left to right, or, for a partition that is not a grid
/// of columns (KdTree's leaves, variants/kdtree.hpp), its own visit_pairs(boxes, self, pair) with the same
/// contract (self once per particle, pair once per candidate pair).
template <class Grid, class Boxes, class Self, class Pair>
inline void visit_all(const Grid& grid, const Boxes& boxes, Self&& self, Pair&& pair) {
  if constexpr (requires { grid.visit_pairs(boxes, self, pair); }) {
    grid.visit_pairs(boxes, self, pair);
  } else {
    for (int c = 0; c < grid.columns(); ++c) visit_column(grid, boxes, c, self, pair);
  }
}

// The pair passes, each written once over a traversal: traverse(self, pair) calls self(b, i) and pair(b, i,
// q, j) as visit_column does (one column, for the parallel rungs) or visit_all (every box).

/// Densities (rho must have been zeroed): the self term of each particle, each pair's poly6 term to both.
template <class Boxes, class Real, class Traverse>
inline void density_pass(Boxes& boxes, const KernelConstants<Real>& K, Traverse&& traverse) {
  traverse([&](std::size_t b, std::size_t i) { add_self_density(boxes.item(b, i).rho, K); },
           [&](std::size_t b, std::size_t i, std::size_t q, std::size_t j) {
             density_pair(boxes.item(b, i), boxes.item(q, j), K);
           });
}

/// Pressure (and, with ViscousPairs, viscosity) terms of the pairs (a must hold gravity already).
template <class Boxes, class Real, class Terms, class Traverse>
inline void force_pass(Boxes& boxes, const KernelConstants<Real>& K, Terms terms, Traverse&& traverse) {
  traverse([](std::size_t, std::size_t) {},
           [&](std::size_t b, std::size_t i, std::size_t q, std::size_t j) {
             force_pair(terms, boxes.item(b, i), boxes.item(q, j), K);
           });
}

/// The pairs within h that the traversal meets, as (smaller id, larger id), for the neighbour-set tests.
template <class Boxes, class Real, class Traverse>
inline void collect_pass(const Boxes& boxes, Real h2, std::vector<std::pair<std::uint32_t, std::uint32_t>>& out,
                         Traverse&& traverse) {
  traverse([](std::size_t, std::size_t) {},
           [&](std::size_t b, std::size_t i, std::size_t q, std::size_t j) {
             collect_pair(boxes.item(b, i), boxes.item(q, j), boxes.id(b, i), boxes.id(q, j), h2, out);
           });
}

/// The passes over one column (what the parallel rungs hand to a thread).
template <class Grid, class Boxes, class Real>
inline void density_column(const Grid& grid, Boxes& boxes, int c, const KernelConstants<Real>& K) {
  density_pass(boxes, K, [&](auto&& self, auto&& pair) { visit_column(grid, boxes, c, self, pair); });
}
template <class Grid, class Boxes, class Real, class Terms>
inline void force_column(const Grid& grid, Boxes& boxes, int c, const KernelConstants<Real>& K, Terms terms) {
  force_pass(boxes, K, terms, [&](auto&& self, auto&& pair) { visit_column(grid, boxes, c, self, pair); });
}

/// The serial sweep over every box (visit_all).
template <class Grid, class Boxes, class Real>
inline void density_all(const Grid& grid, Boxes& boxes, const KernelConstants<Real>& K) {
  density_pass(boxes, K, [&](auto&& self, auto&& pair) { visit_all(grid, boxes, self, pair); });
}
template <class Grid, class Boxes, class Real>
inline void force_all(const Grid& grid, Boxes& boxes, const KernelConstants<Real>& K) {
  with_pair_terms(K.viscous, [&](auto terms) {
    force_pass(boxes, K, terms, [&](auto&& self, auto&& pair) { visit_all(grid, boxes, self, pair); });
  });
}
template <class Grid, class Boxes, class Real>
inline std::vector<std::pair<std::uint32_t, std::uint32_t>> collect_pairs(const Grid& grid, const Boxes& boxes,
                                                                          Real h2) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  collect_pass(boxes, h2, out, [&](auto&& self, auto&& pair) { visit_all(grid, boxes, self, pair); });
  return out;
}

/// The candidate pairs the traversal tests (each pair once: n (n - 1) / 2 inside a box, n m with each higher
/// neighbour), counted from the boxes' sizes, for the benchmark's work counters; not timed. A partition with
/// its own visit_pairs counts its own (candidate_pairs).
template <class Grid, class Boxes>
inline double count_candidate_pairs(const Grid& grid, const Boxes& boxes) {
  if constexpr (requires { grid.candidate_pairs(boxes); }) {
    return grid.candidate_pairs(boxes);
  } else {
    double pairs = 0;
    for (int c = 0; c < grid.columns(); ++c)
      for (int r = 0; r < grid.rows(); ++r) {
        const double nb = static_cast<double>(boxes.count(grid.box_index(c, r)));
        pairs += nb * (nb - 1) / 2;
        for_each_higher_neighbour(grid, c, r,
                                  [&](std::size_t q) { pairs += nb * static_cast<double>(boxes.count(q)); });
      }
    return pairs;
  }
}

}  // namespace sph
