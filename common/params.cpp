#include "params.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <sstream>

#include "memory.hpp"
#include "scene.hpp"
#include "wcsph.hpp"

namespace sph {

const char* model_name(Model model) { return model == Model::wcsph ? "wcsph" : "starter"; }

double Params::acoustic_number() const {
  if (model == Model::wcsph) return wcsph_courant_number(*this);
  return std::sqrt(static_cast<double>(k)) * static_cast<double>(dt) / static_cast<double>(h);
}

void Params::use_wcsph() {
  model = Model::wcsph;
  spacing_ratio = kWcsphSpacingRatio;
  dt = static_cast<float>(wcsph_default_dt(*this));
}

std::string Params::scene_description() const {
  std::ostringstream out;
  out << scene_name(scene) << " at h = " << h;
  return out.str();
}

void refuse(const std::string& flag, const std::string& value, const std::string& accepted) {
  throw BadInput(flag + " got '" + value + "'; accepted: " + accepted);
}

namespace {

constexpr const char* kLeafSizeRange = "an integer, 1 <= L <= 2^30 (particles per leaf)";
constexpr const char* kSkinRange = "0 <= skin <= 2 (fractions of h)";
constexpr const char* kBoxScaleRange = "1 <= S <= 4 (box side over the search radius)";

std::string format_value(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

std::string scene_names() {
  std::string names;
  for (Scene scene : all_scenes()) names += std::string(names.empty() ? "" : ", ") + scene_name(scene);
  return names;
}

/// A number for a float parameter: refused outside float range.
float parse_float(const std::string& flag, const std::string& text) {
  const double parsed = parse_real(flag, text);
  if (std::fabs(parsed) > 3.0e38) refuse(flag, text, "a number in float range");
  return static_cast<float>(parsed);
}

Scene parse_scene(const std::string& text) {
  if (const std::optional<Scene> scene = find_scene(text)) return *scene;
  refuse("--scene", text, scene_names() + " (see --help)");
}

}  // namespace

double parse_spacing_ratio(const std::string& flag, const std::string& text) {
  const double ratio = parse_real(flag, text);
  if (!(ratio >= kMinSpacingRatio && ratio <= kMaxSpacingRatio))
    refuse(flag, text, "1 <= R <= 4 (h over the initial lattice spacing)");
  return ratio;
}

int parse_leaf_size(const std::string& flag, const std::string& text) {
  const long long size = parse_integer(flag, text);
  if (size < 1 || size > kMaxLeafSize) refuse(flag, text, kLeafSizeRange);
  return static_cast<int>(size);
}

namespace {
const char* const kEvictEveryRange = "an integer 1 <= K <= 100000 (steps between re-grids)";
const char* const kEvictMarginRange = "0 <= M <= 2 (fractions of h)";
}  // namespace

int parse_evict_every(const std::string& flag, const std::string& text) {
  const long long every = parse_integer(flag, text);
  if (every < 1 || every > kMaxEvictEvery) refuse(flag, text, kEvictEveryRange);
  return static_cast<int>(every);
}

float parse_evict_margin(const std::string& flag, const std::string& text) {
  const double margin = parse_real(flag, text);
  if (!(margin >= 0 && margin <= kMaxEvictMargin)) refuse(flag, text, kEvictMarginRange);
  return static_cast<float>(margin);
}

float parse_skin(const std::string& flag, const std::string& text) {
  const float skin = parse_float(flag, text);
  if (!(skin >= 0 && skin <= 2)) refuse(flag, text, kSkinRange);
  return skin;
}

float parse_box_scale(const std::string& flag, const std::string& text) {
  const float scale = parse_float(flag, text);
  if (!(scale >= 1 && scale <= 4)) refuse(flag, text, kBoxScaleRange);
  return scale;
}

bool set_rung_option(Params& p, const std::string& flag, const std::string& value) {
  if (flag == "--skin") {
    p.skin = parse_skin(flag, value);
  } else if (flag == "--box-scale") {
    p.box_scale = parse_box_scale(flag, value);
  } else if (flag == "--spacing-ratio") {
    p.spacing_ratio = parse_spacing_ratio(flag, value);
  } else if (flag == "--leaf-size") {
    p.leaf_size = parse_leaf_size(flag, value);
  } else if (flag == "--evict-every") {
    p.evict_every = parse_evict_every(flag, value);
  } else if (flag == "--evict-margin") {
    p.evict_margin = parse_evict_margin(flag, value);
  } else {
    return false;
  }
  return true;
}

double parse_real(const std::string& flag, const std::string& text) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(begin, &end);
  if (text.empty() || end == begin || *end != '\0') refuse(flag, text, "a number such as 0.05 or 1e-4");
  if (errno == ERANGE || !std::isfinite(value)) refuse(flag, text, "a finite number in float range");
  return value;
}

long long parse_integer(const std::string& flag, const std::string& text) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const long long value = std::strtoll(begin, &end, 10);
  if (text.empty() || end == begin || *end != '\0') refuse(flag, text, "a whole number such as 400");
  if (errno == ERANGE) refuse(flag, text, "a whole number of reasonable size");
  return value;
}

