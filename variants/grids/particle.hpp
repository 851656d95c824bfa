// The report's particle_t (Code Block 3) and the per-particle operations rungs with a particle struct
// share: copying to and from the starter's state vector, leapfrog, walls and the state check.
#pragma once

#include <cstddef>
#include <optional>

#include "common/check.hpp"
#include "common/integrate.hpp"
#include "common/state.hpp"

namespace sph {

/// particle_t: one particle's whole state, contiguous (36 bytes in float). Field order as the report's.
template <class Real>
struct Particle {
  Real rho;
  Real x;
  Real y;
  Real vxh;
  Real vyh;
  Real vx;
  Real vy;
  Real ax;
  Real ay;
};
static_assert(sizeof(Particle<float>) == 36, "the report's particle_t is 36 bytes");

/// Copies particle i of the starter's state into p (every field, as the report's buildGrid).
template <class P, class Real>
inline void load_particle(P& p, const ParticleState<Real>& s, std::size_t i) {
  p.rho = s.rho[i];
  p.x = s.x[2 * i];
  p.y = s.x[2 * i + 1];
  p.vxh = s.vh[2 * i];
  p.vyh = s.vh[2 * i + 1];
  p.vx = s.v[2 * i];
  p.vy = s.v[2 * i + 1];
  p.ax = s.a[2 * i];
  p.ay = s.a[2 * i + 1];
}

/// Copies p back to particle i of the starter's state (every field, as the report's readStateFromGrid).
template <class P, class Real>
inline void store_particle(const P& p, ParticleState<Real>& s, std::size_t i) {
  s.rho[i] = p.rho;
  s.x[2 * i] = p.x;
  s.x[2 * i + 1] = p.y;
  s.vh[2 * i] = p.vxh;
  s.vh[2 * i + 1] = p.vyh;
  s.v[2 * i] = p.vx;
  s.v[2 * i + 1] = p.vy;
  s.a[2 * i] = p.ax;
  s.a[2 * i + 1] = p.ay;
}

/// Leapfrog and (unless Walls is std::false_type, see with_walls) walls for one particle: the same
/// arithmetic as the starter's array passes.
template <class P, class Walls = std::true_type>
inline void integrate_particle(P& p, bool first, double dt, Walls = {}) {
  if (first) {
    leapfrog_start_component(p.x, p.vxh, p.vx, p.ax, dt);
    leapfrog_start_component(p.y, p.vyh, p.vy, p.ay, dt);
  } else {
    leapfrog_step_component(p.x, p.vxh, p.vx, p.ax, dt);
    leapfrog_step_component(p.y, p.vyh, p.vy, p.ay, dt);
  }
  using Real = decltype(p.x);
  if constexpr (Walls::value) reflect_walls<Real>({{&p.x, &p.y}, {&p.vx, &p.vy}, {&p.vxh, &p.vyh}});
}

template <class P>
inline std::optional<CheckFailure> check_struct_particle(std::size_t id, const P& p, const CheckLimits& limits) {
  return check_particle(id, p.x, p.y, p.vx, p.vy, p.vxh, p.vyh, p.ax, p.ay, p.rho, limits);
}

}  // namespace sph
