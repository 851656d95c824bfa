// What a reader of SPHView01 files (sph-compare, sph-convert) takes a run's h, spacing ratio, dt and steps per frame
// from: a flag given on its command line, else the run's sidecar (RUN.out.json, common/sidecar.hpp), else the
// simulator's defaults, with a one-line warning wherever that choice may be wrong.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace sph {

/// The flags a tool was given (empty: not given).
struct GivenRunParameters {
  std::optional<double> h, spacing_ratio, dt, dt_frame;
  std::optional<long long> steps_per_frame;
};

struct RunParameters {
  double h = 0.05;
  double spacing_ratio = 1.3;
  double dt = 1e-4;
  long long steps_per_frame = 100;
  double dt_frame = 0.01;  // simulated seconds between frames: dt x steps_per_frame unless given
  std::string scene = "dam";
  std::string from;  // where they came from, for messages: "a.out.json", or "the defaults"
};

/// Resolves the parameters of the runs in `runs` (each may have a sidecar; the first that has one is used, and
/// sidecars that disagree with it are warned about), whose files hold n particles. Warnings, one line each, go to
/// `warnings`: a flag that disagrees with a sidecar (the flag wins), sidecars that disagree, and no sidecar at all
/// with an n that is not the default scene's (the defaults are then likely wrong). Throws std::runtime_error for a
/// sidecar that is there but not a sidecar.
RunParameters resolve_run_parameters(const std::vector<std::string>& runs, std::uint32_t n,
                                     const GivenRunParameters& given, std::vector<std::string>& warnings);

}  // namespace sph