namespace {

/// The wcsph model's own limits (common/wcsph.hpp): the scenes it runs, its spacing ratios, its time step.
void validate_wcsph(const Params& p) {
  if (!scene_runs_under(p.scene, Model::wcsph))
    refuse("--scene", scene_name(p.scene),
           std::string("a scene the wcsph model runs (") + wcsph_scene_names() +
               "): this one starts in free fall, with no water height to set c0 and the hydrostatic start");
  if (!(p.spacing_ratio >= kWcsphMinSpacingRatio && p.spacing_ratio <= kWcsphMaxSpacingRatio))
    refuse("--spacing-ratio", format_value(p.spacing_ratio),
           "1.4 <= R <= 2.5 under --physics wcsph (h over the spacing dp; where its pressure gradient is within 1%)");
  if (scene_physics(p.scene).gravity && !(p.g > 0))
    refuse("-g (gravity)", format_value(p.g), "g > 0 under --physics wcsph: c0 = 20 sqrt(g H) in a gravity scene");
  const double courant = wcsph_courant_number(p);
  if (!(courant <= kWcsphMaxCourant)) {
    std::ostringstream accepted;
    accepted << "c0 dt / h <= " << kWcsphMaxCourant << " under --physics wcsph, here " << courant
             << " (c0 = " << wcsph_sound_speed(p) << " m/s): -t at most "
             << kWcsphMaxCourant * p.h / wcsph_sound_speed(p) << "; leave -t out for the default, "
             << wcsph_default_dt(p);
    refuse("-t (time step dt)", format_value(p.dt), accepted.str());
  }
}

}  // namespace

