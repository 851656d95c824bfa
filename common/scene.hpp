// Initial conditions (docs/physics.md, the model): the starter's lattice, its two indicators, mass normalisation.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "params.hpp"
#include "state.hpp"

namespace sph {

/// Depth H of the `still` scene's water (its free surface at rest).
inline constexpr double kStillDepth = 0.4;
/// The `buchner` scene: Buchner's (2002) tank, 5.366 H long, scaled to the unit box, so H = 1 / 5.366; the column
/// is 2H wide and H high against the left wall, the pressure sensors on the right wall (observables.hpp).
inline constexpr double kBuchnerTankLength = 5.366;
inline constexpr double kBuchnerDepth = 1 / kBuchnerTankLength;

/// Whether (x, y) is inside the scene's initial fluid region (its indicator).
bool scene_contains(Scene scene, double x, double y);
/// Whether a model runs the scene (the wcsph model needs a water height or the blob's initial velocity).
bool scene_runs_under(Scene scene, Model model);
/// The scenes the wcsph model runs, comma-separated, for messages.
std::string wcsph_scene_names();

/// One line saying what the scene is, for --help and --list-scenes.
const char* scene_description_text(Scene scene);
/// The scene called `name` on the command line ("dam-mm"), if any.
std::optional<Scene> find_scene(const std::string& name);
/// Every scene, in the order --help lists them.
std::vector<Scene> all_scenes();

/// The lattice spacing for kernel radius h and ratio h / hh, computed as the starter does, (float)(h / 1.3):
/// the default ratio gives the starter's bits; a larger one packs more particles into every kernel
/// (--spacing-ratio: 2 gives about 12 neighbours within h, 3 about 28).
inline float lattice_spacing(float h, double spacing_ratio = kStarterSpacingRatio) {
  return static_cast<float>(h / spacing_ratio);
}

/// Upper estimate of the particle count of a scene at size h, without placing anything
/// (used to refuse a run that would not fit memory before any work).
double estimate_particle_count(Scene scene, float h, double spacing_ratio = kStarterSpacingRatio);

/// Places the scene's particles on the starter's lattice: spacing hh = lattice_spacing(h, ratio), x outer, y
/// inner, float accumulation, kept where the scene's indicator holds; velocities zero; mass 1 (not yet
/// normalised).
template <class Real>
ParticleState<Real> place_particles(Scene scene, float h, double spacing_ratio = kStarterSpacingRatio);

/// The starter's normalize_mass: m = 1, densities, then m *= rho0 * sum(rho) / sum(rho^2) with float
/// accumulators in index order. The densities are computed by reference_density (reference.hpp),
/// bit-identical to the O(n^2) loop, so this costs O(n) at any size.
template <class Real>
void normalise_mass(ParticleState<Real>& state, const Params& params);

/// Moves every coordinate by a uniform random amount in [-eps, eps] lattice spacings, clamped to the unit
/// square; the same (eps, seed) gives the same state in every rung and precision.
template <class Real>
void perturb_positions(ParticleState<Real>& state, float h, double eps, unsigned seed,
                       double spacing_ratio = kStarterSpacingRatio);

/// Both of the above: the initial state every rung starts from (under wcsph, wcsph_initial_state).
template <class Real>
ParticleState<Real> initial_state(const Params& params);

}  // namespace sph
