// The main loop every rung's executable runs (docs/physics.md, the run and the file), with validation up front, the
// state check after every step, wall-clock and per-phase timing, progress and the --json summary.
#pragma once

#include <cstdio>
#include <optional>
#include <string>

#include "registry.hpp"

namespace sph {

inline constexpr int kExitOk = 0;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitCheckFailed = 3;
inline constexpr int kExitOutputFailed = 4;  // a frame could not be written (a full disk): the frames before it kept

/// How a run is shared between processes. One process (every rung but MPI) does everything; under mpirun
/// (variants/mpi_main.cpp) every rank takes part in every step, and rank 0 alone writes the files and prints.
struct RunRole {
  bool writes = true;  // this process opens and writes the output files and prints the messages
  int ranks = 1;
  /// True when every process could open what it had to (collective under MPI); null with one process.
  bool (*all_ok)(bool ok_here) = nullptr;
  /// Ends every process at once on a failure that may be this process's alone (an exception, out of memory, a
  /// frame that cannot be written), which would leave the others waiting in a collective: says the rank and
  /// the cause in one line and does not return (MPI_Abort). Null with one process: the driver reports and exits.
  void (*abort_all)(int rank_status, const std::string& cause) = nullptr;
};

/// Result of one run, also what --json prints.
struct RunSummary {
  std::string variant;
  std::string precision;
  std::size_t n = 0;
  long long steps = 0;       // the step the run reached (a restart counts from the start of the run it continues)
  long long first_step = 0;  // where this process began: 0, or a restart's checkpoint step (rates count from it)
  int checkpoints_written = 0;
  double checkpoint_s = 0;             // writing them (inside the output phase)
  std::uint64_t checkpoint_bytes = 0;  // the last checkpoint's size
  double restart_s = 0;  // reading and verifying the checkpoint and resuming the rung from it (before wall_s)
  int frames_written = 0;
  int threads = 1;
  double wall_s = 0;
  PhaseTimes phases;
  std::optional<CheckFailure> failure;
  int stop_signal = 0;  // SIGINT or SIGTERM when the run was stopped by one at a step boundary, else 0
  double mass = 0;
  Counters counters;  // the rung's own, at the end of the run (Simulation::counters), for --json
};

std::string to_json(const RunSummary& summary, const Params& params);

/// Runs rung `info` (built with factory `make`) over argv; returns the process exit status.
template <class Real>
int run_driver(int argc, const char* const* argv, const RungInfo& info, RungFactory<Real> make,
               const RunRole& role = {});

/// Runs a parsed, validated parameter set on a rung; writes frames when params.write_output.
/// Throws BadInput when the rung refuses the size, std::runtime_error when the output cannot be opened.
template <class Real>
RunSummary run_simulation(const Params& params, const RungInfo& info, RungFactory<Real> make, const RunRole& role = {});

/// The number of threads a rung of this kind runs with.
int threads_for(RungKind kind);

}  // namespace sph
