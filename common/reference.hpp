// The Naive rung's densities and accelerations at O(n) cost, bit for bit.
//
// Naive's triangle loop gives particle i its contributions in a fixed order: first those of every j < i
// (added while j was the outer index, so computed "from j's side"), in increasing j; then its self term
// (density only); then those of every j > i, in increasing j. Floating-point addition is not associative,
// but it is deterministic: summing the same terms in the same order gives the same bits. So a cell list
// that finds each particle's neighbours, sorted by index, and evaluates each pair exactly as Naive would
// (same operand order, same outer particle), reproduces Naive's results exactly. tests/test_reference.cpp
// asserts that equality against the Naive rung itself.
//
// This lets the sweep and the tests validate any rung against Naive at sizes where the O(n^2) loop is
// unaffordable (n = 1e6), and lets mass normalisation run in O(n).
#pragma once

#include <cstdint>
#include <vector>

#include "params.hpp"
#include "state.hpp"

namespace sph {

/// For every particle, the indices of all others within h (the float test r2 < h2 that Naive uses),
/// sorted ascending. neighbours[offsets[i] .. offsets[i+1]) belong to particle i.
struct NeighbourLists {
  std::vector<std::uint32_t> offsets;
  std::vector<std::uint32_t> neighbours;
};

template <class Real>
NeighbourLists find_neighbours(const ParticleState<Real>& state, float h);

/// state.rho = Naive's densities for state.x and state.mass.
template <class Real>
void reference_density(ParticleState<Real>& state, const Params& params);

/// state.rho and state.a = Naive's compute_accel for the current x, v and mass.
template <class Real>
void reference_forces(ParticleState<Real>& state, const Params& params);

/// state.a = Naive's accelerations for the densities already in state.rho (whatever computed them).
/// Lets a test judge a rung's force loop apart from its densities: the pressure factor
/// rho_i + rho_j - 2 rho0 cancels, so a one-ulp difference in a density moves a pair force by ~1e-5
/// relative in a 1%-compressed fluid, whatever the force loop does.
template <class Real>
void reference_accelerations(ParticleState<Real>& state, const Params& params);

}  // namespace sph
