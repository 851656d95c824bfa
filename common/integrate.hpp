// Leapfrog time integration and the damped reflecting walls of the unit square (docs/physics.md, the model).
//
// Per-component and per-particle functions, so that rungs with the starter's arrays and rungs with a
// particle struct share the arithmetic. dt is a double holding the float time step, as in the starter:
// every right-hand side is evaluated in double and stored to Real.
#pragma once

#include <cstddef>
#include <type_traits>
#include <utility>

namespace sph {

/// First step only: vh = v + a dt/2; v = v + a dt; x = x + vh dt (one component).
template <class Real>
inline void leapfrog_start_component(Real& x, Real& vh, Real& v, Real a, double dt) {
  vh = v + a * dt / 2;
  v = v + a * dt;
  x = x + vh * dt;
}

/// Every later step: vh = vh + a dt; v = vh + a dt/2; x = x + vh dt (one component).
template <class Real>
inline void leapfrog_step_component(Real& x, Real& vh, Real& v, Real a, double dt) {
  vh = vh + a * dt;
  v = vh + a * dt / 2;
  x = x + vh * dt;
}

/// The starter's array passes over all 2n components (each pass elementwise, so per-component order
/// does not change a bit; kept as whole passes to keep the starter's memory traffic).
template <class Real>
inline void leapfrog_start_arrays(std::size_t components, Real* x, Real* vh, Real* v, const Real* a, double dt) {
  for (std::size_t i = 0; i < components; ++i) vh[i] = v[i] + a[i] * dt / 2;
  for (std::size_t i = 0; i < components; ++i) v[i] = v[i] + a[i] * dt;
  for (std::size_t i = 0; i < components; ++i) x[i] = x[i] + vh[i] * dt;
}

template <class Real>
inline void leapfrog_step_arrays(std::size_t components, Real* x, Real* vh, Real* v, const Real* a, double dt) {
  for (std::size_t i = 0; i < components; ++i) vh[i] = vh[i] + a[i] * dt;
  for (std::size_t i = 0; i < components; ++i) v[i] = vh[i] + a[i] * dt / 2;
  for (std::size_t i = 0; i < components; ++i) x[i] = x[i] + vh[i] * dt;
}

/// One particle's kinematics, as references into whatever layout a rung keeps.
template <class Real>
struct Kinematics {
  Real* pos[2];    // x, y
  Real* vel[2];    // full-step velocity
  Real* vhalf[2];  // half-step velocity
};

/// Coefficient of restitution of the walls.
inline constexpr float kWallDamping = 0.75f;

/// Reflection at wall coordinate `barrier` along `axis` (0 = x, 1 = y), as the starter's damp_reflect:
/// scale back the distance travelled since the collision, reflect, damp both components.
/// The scale-back moves both coordinates along the full-step velocity; after an x reflection in the same
/// step that velocity is already reversed, which can leave a particle ~1e-6 outside (docs/physics.md, the model).
template <class Real>
inline void damp_reflect(int axis, Real barrier, const Kinematics<Real>& p) {
  Real& xw = *p.pos[axis];
  Real& vw = *p.vel[axis];
  if (vw == 0) return;  // degenerate: no motion along the wall normal
  const Real t_bounce = (xw - barrier) / vw;
  *p.pos[0] -= (*p.vel[0] * (1 - static_cast<Real>(kWallDamping))) * t_bounce;
  *p.pos[1] -= (*p.vel[1] * (1 - static_cast<Real>(kWallDamping))) * t_bounce;
  xw = 2 * barrier - xw;
  vw = -vw;
  *p.vhalf[axis] = -*p.vhalf[axis];
  for (int d = 0; d < 2; ++d) {
    *p.vel[d] *= static_cast<Real>(kWallDamping);
    *p.vhalf[d] *= static_cast<Real>(kWallDamping);
  }
}

/// The four walls of the unit square, in the starter's order, each test seeing the previous one's result.
template <class Real>
inline void reflect_walls(const Kinematics<Real>& p) {
  if (*p.pos[0] < 0) damp_reflect<Real>(0, 0, p);
  if (*p.pos[0] > 1) damp_reflect<Real>(0, 1, p);
  if (*p.pos[1] < 0) damp_reflect<Real>(1, 0, p);
  if (*p.pos[1] > 1) damp_reflect<Real>(1, 1, p);
}

/// Calls f(std::true_type{}) when the run has walls, f(std::false_type{}) when not: once per step, so
/// that a wall-less scene's particle loop contains no wall code at all.
template <class F>
decltype(auto) with_walls(bool walls, F&& f) {
  if (walls) return std::forward<F>(f)(std::true_type{});
  return std::forward<F>(f)(std::false_type{});
}

/// Walls for the starter's interleaved arrays.
template <class Real>
inline void reflect_walls_arrays(std::size_t n, Real* x, Real* v, Real* vh) {
  for (std::size_t i = 0; i < n; ++i) {
    reflect_walls<Real>({{&x[2 * i], &x[2 * i + 1]}, {&v[2 * i], &v[2 * i + 1]}, {&vh[2 * i], &vh[2 * i + 1]}});
  }
}

}  // namespace sph
