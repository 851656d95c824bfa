#include "tools/lib/run_parameters.hpp"

#include <cmath>
#include <sstream>

#include "common/json.hpp"
#include "common/params.hpp"
#include "common/scene.hpp"
#include "common/sidecar.hpp"

namespace sph {

namespace {

// The simulator stores h and dt as floats: two values are the same run's when they are the same float.
bool same_float(double a, double b) { return static_cast<float>(a) == static_cast<float>(b); }

std::string text(double value) { return shortest_text(static_cast<float>(value)); }

}  // namespace

RunParameters resolve_run_parameters(const std::vector<std::string>& runs, std::uint32_t n,
                                     const GivenRunParameters& given, std::vector<std::string>& warnings) {
  std::vector<RunSidecar> sidecars;
  for (const std::string& run : runs)
    if (std::optional<RunSidecar> s = read_sidecar(run)) sidecars.push_back(*s);
  RunParameters r;
  r.from = "the defaults";
  if (!sidecars.empty()) {
    const RunSidecar& s = sidecars.front();
    r.h = s.h, r.spacing_ratio = s.spacing_ratio, r.dt = s.dt, r.steps_per_frame = s.steps_per_frame;
    r.scene = s.scene;
    r.from = s.path;
    for (const RunSidecar& each : sidecars)
      if (each.n != static_cast<long long>(n))
        warnings.push_back(each.path + " says n = " + std::to_string(each.n) + " but the file holds " +
                           std::to_string(n) + ": another run's sidecar? Its values are used");
    for (std::size_t k = 1; k < sidecars.size(); ++k) {
      const RunSidecar& o = sidecars[k];
      std::ostringstream differ;
      if (!same_float(o.h, s.h)) differ << ", h " << text(s.h) << " and " << text(o.h);
      if (o.spacing_ratio != s.spacing_ratio)
        differ << ", spacing ratio " << s.spacing_ratio << " and " << o.spacing_ratio;
      if (!same_float(o.dt, s.dt)) differ << ", dt " << text(s.dt) << " and " << text(o.dt);
      if (o.steps_per_frame != s.steps_per_frame)
        differ << ", steps per frame " << s.steps_per_frame << " and " << o.steps_per_frame;
      if (o.scene != s.scene) differ << ", scene " << s.scene << " and " << o.scene;
      if (!differ.str().empty())
        warnings.push_back(s.path + " and " + o.path + " are not the same run settings (" + differ.str().substr(2) +
                           "): using " + s.path + "'s");
    }
  }
  // A flag wins; it is worth a warning only when a sidecar says otherwise.
  auto take = [&](const char* flag, const std::optional<double>& value, double& into, bool as_float) {
    if (!value) return;
    const bool same = as_float ? same_float(*value, into) : *value == into;
    if (!sidecars.empty() && !same) {
      std::ostringstream line;
      line << flag << " " << (as_float ? text(*value) : shortest_text(*value)) << " was given, but " << r.from
           << " says " << (as_float ? text(into) : shortest_text(into)) << ": using " << flag;
      warnings.push_back(line.str());
    }
    into = *value;
  };
  take("-s", given.h, r.h, true);
  take("--spacing-ratio", given.spacing_ratio, r.spacing_ratio, false);
  take("--dt", given.dt, r.dt, true);
  if (given.steps_per_frame) {
    if (!sidecars.empty() && *given.steps_per_frame != r.steps_per_frame)
      warnings.push_back("--steps-per-frame " + std::to_string(*given.steps_per_frame) + " was given, but " + r.from +
                         " says " + std::to_string(r.steps_per_frame) + ": using --steps-per-frame");
    r.steps_per_frame = *given.steps_per_frame;
  }
  r.dt_frame = r.dt * static_cast<double>(r.steps_per_frame);
  take("--dt-frame", given.dt_frame, r.dt_frame, false);
  if (sidecars.empty() && !given.h && !given.dt && !given.dt_frame && !given.steps_per_frame) {
    const std::size_t default_n = place_particles<float>(Scene::dam, Params{}.h, kStarterSpacingRatio).n;
    if (n != default_n)
      warnings.push_back("no sidecar (" + sidecar_path(runs.front()) + ") and n = " + std::to_string(n) +
                         " is not the default dam's " + std::to_string(default_n) +
                         ": the defaults (h = 0.05, dt = 1e-4, 100 steps per frame) are likely not this run's; give "
                         "its parameters as flags (--help)");
  }
  return r;
}

}  // namespace sph
