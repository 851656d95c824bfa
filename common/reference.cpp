#include "reference.hpp"

#include <algorithm>
#include <cmath>

#include "grid.hpp"
#include "kernels.hpp"

namespace sph {

template <class Real>
NeighbourLists find_neighbours(const ParticleState<Real>& state, float h) {
  const GridGeometry grid(h);
  const std::size_t n = state.n;

  // Counting sort of the particles into boxes (any box size >= h + epsilon works: see grid.hpp).
  std::vector<std::uint32_t> box_start(grid.boxes() + 1, 0);
  std::vector<std::uint32_t> box_of(n);
  for (std::size_t i = 0; i < n; ++i) {
    box_of[i] = static_cast<std::uint32_t>(grid.box_of(state.x[2 * i], state.x[2 * i + 1]));
    ++box_start[box_of[i] + 1];
  }
  for (std::size_t b = 0; b < grid.boxes(); ++b) box_start[b + 1] += box_start[b];
  std::vector<std::uint32_t> sorted(n);
  {
    std::vector<std::uint32_t> fill(box_start.begin(), box_start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) sorted[fill[box_of[i]]++] = static_cast<std::uint32_t>(i);
  }

  const Real h2 = static_cast<Real>(h) * static_cast<Real>(h);
  NeighbourLists lists;
  lists.offsets.reserve(n + 1);
  lists.offsets.push_back(0);
  std::vector<std::uint32_t> mine;
  for (std::size_t i = 0; i < n; ++i) {
    mine.clear();
    const Real xi = state.x[2 * i];
    const Real yi = state.x[2 * i + 1];
    const int col = grid.column_of(xi);
    const int row = grid.row_of(yi);
    for (int c = std::max(col - 1, 0); c <= std::min(col + 1, grid.columns() - 1); ++c) {
      for (int r = std::max(row - 1, 0); r <= std::min(row + 1, grid.rows() - 1); ++r) {
        const std::size_t b = grid.box_index(c, r);
        for (std::uint32_t s = box_start[b]; s < box_start[b + 1]; ++s) {
          const std::uint32_t j = sorted[s];
          if (j == i) continue;
          const Real dx = xi - state.x[2 * j];
          const Real dy = yi - state.x[2 * j + 1];
          if (dx * dx + dy * dy < h2) mine.push_back(j);
        }
      }
    }
    std::sort(mine.begin(), mine.end());
    lists.neighbours.insert(lists.neighbours.end(), mine.begin(), mine.end());
    lists.offsets.push_back(static_cast<std::uint32_t>(lists.neighbours.size()));
  }
  return lists;
}

namespace {

template <class Real>
KernelConstants<Real> constants_for(const ParticleState<Real>& state, const Params& p) {
  return KernelConstants<Real>(state.mass, p);
}

// Naive's density of particle i: j < i contributions, the self term, then j > i contributions.
template <class Real>
void densities_from_lists(ParticleState<Real>& state, const NeighbourLists& lists, const KernelConstants<Real>& K) {
  for (std::size_t i = 0; i < state.n; ++i) {
    Real rho = 0;
    bool self_added = false;
    for (std::uint32_t s = lists.offsets[i]; s < lists.offsets[i + 1]; ++s) {
      const std::uint32_t j = lists.neighbours[s];
      if (j > i && !self_added) add_self_density(rho, K), self_added = true;
      Real rho_ij;
      // Naive computes the pair with the smaller index as "i"; the squared distance does not care.
      if (density_contribution(state.x[2 * i] - state.x[2 * j], state.x[2 * i + 1] - state.x[2 * j + 1], K, rho_ij))
        rho += rho_ij;
    }
    if (!self_added) add_self_density(rho, K);
    state.rho[i] = rho;
  }
}

// Naive's accelerations of particle i for the densities in state.rho: gravity, then the pair terms of
// every j < i (as Naive met them, from j's side, subtracted), then those of every j > i (added).
template <class Real, class Terms>
void accelerations_from_lists(ParticleState<Real>& state, const NeighbourLists& lists, const KernelConstants<Real>& K,
                              Terms terms) {
  const Real* x = state.x.data();
  const Real* v = state.v.data();
  const Real* rho = state.rho.data();
  for (std::size_t i = 0; i < state.n; ++i) {
    Real ax = 0;
    Real ay = -K.gravity;
    for (std::uint32_t s = lists.offsets[i]; s < lists.offsets[i + 1]; ++s) {
      const std::uint32_t j = lists.neighbours[s];
      Real fx, fy;
      if (j < i) {
        // Naive met this pair with j outer: it subtracted j's view of the pair from a_i.
        if (force_contribution(terms, x[2 * j] - x[2 * i], x[2 * j + 1] - x[2 * i + 1], v[2 * j] - v[2 * i],
                               v[2 * j + 1] - v[2 * i + 1], rho[j], rho[i], K, fx, fy)) {
          ax -= fx;
          ay -= fy;
        }
      } else if (force_contribution(terms, x[2 * i] - x[2 * j], x[2 * i + 1] - x[2 * j + 1], v[2 * i] - v[2 * j],
                                    v[2 * i + 1] - v[2 * j + 1], rho[i], rho[j], K, fx, fy)) {
        ax += fx;
        ay += fy;
      }
    }
    state.a[2 * i] = ax;
    state.a[2 * i + 1] = ay;
  }
}

}  // namespace

template <class Real>
void reference_density(ParticleState<Real>& state, const Params& params) {
  const NeighbourLists lists = find_neighbours(state, params.h);
  densities_from_lists(state, lists, constants_for(state, params));
}

template <class Real>
void reference_forces(ParticleState<Real>& state, const Params& params) {
  const NeighbourLists lists = find_neighbours(state, params.h);
  const KernelConstants<Real> K = constants_for(state, params);
  densities_from_lists(state, lists, K);
  with_pair_terms(K.viscous, [&](auto terms) { accelerations_from_lists(state, lists, K, terms); });
}

template <class Real>
void reference_accelerations(ParticleState<Real>& state, const Params& params) {
  const KernelConstants<Real> K = constants_for(state, params);
  const NeighbourLists lists = find_neighbours(state, params.h);
  with_pair_terms(K.viscous, [&](auto terms) { accelerations_from_lists(state, lists, K, terms); });
}

template NeighbourLists find_neighbours<float>(const ParticleState<float>&, float);
template NeighbourLists find_neighbours<double>(const ParticleState<double>&, float);
template void reference_density<float>(ParticleState<float>&, const Params&);
template void reference_density<double>(ParticleState<double>&, const Params&);
template void reference_forces<float>(ParticleState<float>&, const Params&);
template void reference_forces<double>(ParticleState<double>&, const Params&);
template void reference_accelerations<float>(ParticleState<float>&, const Params&);
template void reference_accelerations<double>(ParticleState<double>&, const Params&);

}  // namespace sph
