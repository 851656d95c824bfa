// Run parameters and the command line shared by every rung.
//
// The starter's short flags and defaults (docs/physics.md, the command line) are kept exactly, since `make sweep`, the
// tests and anyone reproducing the report type them; the long options are ours. Every physical
// parameter is stored as float, as in the starter: the arithmetic of a bit-exact port depends on it.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "check.hpp"

namespace sph {

/// The scenes every rung can run (scene.cpp has their geometry and physics). `dam` is the starter's only
/// scene; `drop` is its unused circle indicator; the others are ours.
enum class Scene { dam, drop, dam_mm, still, blob, buchner };

/// The physics model of a run (--physics): the starter's, bit-exact and the default, or the weakly compressible
/// model of common/wcsph.hpp, which converges. A rung implements one of them (its registry gate says which).
enum class Model { starter, wcsph };
const char* model_name(Model model);

/// The physics a run models. A scene declares it; a term whose coefficient is zero on the command line
/// (-v 0, -g 0) is dropped too. Viscosity selects the compiled pair kernel (kernels.hpp, PairTerms);
/// gravity and walls are per-particle work, decided once per step.
struct Physics {
  bool gravity = true;
  bool viscosity = true;
  bool walls = true;
};

const char* scene_name(Scene scene);
/// What the scene models (before the command line's zero coefficients are taken into account).
Physics scene_physics(Scene scene);

/// The starter's kernel-to-spacing ratio h / hh (its lattice spacing is h / 1.3): about four neighbours
/// within h. --spacing-ratio accepts [kMinSpacingRatio, kMaxSpacingRatio].
inline constexpr double kStarterSpacingRatio = 1.3;
inline constexpr double kMinSpacingRatio = 1;
inline constexpr double kMaxSpacingRatio = 4;
/// Under wcsph, R = h / dp: 1.5 by default (about 24 neighbours within the support 2h). The accepted range is
/// where the consistent pressure gradient on a linear field is within 1% on square and hexagonal lattices
/// (tests/test_wcsph.cpp; at 1.3 it is below 0.98 on a square lattice).
inline constexpr double kWcsphSpacingRatio = 1.5;
inline constexpr double kWcsphMinSpacingRatio = 1.4;
inline constexpr double kWcsphMaxSpacingRatio = 2.5;
/// Under wcsph: Monaghan's artificial viscosity alpha (--alpha) and the delta-SPH coefficient (--delta).
inline constexpr float kDefaultAlpha = 0.02f;
inline constexpr float kMaxAlpha = 1;
inline constexpr float kDefaultDelta = 0.1f;
inline constexpr float kMaxDelta = 1;

/// The KdTree rung's leaf capacity (--leaf-size) by default, and the largest accepted. See variants/kdtree.cpp
/// for the choice.
inline constexpr int kDefaultLeafSize = 8;
inline constexpr int kMaxLeafSize = 1 << 30;
/// Evict (variants/evict.hpp): re-grid every K steps, boxes of side >= h (1 + M). K = 10 and M = 0.2 are the
/// report's idea at a first guess (not measured: make bench-evict sweeps both); the accepted ranges are
/// 1 <= K <= kMaxEvictEvery and 0 <= M <= kMaxEvictMargin.
inline constexpr int kDefaultEvictEvery = 10;
inline constexpr int kMaxEvictEvery = 100000;
inline constexpr float kDefaultEvictMargin = 0.2f;
inline constexpr float kMaxEvictMargin = 2.0f;

struct Params {
  std::string output = "run.out";  // -o
  int frames = 400;                // -F: frames written, frame 0 (the initial state) included
  int steps_per_frame = 100;       // -f
  float dt = 1e-4f;                // -t
  float h = 5e-2f;                 // -s: particle size = interaction radius
  float rho0 = 1000.0f;            // -d
  float k = 1e3f;                  // -k: bulk modulus
  float mu = 0.1f;                 // -v: dynamic viscosity
  float g = 9.8f;                  // -g: gravity strength

  Scene scene = Scene::dam;  // --scene
  float skin = 0.3f;         // --skin: neighbour-list skin as a fraction of h (list rungs; measured default)
  float box_scale = 1;       // --box-scale: boxes of side box_scale x the search radius (h, or R for lists)
  int threads = 0;           // --threads; 0 = leave OMP_NUM_THREADS / the OpenMP default alone
  std::string observables;   // --observables: per-frame CSV of observables ("" = none)
  std::string final_state;   // --final-state: the last frame's particles as CSV ("" = none)
  double perturb = 0;        // --perturb: initial positions moved by up to this many lattice spacings
  unsigned seed = 1;         // --seed: of that perturbation (an ensemble is runs with different seeds)
  int evict_every = kDefaultEvictEvery;         // --evict-every: Evict's re-grid period in steps
  float evict_margin = kDefaultEvictMargin;     // --evict-margin: Evict's box margin as a fraction of h
  double spacing_ratio = kStarterSpacingRatio;  // --spacing-ratio: h over the initial lattice spacing
  int leaf_size = kDefaultLeafSize;             // --leaf-size: the most particles in a leaf of the KdTree rung
  std::string checkpoint;                       // --checkpoint: where to write checkpoints ("" = none)
  long long checkpoint_every = 0;               // --checkpoint-every: steps between them (0: only at a stop signal)
  std::string restart;                          // --restart: the checkpoint this run continues ("" = a new run)
  bool json = false;                            // --json: one JSON object as the last line of stdout
  bool write_output = true;                     // --no-output turns frame writing off (timing, Cachegrind)
  bool progress = false;                        // --progress: frame counter on stderr (also on when stderr is a tty)
  Model model = Model::starter;                 // --physics
  float alpha = kDefaultAlpha;                  // --alpha: wcsph's artificial viscosity
  float delta = kDefaultDelta;                  // --delta: wcsph's density diffusion

