// The state check run after every step (SPEC sections 5 and 8).
//
// The starter asserted `x >= 0 || x <= 1`, which is always true. Ours fires on:
//  - NaN or Inf in any field of any particle (position, velocities, acceleration, density);
//  - a position outside [-kEscapeTolerance, 1 + kEscapeTolerance] on either axis.
// Why that tolerance: the starter's walls leave a particle that hits an x wall and the floor in the
// same step up to about 1e-6 outside (SPEC section 5). Measured by tests/test_check.cpp: the default run
// goes outside in 1229 of its 39,901 steps, by at most 8.3e-7. A particle that truly escapes has blown through the wall
// by a distance of order |v| dt per step, or is NaN. 1e-4 is two orders above the defect and still small against any
// step of a fast particle at dt = 1e-4 (|v| ~ 3 gives 3e-4).
#pragma once

#include <cmath>
#include <cstddef>
#include <optional>
#include <string>

namespace sph {

inline constexpr double kEscapeTolerance = 1e-4;

/// Where and how the state went wrong. `step` and `time` are filled in by the driver.
struct CheckFailure {
  std::size_t particle = 0;  // original (generation-order) index
  std::string field;         // "x", "vy", "rho", ...
  double value = 0;
  std::string reason;  // "NaN", "Inf", "outside the box"
  long long step = -1;
  double time = 0;

  [[nodiscard]] std::string describe() const;
};

/// Checks one particle's fields; the fast path is a handful of compares.
template <class Real>
inline std::optional<CheckFailure> check_particle(std::size_t id, Real x, Real y, Real vx, Real vy, Real vxh, Real vyh,
                                                  Real ax, Real ay, Real rho) {
  const bool finite = std::isfinite(x) && std::isfinite(y) && std::isfinite(vx) && std::isfinite(vy) &&
                      std::isfinite(vxh) && std::isfinite(vyh) && std::isfinite(ax) && std::isfinite(ay) &&
                      std::isfinite(rho);
  constexpr double lo = -kEscapeTolerance;
  constexpr double hi = 1 + kEscapeTolerance;
  if (finite && x >= lo && x <= hi && y >= lo && y <= hi) return std::nullopt;

  const struct {
    const char* name;
    Real value;
  } fields[] = {{"x", x},     {"y", y},   {"vx", vx}, {"vy", vy},  {"vxh", vxh},
                {"vyh", vyh}, {"ax", ax}, {"ay", ay}, {"rho", rho}};
  for (const auto& f : fields) {
    if (!std::isfinite(f.value)) {
      return CheckFailure{id, f.name, static_cast<double>(f.value), std::isnan(f.value) ? "NaN" : "Inf"};
    }
  }
  const bool x_out = !(x >= lo && x <= hi);
  return CheckFailure{id, x_out ? "x" : "y", static_cast<double>(x_out ? x : y), "outside the box"};
}

/// The check over the starter's interleaved arrays, in original order.
template <class Real>
inline std::optional<CheckFailure> check_arrays(std::size_t n, const Real* rho, const Real* x, const Real* v,
                                                const Real* vh, const Real* a) {
  for (std::size_t i = 0; i < n; ++i) {
    auto failure = check_particle<Real>(i, x[2 * i], x[2 * i + 1], v[2 * i], v[2 * i + 1], vh[2 * i], vh[2 * i + 1],
                                        a[2 * i], a[2 * i + 1], rho[i]);
    if (failure) return failure;
  }
  return std::nullopt;
}

}  // namespace sph
