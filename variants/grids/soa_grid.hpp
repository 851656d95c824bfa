// The grid of Binned and SingleAlloc (report IV-C, V-A): every box is a small starter state of its own,
// separate arrays per field, filled from the state vector each step and copied back after the forces.
// What differs between the two rungs, how the boxes are allocated and how particles are assigned to
// them, stays in their own files; this header is what they share.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "common/state.hpp"
#include "common/timer.hpp"
#include "variants/grids/box_pairs.hpp"

namespace sph {

/// One box: a structure of arrays with room for `capacity` particles, `count` of them in use.
template <class Real>
struct SoaBox {
  std::size_t count = 0;
  std::size_t capacity = 0;
  // Plain new[]: allocation without initialisation, like the report's malloc. Pages that no particle
  // ever reaches are never touched, which is what lets SingleAlloc reserve n slots in every box.
  std::unique_ptr<std::uint32_t[]> id;
  std::unique_ptr<Real[]> rho, x, vh, v, a;  // x, vh, v, a interleaved (x0, y0, x1, y1, ...)

  void allocate(std::size_t slots) {
    capacity = slots;
    id.reset(new std::uint32_t[slots]);
    rho.reset(new Real[slots]);
    x.reset(new Real[2 * slots]);
    vh.reset(new Real[2 * slots]);
    v.reset(new Real[2 * slots]);
    a.reset(new Real[2 * slots]);
  }

  /// Copies particle i of the state into slot k (every field).
  void put(std::size_t k, const ParticleState<Real>& s, std::size_t i) {
    id[k] = static_cast<std::uint32_t>(i);
    rho[k] = s.rho[i];
    for (int d = 0; d < 2; ++d) {
      x[2 * k + d] = s.x[2 * i + d];
      vh[2 * k + d] = s.vh[2 * i + d];
      v[2 * k + d] = s.v[2 * i + d];
      a[2 * k + d] = s.a[2 * i + d];
    }
  }
};

/// A particle of a SoaBox seen through references with particle_t's field names, so the shared
/// kernels (box_pairs.hpp) serve both layouts.
template <class Real>
struct SoaParticleRef {
  Real& rho;
  Real& x;
  Real& y;
  Real& vxh;
  Real& vyh;
  Real& vx;
  Real& vy;
  Real& ax;
  Real& ay;
};

/// The Boxes view of box_pairs.hpp over a vector of SoaBox.
template <class Real>
struct SoaBoxes {
  SoaBox<Real>* boxes;

  [[nodiscard]] std::size_t count(std::size_t b) const { return boxes[b].count; }
  [[nodiscard]] SoaParticleRef<Real> item(std::size_t b, std::size_t k) const {
    SoaBox<Real>& box = boxes[b];
    return {box.rho[k],   box.x[2 * k],     box.x[2 * k + 1], box.vh[2 * k],   box.vh[2 * k + 1],
            box.v[2 * k], box.v[2 * k + 1], box.a[2 * k],     box.a[2 * k + 1]};
  }
  [[nodiscard]] std::uint32_t id(std::size_t b, std::size_t k) const { return boxes[b].id[k]; }
};

/// Density then acceleration over the grid: what the report's compute_accel does on the binned state.
template <class Real>
void soa_grid_forces(const GridGeometry& grid, std::vector<SoaBox<Real>>& boxes, const KernelConstants<Real>& K,
                     PhaseStopwatch& watch) {
  SoaBoxes<Real> view{boxes.data()};
  for (SoaBox<Real>& box : boxes)
    for (std::size_t k = 0; k < box.count; ++k) box.rho[k] = 0;
  density_all(grid, view, K);
  watch.lap(Phase::density);
  for (SoaBox<Real>& box : boxes) {
    for (std::size_t k = 0; k < box.count; ++k) {
      box.a[2 * k] = 0;
      box.a[2 * k + 1] = -K.gravity;
    }
  }
  force_all(grid, view, K);
  watch.lap(Phase::force);
}

/// readStateFromGrid: every field of every binned particle back to its place in the state vector.
template <class Real>
void read_state_from_grid(const std::vector<SoaBox<Real>>& boxes, ParticleState<Real>& s) {
  for (const SoaBox<Real>& box : boxes) {
    for (std::size_t k = 0; k < box.count; ++k) {
      const std::size_t i = box.id[k];
      s.rho[i] = box.rho[k];
      for (int d = 0; d < 2; ++d) {
        s.x[2 * i + d] = box.x[2 * k + d];
        s.vh[2 * i + d] = box.vh[2 * k + d];
        s.v[2 * i + d] = box.v[2 * k + d];
        s.a[2 * i + d] = box.a[2 * k + d];
      }
    }
  }
}

}  // namespace sph
