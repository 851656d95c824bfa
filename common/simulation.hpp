// The interface every rung implements, and the macro that registers a rung's factory.
//
// The driver calls, per step: compute_forces (density then acceleration, plus whatever binning the rung
// does), integrate (leapfrog and walls), check. Virtual calls happen a few times per step, never per pair:
// the pair loops inside a rung are plain inlined code.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "check.hpp"
#include "params.hpp"
#include "snapshot.hpp"
#include "state.hpp"
#include "timer.hpp"

namespace sph {

/// A rung's named counters (Simulation::counters), in name order.
using Counters = std::map<std::string, double>;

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

  /// Writes what the rung's next steps depend on, for a checkpoint (common/snapshot.hpp); called between steps.
  /// The default, the whole state in original order, is enough for a rung whose next step depends on nothing else
  /// (the state-vector rungs, which re-bin from that order every step). A rung that sums in a memory order the run's
  /// history made writes that order, and a list rung the positions of its last build: resume() must put the rung
  /// where the uninterrupted run is, bit for bit (the Checkpoint suite runs every rung both ways).
  virtual void save(SnapshotWriter& out) const {
    ParticleState<Real> state;
    store(state);
    put_state(out, state);
  }

  /// Puts back what save() wrote, in place of load(); the next step is not a start step.
  virtual void resume(SnapshotReader& in) {
    ParticleState<Real> state;
    get_state(in, state);
    load(state);
  }

  /// Positions as float32 in original particle order (a frame of the output file).
  virtual void positions(std::vector<float>& xy) const = 0;

  /// Every pair (i < j, original indices) that the rung's own traversal finds within h, for the
  /// neighbour-set tests: it must equal the brute-force set. May rebuild the rung's grid.
  [[nodiscard]] virtual std::vector<std::pair<std::uint32_t, std::uint32_t>> interacting_pairs() = 0;

  /// The rung's own counters beyond the common phases, by name, for the benchmark and --json ("counters"):
  /// running totals since construction, named <what>_total (list rebuilds, force passes, Evict's re-grids; load
  /// does not reset them; sph_bench records each one's growth over its timed window as <what>_per_step), and
  /// figures of the state now (list entries, bytes, the MPI rung's decomposition; candidate_pairs: the pairs the
  /// traversal would test in one force pass over the current particles, each once, which the benchmark reports as
  /// its work per particle). One map for every family, so that the interface does not grow a hook per family.
  /// Called outside the timed loop; it may bring the rung's grid up to date first (not const); collective for a
  /// rung that spans processes (every process calls it, in the same order).
  [[nodiscard]] virtual Counters counters() { return {}; }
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
