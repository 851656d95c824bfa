#include "scene.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "reference.hpp"
#include "wcsph.hpp"

namespace sph {

namespace {

// The starter's indicators take float coordinates; the comparisons with 0.5, 0.3 and 0.25^2 are made
// in double, as C promotes them, which for these constants gives the same answers as in float.
bool dam_indicator(float x, float y) { return x < 0.5 && y < 0.5; }

bool circle_indicator(float x, float y, double cx, double cy) {
  const float dx = static_cast<float>(x - cx);
  const float dy = static_cast<float>(y - cy);
  const float r2 = dx * dx + dy * dy;
  return r2 < 0.25 * 0.25;
}

bool drop_indicator(float x, float y) { return circle_indicator(x, y, 0.5, 0.3); }

// The Martin & Moyce / Koshizuka & Oka geometry (docs/physics.md, facts used for validation): a column of width
// a = 0.25 and height 2a against the left wall, so the front position x_max / a is the tables' Z.
bool dam_mm_indicator(float x, float y) { return x < 0.25 && y < 0.5; }

// A tank filled to kStillDepth across its whole width: at rest, p = rho0 g (H - y).
bool still_indicator(float, float y) { return y < kStillDepth; }

// Buchner's column, 2H wide and H high, in the tank scaled to the unit box.
bool buchner_indicator(float x, float y) { return x < 2 * kBuchnerDepth && y < kBuchnerDepth; }

// A disc of fluid in the middle of the box, weightless: only pressure (and viscosity) act on it.
bool blob_indicator(float x, float y) { return circle_indicator(x, y, 0.5, 0.5); }

struct SceneEntry {
  Scene scene;
  const char* name;
  bool (*indicator)(float x, float y);
  double area;  // of the indicator's region, for the particle-count estimate
  Physics physics;
  const char* description;
  bool wcsph = true;  // the wcsph model runs it
};

constexpr double kQuarterDiscArea = 3.14159265358979 * 0.0625;

const SceneEntry kScenes[] = {
    {Scene::dam, "dam", dam_indicator, 0.25, {true, true, true}, "the starter's dam break, a 0.5 x 0.5 column"},
    {Scene::drop,
     "drop",
     drop_indicator,
     kQuarterDiscArea,
     {true, true, true},
     "the starter's unused circle: a disc of radius 0.25 at (0.5, 0.3) falling",
     false},
    {Scene::dam_mm,
     "dam-mm",
     dam_mm_indicator,
     0.125,
     {true, true, true},
     "a 0.25 x 0.5 column, the geometry of Martin & Moyce and Koshizuka & Oka"},
    {Scene::still,
     "still",
     still_indicator,
     kStillDepth,
     {true, true, true},
     "water at rest in the tank, 0.4 deep: hydrostatic pressure, nothing should move"},
    {Scene::blob,
     "blob",
     blob_indicator,
     kQuarterDiscArea,
     {false, true, false},
     "a weightless disc of radius 0.25 at the centre, no walls: pressure and viscosity only; "
     "with no surface tension it spreads, and leaves the box near t = 0.4 (exit 3)"},
    {Scene::buchner,
     "buchner",
     buchner_indicator,
     2 * kBuchnerDepth* kBuchnerDepth,
     {true, true, true},
     "Buchner's (2002) dam break, a 2H x H column in a 5.366H tank scaled to the box (H = 0.186), "
     "pressure sensors on the right wall"},
};

const SceneEntry& entry(Scene scene) {
  for (const SceneEntry& e : kScenes)
    if (e.scene == scene) return e;
  throw std::logic_error("scene without an entry in kScenes");
}

bool indicator(Scene scene, float x, float y) { return entry(scene).indicator(x, y); }

}  // namespace

const char* scene_name(Scene scene) { return entry(scene).name; }

bool scene_contains(Scene scene, double x, double y) {
  return entry(scene).indicator(static_cast<float>(x), static_cast<float>(y));
}

bool scene_runs_under(Scene scene, Model model) { return model == Model::starter || entry(scene).wcsph; }

std::string wcsph_scene_names() {
  std::string names;
  for (const SceneEntry& e : kScenes)
    if (e.wcsph) names += std::string(names.empty() ? "" : ", ") + e.name;
  return names;
}

Physics scene_physics(Scene scene) { return entry(scene).physics; }

const char* scene_description_text(Scene scene) { return entry(scene).description; }

std::optional<Scene> find_scene(const std::string& name) {
  for (const SceneEntry& e : kScenes)
    if (name == e.name) return e.scene;
  return std::nullopt;
}

std::vector<Scene> all_scenes() {
  std::vector<Scene> out;
  for (const SceneEntry& e : kScenes) out.push_back(e.scene);
  return out;
}

double estimate_particle_count(Scene scene, float h, double spacing_ratio) {
  const double per_axis = std::ceil(spacing_ratio / static_cast<double>(h)) + 1;
  // Lattice points inside the region, with a margin of one row and column for the rounding at its edges.
  return std::pow(std::sqrt(entry(scene).area) * per_axis + 2, 2);
}

template <class Real>
ParticleState<Real> place_particles(Scene scene, float h, double spacing_ratio) {
  const float hh = lattice_spacing(h, spacing_ratio);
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
void perturb_positions(ParticleState<Real>& state, float h, double eps, unsigned seed, double spacing_ratio) {
  if (eps <= 0) return;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double amplitude = eps * static_cast<double>(lattice_spacing(h, spacing_ratio));
  for (Real& x : state.x) x = static_cast<Real>(std::clamp(static_cast<double>(x) + amplitude * unit(rng), 0.0, 1.0));
}

template <class Real>
ParticleState<Real> initial_state(const Params& params) {
  if (params.model == Model::wcsph) return wcsph_initial_state<Real>(params);
  ParticleState<Real> state = place_particles<Real>(params.scene, params.h, params.spacing_ratio);
  normalise_mass(state, params);
  perturb_positions(state, params.h, params.perturb, params.seed, params.spacing_ratio);
  return state;
}

template ParticleState<float> place_particles<float>(Scene, float, double);
template ParticleState<double> place_particles<double>(Scene, float, double);
template void normalise_mass<float>(ParticleState<float>&, const Params&);
template void normalise_mass<double>(ParticleState<double>&, const Params&);
template void perturb_positions<float>(ParticleState<float>&, float, double, unsigned, double);
template void perturb_positions<double>(ParticleState<double>&, float, double, unsigned, double);
template ParticleState<float> initial_state<float>(const Params&);
template ParticleState<double> initial_state<double>(const Params&);

}  // namespace sph
