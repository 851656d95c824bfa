// Run parameters and the command line shared by every rung.
//
// The starter's short flags and defaults (SPEC section 1) are kept exactly, since `make sweep`, the
// tests and anyone reproducing the report type them; the long options are ours. Every physical
// parameter is stored as float, as in the starter: the arithmetic of a bit-exact port depends on it.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace sph {

/// The scenes every rung can run (SPEC section 2). `dam` is the starter's only scene.
enum class Scene { dam, drop };

const char* scene_name(Scene scene);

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
  int threads = 0;           // --threads; 0 = leave OMP_NUM_THREADS / the OpenMP default alone
  bool json = false;         // --json: one JSON object as the last line of stdout
  bool write_output = true;  // --no-output turns frame writing off (timing, Cachegrind)
  bool progress = false;     // --progress: frame counter on stderr (also on when stderr is a tty)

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

/// Parses and validates argv; throws BadInput on the first bad flag or value, before any work.
CommandLine parse_command_line(int argc, const char* const* argv);

/// Range checks of SPEC section 8 on an already parsed Params (also used by code that builds Params
/// directly, such as the tests and the benchmark harness).
void validate(const Params& params);

/// Usage text for `program` (the executable name).
std::string usage(const std::string& program);

/// Strict number parsing: the whole string must be a finite number. Throws BadInput naming `flag`.
double parse_real(const std::string& flag, const std::string& text);
long long parse_integer(const std::string& flag, const std::string& text);

}  // namespace sph
