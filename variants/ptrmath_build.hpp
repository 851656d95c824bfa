// PtrMath's grid build and copy back (report V-B, Code Block 5), written with pointer arithmetic.
// Kept in a header because the rungs after PtrMath build their grids the same way: BinnedLF every step,
// NoState for its first grid.
#pragma once

#include <vector>

#include "variants/grids/particle.hpp"
#include "variants/grids/struct_grid.hpp"

namespace sph {

/// Counting sort of the state vector into the grid: counting pass, offsets, then one pass that writes
/// each particle through its box's incremented end pointer, reading the state through advancing pointers.
template <class Grid, class P, class Real>
void build_grid_ptrmath(const Grid& grid, const ParticleState<Real>& s, ParticleGrid<P>& g, std::vector<P*>& box_end) {
  const std::size_t n = s.n;
  g.resize(n, grid.boxes());
  count_box_starts(
      grid, n,
      [&](std::size_t i) {
        return std::pair{s.x[2 * i], s.x[2 * i + 1]};
      },
      g.box_start);
  P* const base = g.particles.data();
  box_end.resize(grid.boxes());
  for (std::size_t b = 0; b < grid.boxes(); ++b) box_end[b] = base + g.box_start[b];

  const Real* rho = s.rho.data();
  const Real* x = s.x.data();
  const Real* vh = s.vh.data();
  const Real* v = s.v.data();
  const Real* a = s.a.data();
  std::uint32_t* ids = g.ids.data();
  for (std::size_t particle = 0; particle < n; ++particle) {
    const std::size_t box = grid.box_index(grid.column_of(x[0]), grid.row_of(x[1]));
    P* dst = box_end[box]++;
    dst->vxh = *(vh++);
    dst->vyh = *(vh++);
    dst->vx = *(v++);
    dst->vy = *(v++);
    dst->ax = *(a++);
    dst->ay = *(a++);
    dst->x = *(x++);
    dst->y = *(x++);
    dst->rho = *(rho++);
    ids[dst - base] = static_cast<std::uint32_t>(particle);
  }
}

/// readStateFromGrid walking the grid with an incremented pointer.
template <class P, class Real>
void read_state_ptrmath(const ParticleGrid<P>& g, ParticleState<Real>& s) {
  const P* p = g.particles.data();
  const std::uint32_t* id = g.ids.data();
  for (const P* end = p + s.n; p != end; ++p, ++id) store_particle(*p, s, *id);
}

}  // namespace sph
