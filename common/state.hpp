// The starter's simulation state (its sim_state_t): structure of arrays, x/v/vh/a interleaved as
// (x0, y0, x1, y1, ...), particles in the original (generation) order. Rungs up to PtrMath keep this
// vector as their state; later rungs keep their own layout and convert at load/store.
#pragma once

#include <cstddef>
#include <vector>

namespace sph {

template <class Real>
struct ParticleState {
  std::size_t n = 0;
  Real mass = 1;
  std::vector<Real> rho;   // n
  std::vector<Real> x;     // 2n positions
  std::vector<Real> vh;    // 2n half-step velocities
  std::vector<Real> v;     // 2n full-step velocities
  std::vector<Real> a;     // 2n accelerations
  std::vector<Real> drho;  // n density rates: only under --physics wcsph (continuity), empty otherwise

  explicit ParticleState(std::size_t count = 0) { resize(count); }

  void resize(std::size_t count) {
    n = count;
    rho.assign(count, Real(0));
    x.assign(2 * count, Real(0));
    vh.assign(2 * count, Real(0));
    v.assign(2 * count, Real(0));
    a.assign(2 * count, Real(0));
  }
};

/// The same state in another precision (positions, velocities, mass and all), value by value.
template <class To, class From>
ParticleState<To> convert_state(const ParticleState<From>& from) {
  ParticleState<To> to(from.n);
  to.mass = static_cast<To>(from.mass);
  auto copy = [](const std::vector<From>& src, std::vector<To>& dst) {
    for (std::size_t i = 0; i < src.size(); ++i) dst[i] = static_cast<To>(src[i]);
  };
  copy(from.rho, to.rho);
  copy(from.x, to.x);
  copy(from.vh, to.vh);
  copy(from.v, to.v);
  copy(from.a, to.a);
  to.drho.resize(from.drho.size());
  copy(from.drho, to.drho);
  return to;
}

}  // namespace sph
