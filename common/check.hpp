// The state check run after every step (docs/physics.md, the run and the file; the walls' defect: the model).
//
// The starter asserted `x >= 0 || x <= 1`, which is always true. Ours fires on:
//  - NaN or Inf in any field of any particle (position, velocities, acceleration, density);
//  - a position outside the unit square by more than max(kEscapeTolerance, kEscapeFractionOfH h)
//    + kWallDefectPerSpeedStep (|vx| + |vy|) dt on either axis;
//  - a particle that moves more than h in one step (|v| dt > h): it crosses a whole kernel radius between
//    two force evaluations, so its neighbours were never the ones it met. In this weakly compressible
//    scheme that means a speed far beyond any flow speed (|v| > h / dt, above c0 = sqrt(k) whenever
//    c0 dt / h < 1): the blow-up of a too large time step, caught at the step it starts rather than
//    when a particle finally leaves the box.
// Why that tolerance: the starter's walls leave a particle that hits an x wall and the floor in the
// same step up to about 1e-6 outside (docs/physics.md, the model). Measured by tests/test_check.cpp: the default run
// goes outside in 1229 of its 39,901 steps, by at most 8.3e-7. A particle that truly escapes has blown through the wall
// by a distance of order |v| dt per step, or is NaN. 1e-4 is two orders above the defect and still small against any
// step of a fast particle at dt = 1e-4 (|v| ~ 3 gives 3e-4).
// Why the |v| dt term: the defect itself grows with the step. The floor's scale-back moves x by
// (1 - DAMP) |vx'| t_floor, with vx' = DAMP |vx_before| after the x reflection and t_floor <= dt, and the
// stored vx is vx_before damped twice (DAMP^2); so the defect is at most (1 - DAMP) / DAMP |vx| dt = |vx| dt / 3.
// With a fixed 1e-4 alone, a run at c0 dt/h = 0.5 (dt = 8e-4 at h = 0.05) trips the check on this
// defect while the fluid is perfectly stable, and the stability table would measure the check, not the
// scheme. Allowing |v| dt / 2 (|vx| + |vy|, a margin over |vx| / 3) covers the usual case. The bound
// assumes the time since the wall crossing is at most dt, which fails for a particle whose full-step
// velocity normal to the wall is nearly zero while its half-step velocity is not (a particle resting in
// a corner: measured 2.1e-4 outside at c0 dt/h = 0.7 with |v| = 0.12). So the fixed part is also at
// least 1% of the kernel radius: a particle that close to a wall meets the neighbours it would meet on
// it, and what the check must catch is a particle lost from the fluid, not one touching the wall.
#pragma once

#include <cmath>
#include <cstddef>
#include <optional>
#include <string>

namespace sph {

inline constexpr double kEscapeTolerance = 1e-4;
inline constexpr double kWallDefectPerSpeedStep = 0.5;
inline constexpr double kEscapeFractionOfH = 0.01;

/// What the check needs of the run: the step just taken and the kernel radius.
struct CheckLimits {
  double dt = 0;
  double h = 1;
  bool walls = true;  // without walls there is no corner defect to allow for
};

/// Where and how the state went wrong. `step` and `time` are filled in by the driver.
struct CheckFailure {
  std::size_t particle = 0;  // original (generation-order) index
  std::string field;         // "x", "vy", "rho", ...
  double value = 0;
  std::string reason;                   // "NaN", "Inf", "outside the box", "moved more than h in one step"
  double allowance = kEscapeTolerance;  // for "outside the box": how far outside was allowed
  long long step = -1;
  double time = 0;

  [[nodiscard]] std::string describe() const;
};

/// Checks one particle's fields after a step; the fast path is a handful of compares.
template <class Real>
inline std::optional<CheckFailure> check_particle(std::size_t id, Real x, Real y, Real vx, Real vy, Real vxh, Real vyh,
                                                  Real ax, Real ay, Real rho, const CheckLimits& limits) {
  const bool finite = std::isfinite(x) && std::isfinite(y) && std::isfinite(vx) && std::isfinite(vy) &&
                      std::isfinite(vxh) && std::isfinite(vyh) && std::isfinite(ax) && std::isfinite(ay) &&
                      std::isfinite(rho);
  constexpr double lo = -kEscapeTolerance;
  constexpr double hi = 1 + kEscapeTolerance;
  const double speed2 = double(vx) * double(vx) + double(vy) * double(vy);
  const bool slow = speed2 * limits.dt * limits.dt <= limits.h * limits.h;
  if (finite && slow && x >= lo && x <= hi && y >= lo && y <= hi) return std::nullopt;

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
  if (!slow) {
    CheckFailure failure{id, "speed", std::sqrt(speed2), "moved more than h in one step"};
    failure.allowance = limits.h / limits.dt;
    return failure;
  }
  // Outside the tight box: allow the walls' own defect for this particle's speed (see above).
  const double allowance =
      limits.walls ? std::fmax(kEscapeTolerance, kEscapeFractionOfH * limits.h) +
                         kWallDefectPerSpeedStep * (std::fabs(double(vx)) + std::fabs(double(vy))) * limits.dt
                   : kEscapeTolerance;
  const bool x_out = !(x >= -allowance && x <= 1 + allowance);
  const bool y_out = !(y >= -allowance && y <= 1 + allowance);
  if (!x_out && !y_out) return std::nullopt;
  CheckFailure failure{id, x_out ? "x" : "y", static_cast<double>(x_out ? x : y), "outside the box"};
  failure.allowance = allowance;
  return failure;
}

/// The check over the starter's interleaved arrays, in original order.
template <class Real>
inline std::optional<CheckFailure> check_arrays(std::size_t n, const Real* rho, const Real* x, const Real* v,
                                                const Real* vh, const Real* a, const CheckLimits& limits) {
  for (std::size_t i = 0; i < n; ++i) {
    auto failure = check_particle<Real>(i, x[2 * i], x[2 * i + 1], v[2 * i], v[2 * i + 1], vh[2 * i], vh[2 * i + 1],
                                        a[2 * i], a[2 * i + 1], rho[i], limits);
    if (failure) return failure;
  }
  return std::nullopt;
}

}  // namespace sph