void validate(const Params& p) {
  // Each test names the flag as the user typed it and states the accepted range.
  if (!(p.h > 0 && p.h <= 1)) refuse("-s (particle size h)", format_value(p.h), "0 < h <= 1");
  if (!(p.dt > 0)) refuse("-t (time step dt)", format_value(p.dt), "dt > 0");
  if (p.frames < 1) refuse("-F (frames)", format_value(p.frames), "an integer >= 1");
  if (p.steps_per_frame < 1) refuse("-f (steps per frame)", format_value(p.steps_per_frame), "an integer >= 1");
  if (!(p.rho0 > 0)) refuse("-d (reference density rho0)", format_value(p.rho0), "rho0 > 0");
  if (!(p.k >= 0)) refuse("-k (bulk modulus)", format_value(p.k), "k >= 0");
  if (!(p.mu >= 0)) refuse("-v (viscosity)", format_value(p.mu), "mu >= 0");
  if (!(p.skin >= 0 && p.skin <= 2)) refuse("--skin", format_value(p.skin), kSkinRange);
  if (!(p.box_scale >= 1 && p.box_scale <= 4)) refuse("--box-scale", format_value(p.box_scale), kBoxScaleRange);
  if (!(p.leaf_size >= 1 && p.leaf_size <= kMaxLeafSize))
    refuse("--leaf-size", format_value(p.leaf_size), kLeafSizeRange);
  if (p.evict_every < 1 || p.evict_every > kMaxEvictEvery)
    refuse("--evict-every", format_value(p.evict_every), kEvictEveryRange);
  if (!(p.evict_margin >= 0 && p.evict_margin <= kMaxEvictMargin))
    refuse("--evict-margin", format_value(p.evict_margin), kEvictMarginRange);
  if (p.threads < 0) refuse("--threads", format_value(p.threads), "an integer >= 1");
  if (!(p.alpha >= 0 && p.alpha <= kMaxAlpha)) refuse("--alpha", format_value(p.alpha), "0 <= alpha <= 1");
  if (!(p.delta >= 0 && p.delta <= kMaxDelta)) refuse("--delta", format_value(p.delta), "0 <= delta <= 1");
  if (p.model == Model::wcsph) validate_wcsph(p);
  if (static_cast<double>(p.frames) * p.steps_per_frame > 1e12)
    refuse("-F x -f (total steps)", format_value(static_cast<double>(p.frames) * p.steps_per_frame),
           "at most 1e12 steps");

  // The initial lattice (docs/physics.md, the model) accumulates x += h/1.3 in float: below a spacing of a few float
  // ulps of 1.0 the loop would never reach 1. The memory check below refuses such sizes long before that, but keep the
  // arithmetic limit explicit.
  const float spacing = lattice_spacing(p.h, p.spacing_ratio);
  if (!(spacing > 1e-6f))
    refuse("-s (particle size h)", format_value(p.h), "h > 1e-6 x the spacing ratio (lattice spacing in float)");

  const double particles = estimate_particle_count(p.scene, p.h, p.spacing_ratio) +
                           (p.model == Model::wcsph ? 4.0 * wcsph_wall_layers(p) * (1 / wcsph_spacing(p) + 8) : 0.0);
  const double bytes = particles * kBytesPerParticleEstimate;
  const double budget = memory_budget_bytes();
  if (particles > 2147483647.0 || bytes > budget) {
    std::ostringstream accepted;
    accepted << "a size whose particles fit memory; -s " << p.h << " places about " << particles << " particles, about "
             << bytes / (1 << 30) << " GiB, over the budget of " << budget / (1 << 30)
             << " GiB (half the physical memory); use a larger -s";
    refuse("-s (particle size h)", format_value(p.h), accepted.str());
  }
}