  /// The terms this run computes: the scene's declaration, less any term whose coefficient is zero.
  [[nodiscard]] Physics physics() const {
    Physics p = scene_physics(scene);
    p.gravity = p.gravity && g != 0;
    p.viscosity = p.viscosity && (model == Model::wcsph ? alpha != 0 : mu != 0);
    return p;
  }

  /// The side the grid rungs ask their boxes to have: h scaled by --box-scale (exactly h at the default 1).
  /// GridGeometry then fits floor(1 / (side + epsilon)) boxes per axis (common/grid.hpp).
  [[nodiscard]] float grid_box_side() const {
    return static_cast<float>(static_cast<double>(h) * static_cast<double>(box_scale));
  }

  /// What the state check allows after a step of this run (common/check.hpp).
  [[nodiscard]] CheckLimits check_limits() const {
    return CheckLimits{static_cast<double>(dt), static_cast<double>(h), physics().walls};
  }

  /// The acoustic (Courant) number c0 dt / h with c0 = sqrt(k) (wcsph: its own c0): the step limit that binds
  /// (docs/physics.md: facts used for validation).
  [[nodiscard]] double acoustic_number() const;

  /// Switches to the wcsph model with its defaults (R = 1.5, dt at Courant number 0.2), as `--physics wcsph` with
  /// no -t or --spacing-ratio does; for code that builds Params directly (tests, benchmarks).
  void use_wcsph();

  /// "dam at h = 0.05", for messages.
  [[nodiscard]] std::string scene_description() const;

  /// Total steps of the run: the start step, then steps_per_frame for every frame after frame 0.
  [[nodiscard]] long long total_steps() const { return 1 + static_cast<long long>(frames - 1) * steps_per_frame; }
};

/// Bad input: the message names the flag, the value and the accepted range. Exit status 2.
class BadInput : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What the command line asked for besides a run.
enum class Request { run, help, list };

struct CommandLine {
  Params params;
  Request request = Request::run;
};

/// Parses and validates argv; throws BadInput on the first bad flag or value, before any work. `rung_model` is the
/// model of the rung that parses (the default of --physics).
CommandLine parse_command_line(int argc, const char* const* argv, Model rung_model = Model::starter);

/// Range checks (docs/physics.md, the command line) on an already parsed Params (also used by code that builds Params
/// directly, such as the tests and the benchmark harness).
void validate(const Params& params);

/// Usage text for `program` (the executable name).
std::string usage(const std::string& program, Model rung_model = Model::starter);

/// Strict number parsing: the whole string must be a finite number. Throws BadInput naming `flag`.
double parse_real(const std::string& flag, const std::string& text);
long long parse_integer(const std::string& flag, const std::string& text);

/// Throws the one form of refusal every command line here uses: "FLAG got 'VALUE'; accepted: ACCEPTED".
[[noreturn]] void refuse(const std::string& flag, const std::string& value, const std::string& accepted);

/// A --leaf-size value, parsed and range-checked the same way by every tool that takes one.
int parse_leaf_size(const std::string& flag, const std::string& text);

/// A --spacing-ratio value, parsed and range-checked the same way by every tool that takes one.
double parse_spacing_ratio(const std::string& flag, const std::string& text);

/// --evict-every and --evict-margin values, parsed and range-checked the same way by every tool that takes
/// them (the rungs' command line and sph_bench).
int parse_evict_every(const std::string& flag, const std::string& text);
float parse_evict_margin(const std::string& flag, const std::string& text);

/// --skin and --box-scale values, parsed and range-checked the same way by every tool that takes them.
float parse_skin(const std::string& flag, const std::string& text);
float parse_box_scale(const std::string& flag, const std::string& text);

/// The rung options: the Params fields beyond the starter's that a rung family (or the particles' placement)
/// reads, --skin, --box-scale, --spacing-ratio, --leaf-size, --evict-every and --evict-margin. Sets the one that
/// `flag` names from `value`, parsed and range-checked as above; false when `flag` names none of them. The rungs'
/// command line and sph_bench both take them through here, so the two accept the same and refuse alike.
bool set_rung_option(Params& params, const std::string& flag, const std::string& value);

}  // namespace sph
