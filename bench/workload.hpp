// The timed workload shared by the benchmark and the sweep: which dt a size runs at, and how long the
// dam has fallen before timing starts.
#pragma once

#include <algorithm>

#include "common/params.hpp"

namespace sph {

/// dt scaled with h so that the acoustic number c0 dt / h never exceeds its value at h = 1e-2 with
/// the default dt = 1e-4 (0.316 for k = 1e3; docs/physics.md, facts used for validation: 0.063 at h = 0.05,
/// unstable by h = 0.002 at the fixed dt). dt = 1e-4 * min(1, h / 1e-2).
inline float scaled_dt(float h) { return static_cast<float>(1e-4 * std::min(1.0, static_cast<double>(h) / 1e-2)); }

/// Default parameters at size h with the scaled dt.
inline Params workload_params(float h) {
  Params p;
  p.h = h;
  p.dt = scaled_dt(h);
  p.write_output = false;
  return p;
}

/// Simulated time the dam falls before the timed window starts: by t = 0.1 s the column has begun to
/// collapse (the front has moved ~0.05), so the neighbour counts are those of a flowing fluid, not of
/// the initial lattice (4 neighbours each; docs/physics.md, facts used for validation).
inline constexpr double kWarmupSeconds = 0.1;

inline long long warmup_steps(const Params& p) {
  return static_cast<long long>(kWarmupSeconds / static_cast<double>(p.dt) + 0.5);
}

}  // namespace sph
