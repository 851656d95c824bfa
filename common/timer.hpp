// Wall-clock timing (the starter used clock(), CPU time, which is wrong for threads) and per-phase
// accounting, so a rung's claimed gain shows up in the phase it targets.
#pragma once

#include <array>
#include <chrono>
#include <cstddef>

namespace sph {

using WallClock = std::chrono::steady_clock;

inline double seconds_since(WallClock::time_point start) {
  return std::chrono::duration<double>(WallClock::now() - start).count();
}

/// Where a step's time goes. `bin`: building or reshuffling the grid, copies in and out of it (for the
/// neighbour-list rungs: the sort at a list rebuild); `lists`: building neighbour lists; `density`, `force`: the two
/// pair loops; `integrate`: leapfrog and walls; `check`: the state check; `output`: frame export and writing.
/// The MPI rung's communication: `halo`: the ghosts' fields sent to the ranks that read them, every step;
/// `migrate`: at a list rebuild, the column counts, the slabs' rebalance and the particles moved to their owners.
/// The wcsph model (common/wcsph.hpp): `density` is its equation of state, once per particle, and `walls` the wall
/// particles' pressure, extrapolated from the fluid; `force` is the one pass over the fluid's neighbours.
enum class Phase : std::size_t { bin, lists, density, force, integrate, check, output, halo, migrate, walls, count };

inline constexpr const char* kPhaseNames[] = {"bin",   "lists",  "density", "force",   "integrate",
                                              "check", "output", "halo",    "migrate", "walls"};

struct PhaseTimes {
  std::array<double, static_cast<std::size_t>(Phase::count)> seconds{};
  double& operator[](Phase p) { return seconds[static_cast<std::size_t>(p)]; }
  double operator[](Phase p) const { return seconds[static_cast<std::size_t>(p)]; }
};

/// Charges the time since the previous lap (or construction) to a phase.
class PhaseStopwatch {
 public:
  explicit PhaseStopwatch(PhaseTimes& times) : times_(times), last_(WallClock::now()) {}
  void lap(Phase phase) {
    const auto now = WallClock::now();
    times_[phase] += std::chrono::duration<double>(now - last_).count();
    last_ = now;
  }

 private:
  PhaseTimes& times_;
  WallClock::time_point last_;
};

/// Runs work(watch) with a stopwatch whose laps go nowhere: for a rung's work outside any timed step (the first list
/// build at load, a rebuild before the neighbour-set tests read the lists).
template <class Work>
void untimed(Work&& work) {
  PhaseTimes ignored;
  PhaseStopwatch watch(ignored);
  work(watch);
}

}  // namespace sph
