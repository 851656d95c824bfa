// The interface every rung implements, and the macro that registers a rung's factory.
//
// The driver calls, per step: compute_forces (density then acceleration, plus whatever binning the rung
// does), integrate (leapfrog and walls), check. Virtual calls happen a few times per step, never per pair:
// the pair loops inside a rung are plain inlined code.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "check.hpp"
#include "params.hpp"
#include "state.hpp"
#include "timer.hpp"
#include "verlet_skin.hpp"

namespace sph {

template <class Real>
class Simulation {
 public:
  virtual ~Simulation() = default;

  /// Takes a state in original particle order (positions, velocities, mass; rho and a are outputs).
  /// Called once before a run, and by tests to evaluate a rung on a chosen state.
  virtual void load(const ParticleState<Real>& state) = 0;

  /// Densities and accelerations for the current positions and velocities.
  virtual void compute_forces(PhaseTimes& times) = 0;

  /// Leapfrog (the start step when `first`), then the walls.
  virtual void integrate(bool first, double dt, PhaseTimes& times) = 0;

  /// The state check over every particle; the failure names the particle by its original index.
  [[nodiscard]] virtual std::optional<CheckFailure> check() const = 0;

  /// The whole current state in original particle order.
  virtual void store(ParticleState<Real>& out) const = 0;

  /// Positions as float32 in original particle order (a frame of the output file).
  virtual void positions(std::vector<float>& xy) const = 0;

  /// Every pair (i < j, original indices) that the rung's own traversal finds within h, for the
  /// neighbour-set tests: it must equal the brute-force set. May rebuild the rung's grid.
  [[nodiscard]] virtual std::vector<std::pair<std::uint32_t, std::uint32_t>> interacting_pairs() = 0;

  /// The candidate pairs the rung's traversal tests in one force pass over the current particles (each pair
  /// once, within h or not): the benchmark's work counter, asked outside the timed loop. 0: not reported.
  [[nodiscard]] virtual double candidate_pairs() { return 0; }

  /// Neighbour-list rungs: list length, rebuilds and memory (common/verlet_skin.hpp); others report zeros.
  [[nodiscard]] virtual ListStats list_stats() const { return {}; }

  /// Running totals of what a rung does beyond the common phases, since construction (load does not reset
  /// them), as (name, total): Evict's re-grids and eviction-list lengths summed over force passes. sph_bench
  /// records each one's growth over a timed window, per step, as the counter <name>_per_step.
  [[nodiscard]] virtual std::vector<std::pair<std::string, double>> tallies() const { return {}; }

  /// More for --json, as object members without braces ("ranks":2,...): the MPI rung's decomposition and its
  /// traffic. Called once, at the end of a run, by every process (it may be collective).
  [[nodiscard]] virtual std::string extra_json() const { return {}; }
};

/// One time step as the driver runs it: forces, leapfrog and walls, then the state check (timed as its
/// own phase). The benchmark and the sweep time exactly this.
template <class Real>
std::optional<CheckFailure> timed_step(Simulation<Real>& sim, bool first, double dt, PhaseTimes& times) {
  sim.compute_forces(times);
  sim.integrate(first, dt, times);
  const auto t0 = WallClock::now();
  std::optional<CheckFailure> failure = sim.check();
  times[Phase::check] += seconds_since(t0);
  return failure;
}

/// What a rung is given at construction. It may refuse (BadInput) a size it cannot hold: the driver
/// constructs it after placing the particles and before opening the output file or doing any work.
struct RungConfig {
  Params params;
  std::size_t n = 0;  // the particle count it will be loaded with (0: unknown, as in some tests)
};

template <class Real>
using RungFactory = std::unique_ptr<Simulation<Real>> (*)(const RungConfig&);

}  // namespace sph

/// Defines the rung's factories sph_rung_<ident>_f32 (and _f64): the names the generated registry
/// and the rung's executable link against. Use once per rung file, at global scope.
/// SPH_RUNG_FLOAT_TYPE(ident, Type): the same for a float-only rung that is a class, not a template.
#define SPH_RUNG_FLOAT_TYPE(ident, Type)                                                              \
  std::unique_ptr<::sph::Simulation<float>> sph_rung_##ident##_f32(const ::sph::RungConfig& config) { \
    return std::make_unique<Type>(config);                                                            \
  }
#define SPH_RUNG_FLOAT(ident, Template)                                                               \
  std::unique_ptr<::sph::Simulation<float>> sph_rung_##ident##_f32(const ::sph::RungConfig& config) { \
    return std::make_unique<Template<float>>(config);                                                 \
  }
#define SPH_RUNG_FLOAT_AND_DOUBLE(ident, Template)                                                     \
  SPH_RUNG_FLOAT(ident, Template)                                                                      \
  std::unique_ptr<::sph::Simulation<double>> sph_rung_##ident##_f64(const ::sph::RungConfig& config) { \
    return std::make_unique<Template<double>>(config);                                                 \
  }
