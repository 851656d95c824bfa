#include "scene.hpp"

#include <cmath>

#include "reference.hpp"

namespace sph {

namespace {

// The starter's indicators take float coordinates; the comparisons with 0.5, 0.3 and 0.25^2 are made
// in double, as C promotes them, which for these constants gives the same answers as in float.
bool dam_indicator(float x, float y) { return x < 0.5 && y < 0.5; }

bool drop_indicator(float x, float y) {
  const float dx = static_cast<float>(x - 0.5);
  const float dy = static_cast<float>(y - 0.3);
  const float r2 = dx * dx + dy * dy;
  return r2 < 0.25 * 0.25;
}

bool indicator(Scene scene, float x, float y) {
  switch (scene) {
    case Scene::dam:
      return dam_indicator(x, y);
    case Scene::drop:
      return drop_indicator(x, y);
  }
  return false;
}

}  // namespace

double estimate_particle_count(Scene scene, float h) {
  const double per_axis = std::ceil(1.3 / static_cast<double>(h)) + 1;
  const double fraction = scene == Scene::dam ? 0.25 : 3.14159265358979 * 0.0625;
  // Lattice points inside the region, with a margin of one row and column for the rounding at its edges.
  return std::pow(std::sqrt(fraction) * per_axis + 2, 2);
}

template <class Real>
ParticleState<Real> place_particles(Scene scene, float h) {
  const float hh = static_cast<float>(h / 1.3);
  ParticleState<Real> state;
  std::vector<Real> xs;
  for (float x = 0; x < 1; x += hh) {
    for (float y = 0; y < 1; y += hh) {
      if (indicator(scene, x, y)) {
        xs.push_back(static_cast<Real>(x));
        xs.push_back(static_cast<Real>(y));
      }
    }
  }
  state.resize(xs.size() / 2);
  state.x = std::move(xs);
  state.mass = 1;
  return state;
}

template <class Real>
void normalise_mass(ParticleState<Real>& state, const Params& params) {
  state.mass = 1;
  reference_density(state, params);
  const Real rho0 = params.rho0;
  Real sum_rho2 = 0;
  Real sum_rho = 0;
  for (std::size_t i = 0; i < state.n; ++i) {
    sum_rho2 += state.rho[i] * state.rho[i];
    sum_rho += state.rho[i];
  }
  state.mass *= ((rho0 * sum_rho) / sum_rho2);
}

template <class Real>
ParticleState<Real> initial_state(const Params& params) {
  ParticleState<Real> state = place_particles<Real>(params.scene, params.h);
  normalise_mass(state, params);
  return state;
}

template ParticleState<float> place_particles<float>(Scene, float);
template ParticleState<double> place_particles<double>(Scene, float);
template void normalise_mass<float>(ParticleState<float>&, const Params&);
template void normalise_mass<double>(ParticleState<double>&, const Params&);
template ParticleState<float> initial_state<float>(const Params&);
template ParticleState<double> initial_state<double>(const Params&);

}  // namespace sph
