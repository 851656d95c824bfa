// The checkpoint file (--checkpoint, --restart; docs/checks.md, "Checkpoint and restart"): where a run stood after a
// step, so that a restarted run ends byte for byte as the uninterrupted one. A text header that says what made it
// (rung, precision, build, every parameter the trajectory depends on) and where the run was (steps, whole frames,
// the outputs' lengths), the rung's snapshot (common/snapshot.hpp), and a checksum of everything before it. Written
// to a temporary file beside the target and renamed over it, so that a run killed while writing one leaves the
// previous checkpoint whole.
#pragma once

#include <cstdint>
#include <string>

#include "params.hpp"

namespace sph {

struct CheckpointInfo {
  std::string rung;        // the rung's ident
  std::string precision;   // "float" or "double"
  std::string build;       // compiler and flags: another build may round differently
  std::string parameters;  // checkpoint_parameters(params): one "flag value" per line
  std::uint64_t n = 0;
  long long steps = 0;                  // steps done
  int frames = 0;                       // frames written whole to -o (and rows to --observables)
  std::uint64_t output_bytes = 0;       // -o's length then (0: the run wrote no -o)
  std::uint64_t observables_bytes = 0;  // --observables' length then (0: none)
};

struct Checkpoint {
  CheckpointInfo info;
  std::string snapshot;  // the rung's bytes (Simulation::save)
};

/// Every parameter a run's trajectory depends on, one "flag value" per line, in flag order (-F, the output paths,
/// --threads and the like are left out: a restart may change them). Two runs continue alike exactly when these agree.
std::string checkpoint_parameters(const Params& params);

/// The compiler and flags this executable was built with.
std::string build_identity();

/// Writes the checkpoint atomically (a temporary file in the same directory, flushed to disk, renamed over `path`).
/// Throws OutputWriteError naming the file when it cannot be written; an earlier checkpoint there is then left whole.
void write_checkpoint(const std::string& path, const CheckpointInfo& info, const std::string& snapshot);

/// Reads and verifies a checkpoint: its magic, its checksum, its header. Throws BadInput in one line that names the
/// file and what is wrong (missing, not a checkpoint, cut short, corrupted).
Checkpoint read_checkpoint(const std::string& path);

/// Refuses (BadInput, one line) a checkpoint that this run cannot continue: another rung, precision or build, or a
/// parameter that differs (the first one named, with both values), or more frames than this run asks for.
void check_continues(const CheckpointInfo& saved, const CheckpointInfo& here, const Params& params,
                     const std::string& path);

}  // namespace sph