CommandLine parse_command_line(int argc, const char* const* argv, Model rung_model) {
  CommandLine cl;
  Params& p = cl.params;
  p.model = rung_model;

  struct Option {
    const char* short_name;  // "-s", or nullptr
    const char* long_name;   // "--size"
    bool takes_value;
    std::function<void(const std::string& flag, const std::string& value)> apply;
  };
  auto real_into = [](float& target) {
    return [&target](const std::string& flag, const std::string& value) { target = parse_float(flag, value); };
  };
  auto rung_option = [&p](const std::string& flag, const std::string& value) { set_rung_option(p, flag, value); };
  auto int_into = [](int& target) {
    return [&target](const std::string& flag, const std::string& value) {
      const long long parsed = parse_integer(flag, value);
      if (parsed < -2147483647LL || parsed > 2147483647LL) refuse(flag, value, "a whole number below 2^31");
      target = static_cast<int>(parsed);
    };
  };
  auto set_flag = [](bool& target, bool to) {
    return [&target, to](const std::string&, const std::string&) { target = to; };
  };

  std::vector<std::string> given;  // the flags on the command line, as typed (short where there is one)
  auto was_given = [&given](const char* flag) { return std::find(given.begin(), given.end(), flag) != given.end(); };
  const std::vector<Option> options = {
      {"-o", "--output", true,
       [&](const std::string& flag, const std::string& v) {
         if (v.empty()) refuse(flag, v, "a file path");
         p.output = v;
       }},
      {"-F", "--frames", true, int_into(p.frames)},
      {"-f", "--steps-per-frame", true, int_into(p.steps_per_frame)},
      {"-t", "--dt", true, real_into(p.dt)},
      {"-s", "--size", true, real_into(p.h)},
      {"-d", "--rho0", true, real_into(p.rho0)},
      {"-k", "--bulk-modulus", true, real_into(p.k)},
      {"-v", "--viscosity", true, real_into(p.mu)},
      {"-g", "--gravity", true, real_into(p.g)},
      {nullptr, "--scene", true, [&](const std::string&, const std::string& v) { p.scene = parse_scene(v); }},
      {nullptr, "--physics", true,
       [&](const std::string& flag, const std::string& v) {
         if (v == "starter") {
           p.model = Model::starter;
         } else if (v == "wcsph") {
           p.model = Model::wcsph;
         } else {
           refuse(flag, v, "starter (the default: the report's physics, bit-exact) or wcsph (common/wcsph.hpp)");
         }
       }},
      {nullptr, "--alpha", true, real_into(p.alpha)},
      {nullptr, "--delta", true, real_into(p.delta)},
      {nullptr, "--skin", true, rung_option},
      {nullptr, "--box-scale", true, rung_option},
      {nullptr, "--leaf-size", true, rung_option},
      {nullptr, "--evict-every", true, rung_option},
      {nullptr, "--evict-margin", true, rung_option},
      {nullptr, "--threads", true,
       [&](const std::string& flag, const std::string& v) {
         int_into(p.threads)(flag, v);
         if (p.threads < 1) refuse(flag, v, "an integer >= 1");
       }},
      {nullptr, "--observables", true,
       [&](const std::string& flag, const std::string& v) {
         if (v.empty()) refuse(flag, v, "a file path");
         p.observables = v;
       }},
      {nullptr, "--final-state", true,
       [&](const std::string& flag, const std::string& v) {
         if (v.empty()) refuse(flag, v, "a file path");
         p.final_state = v;
       }},
      {nullptr, "--perturb", true,
       [&](const std::string& flag, const std::string& v) {
         p.perturb = parse_real(flag, v);
         if (!(p.perturb >= 0 && p.perturb <= 0.5)) refuse(flag, v, "0 <= EPS <= 0.5 (lattice spacings)");
       }},
      {nullptr, "--spacing-ratio", true, rung_option},
      {nullptr, "--seed", true,
       [&](const std::string& flag, const std::string& v) {
         const long long seed = parse_integer(flag, v);
         if (seed < 0 || seed > 4294967295LL) refuse(flag, v, "an integer in [0, 2^32)");
         p.seed = static_cast<unsigned>(seed);
       }},
      {nullptr, "--checkpoint", true,
       [&](const std::string& flag, const std::string& v) {
         if (v.empty()) refuse(flag, v, "a file path");
         p.checkpoint = v;
       }},
      {nullptr, "--checkpoint-every", true,
       [&](const std::string& flag, const std::string& v) {
         p.checkpoint_every = parse_integer(flag, v);
         if (p.checkpoint_every < 1) refuse(flag, v, "a whole number of steps >= 1");
       }},
      {nullptr, "--restart", true,
       [&](const std::string& flag, const std::string& v) {
         if (v.empty()) refuse(flag, v, "a checkpoint file (written by --checkpoint)");
         p.restart = v;
       }},
      {nullptr, "--json", false, set_flag(p.json, true)},
      {nullptr, "--no-output", false, set_flag(p.write_output, false)},
      {nullptr, "--progress", false, set_flag(p.progress, true)},
      {"-h", "--help", false, [&](const std::string&, const std::string&) { cl.request = Request::help; }},
      {nullptr, "--list", false, [&](const std::string&, const std::string&) { cl.request = Request::list; }},
  };

  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const Option* match = nullptr;
    std::string value;
    bool value_attached = false;
    for (const Option& option : options) {
      const std::string long_name = option.long_name;
      if (arg == long_name || (option.short_name && arg == option.short_name)) {
        match = &option;
      } else if (arg.rfind(long_name + "=", 0) == 0) {
        match = &option, value = arg.substr(long_name.size() + 1), value_attached = true;
      } else if (option.takes_value && option.short_name && arg.size() > 2 && arg.rfind(option.short_name, 0) == 0) {
        match = &option, value = arg.substr(2), value_attached = true;  // getopt style: -s0.02
      }
      if (match) break;
    }
    if (!match) throw BadInput("unknown option '" + arg + "'");
    const std::string flag = match->short_name ? match->short_name : match->long_name;
    if (match->takes_value && !value_attached) {
      if (i + 1 >= argc) throw BadInput(flag + " needs a value");
      value = argv[++i];
    } else if (!match->takes_value && value_attached) {
      throw BadInput(flag + " takes no value");
    }
    match->apply(flag, value);
    given.push_back(flag);
  }
  // Each model reads its own flags; one given to the other model would be silently ignored, so say so instead.
  if (p.model == Model::wcsph) {
    for (const char* flag : {"-k", "-v"})
      if (was_given(flag))
        throw BadInput(
            std::string(flag) +
            " is the starter's; under --physics wcsph the stiffness is B = c0^2 rho0 / 7 with c0 = 20 sqrt(g H) "
            "from the scene, and the viscosity is --alpha: drop " +
            flag);
    if (!was_given("--spacing-ratio")) p.spacing_ratio = kWcsphSpacingRatio;
    if (!was_given("-t")) p.dt = static_cast<float>(wcsph_default_dt(p));
  } else {
    for (const char* flag : {"--alpha", "--delta"})
      if (was_given(flag))
        throw BadInput(std::string(flag) + " belongs to --physics wcsph; the starter's model has no such term");
  }
  // A weightless scene with -g would silently ignore it; say so instead.
  if (was_given("-g") && !scene_physics(p.scene).gravity && p.g != 0)
    refuse("-g (gravity)", format_value(p.g),
           std::string("0 or no -g: scene ") + scene_name(p.scene) + " is weightless (it declares no gravity)");
  if (was_given("--checkpoint-every") && p.checkpoint.empty())
    throw BadInput("--checkpoint-every needs --checkpoint FILE: where to write the checkpoints");
  if (cl.request == Request::run) validate(p);
  return cl;
}

std::string usage(const std::string& program, Model rung_model) {
  std::ostringstream out;
  const Params d;
  out << "Usage: " << program << " [options]\n"
      << "2D SPH dam break (CS 5220 starter physics), one rung of the optimisation ladder.\n\n"
      << "Starter flags (defaults as in the starter):\n"
      << "  -o, --output FILE          output file in SPHView01 format (default " << d.output << "), and beside it\n"
      << "                             FILE.json, the run's parameters for the readers (docs/physics.md)\n"
      << "  -F, --frames N             frames written, frame 0 included (default " << d.frames << ")\n"
      << "  -f, --steps-per-frame N    time steps per frame (default " << d.steps_per_frame << ")\n"
      << "  -t, --dt DT                time step (default " << d.dt << ")\n"
      << "  -s, --size H               particle size = interaction radius, 0 < H <= 1 (default " << d.h << ")\n"
      << "  -d, --rho0 RHO0            reference density (default " << d.rho0 << ")\n"
      << "  -k, --bulk-modulus K       bulk modulus (default " << d.k << ")\n"
      << "  -v, --viscosity MU         dynamic viscosity (default " << d.mu << ")\n"
      << "  -g, --gravity G            gravity strength (default " << d.g << ")\n"
      << "  -h, --help                 this text\n\n"
      << "Our options:\n"
      << "      --scene NAME           the scene (default dam); each models only the physics it lists:\n";
  for (Scene scene : all_scenes()) {
    const Physics ph = scene_physics(scene);
    std::string terms = "pressure";
    if (ph.viscosity) terms += ", viscosity";
    if (ph.gravity) terms += ", gravity";
    if (ph.walls) terms += ", walls";
    out << "                               " << scene_name(scene) << ": " << scene_description_text(scene) << " ["
        << terms << "]\n";
  }
  out << "                             -v 0 or -g 0 drops that term too (an inviscid kernel is compiled apart)\n"
      << "      --physics MODEL        starter or wcsph (default: this rung's, " << model_name(rung_model) << ").\n"
      << "                             starter: the report's model, bit-exact; wcsph: Wendland C2 kernel with\n"
      << "                             support 2h, Tait equation of state (c0 = 20 sqrt(g H)), delta-SPH density\n"
      << "                             diffusion, artificial viscosity, wall particles (docs/wcsph.md). Under wcsph\n"
      << "                             -s is the smoothing length h, the spacing is dp = h / R, -k and -v are "
         "refused,\n"
      << "                             and -t defaults to c0 dt / h = 0.2 (at most 1). Scenes: dam, dam-mm, still,\n"
      << "                             blob (an elliptical drop: v = (x - 1/2, 1/2 - y) per second), buchner\n"
      << "      --alpha A              wcsph: artificial viscosity, 0 <= A <= 1 (default " << d.alpha << ")\n"
      << "      --delta D              wcsph: delta-SPH density diffusion, 0 <= D <= 1 (default " << d.delta << ")\n"
      << "      --observables FILE     also write per-frame energies, centre of mass, front and density (CSV)\n"
      << "      --perturb EPS          move each initial coordinate by a uniform random amount in +-EPS lattice\n"
      << "                             spacings (after mass normalisation; for ensembles, e.g. 1e-6)\n"
      << "      --seed N               the perturbation's random seed (default 1)\n"
      << "      --spacing-ratio R      h over the initial lattice spacing (default 1.3, the starter's: about 4\n"
      << "                             neighbours within h; 2: about 12, 3: about 28; 1 <= R <= 4); under wcsph\n"
      << "                             default 1.5 (about 24 neighbours within 2h), 1.4 <= R <= 2.5\n"
      << "      --final-state FILE     also write the last frame's particles: id,x,y,vx,vy,rho,p (CSV;\n"
      << "                             after a failed check, the state it refused)\n"
      << "      --skin S               neighbour-list rungs: lists hold pairs within (1 + S) h and are rebuilt\n"
      << "                             when a particle has moved S h / 2 since the last build (default " << d.skin
      << ")\n"
      << "      --box-scale S          binned rungs: boxes of side S x h (list rungs' build: S x (1 + skin) h),\n"
      << "                             so each box meets more candidates but the grid has fewer boxes\n"
      << "                             (default 1, the report's; 1 <= S <= 4; make bench-boxsize)\n"
      << "      --leaf-size L          the kdtree rung: a leaf holds at most L particles, 1 <= L <= 2^30 (default "
      << d.leaf_size << ")\n"
      << "      --evict-every K        evict: re-grid every K steps, 1 <= K <= 100000 (default " << d.evict_every
      << ")\n"
      << "      --evict-margin M       evict: boxes of side >= (1 + M) h; a particle more than M h / 2 outside its\n"
      << "                             box goes on the eviction list until the next re-grid; 0 <= M <= 2 (default "
      << d.evict_margin << ")\n"
      << "      --threads N            OpenMP threads for parallel rungs (default: OMP_NUM_THREADS)\n"
      << "      --checkpoint FILE      write a checkpoint to FILE (replaced atomically) every --checkpoint-every\n"
      << "                             steps and when SIGINT or SIGTERM stops the run\n"
      << "      --checkpoint-every N   steps between checkpoints (default: only at a stop)\n"
      << "      --restart FILE         continue the run a checkpoint holds: the same rung, build and parameters\n"
      << "                             (-F may be larger); -o and --observables are cut back to the checkpoint's\n"
      << "                             whole frames and appended to, so they end as the uninterrupted run's\n"
      << "      --json                 print one JSON summary object as the last line of stdout\n"
      << "      --no-output            write no frames (for timing and Cachegrind)\n"
      << "      --progress             show frame progress on stderr (on by default when it is a tty)\n"
      << "      --list                 print the registry of rungs and exit\n\n"
      << "Stability: the acoustic limit c0*dt/h <= ~0.25 with c0 = sqrt(k); at dt = 1e-4 keep h >= ~0.013.\n"
      << "Exit status: 0 ok, 2 bad input (nothing run), 3 the state check failed (frames so far kept), 4 a frame\n"
      << "could not be written (a full disk: the frames before it kept), 130 / 143 stopped by SIGINT / SIGTERM at a\n"
      << "step boundary (whole frames kept). A file that ends in a partial frame (a run killed while writing one)\n"
      << "is read up to it by sph-compare, sph-convert, plots/view.py and plots/movie.py (--strict refuses it).\n";
  return out.str();
}

}  // namespace sph
