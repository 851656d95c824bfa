// The run's sidecar, RUN.out.json beside RUN.out (docs/physics.md, the run and the file): the starter's SPHView01 file
// has no room for h, dt or the scene, so a reader of RUN.out alone would have to assume the defaults (a comparison of
// two runs at -s 1e-2 would report every distance in the spacings of h = 0.05, 5x off). The simulator writes it before
// frame 0; sph-compare, sph-convert and the Python readers (plots/sphview.py) take h, dt and the scene from it, a flag
// given on their command line winning, with a one-line warning when the two disagree.
#pragma once

#include <optional>
#include <string>

namespace sph {

/// One flat JSON object: {"format": "sph-run 1", "rung": ..., "precision": ..., "physics": ..., "scene": ..., "h": ...,
/// "spacing_ratio": ..., "dt": ..., "steps_per_frame": ..., "frames": ..., "n": ..., "commit": ...}.
struct RunSidecar {
  std::string path;  // where it was read from
  std::string rung, precision, physics, scene, commit;
  double h = 0, spacing_ratio = 0, dt = 0;
  long long steps_per_frame = 0;
  long long frames = 0;  // the frames the run was asked for (-F); a stopped or killed run's file holds fewer
  long long n = 0;
  [[nodiscard]] double frame_interval() const { return dt * static_cast<double>(steps_per_frame); }
};

/// Where a run's sidecar lies: RUN.out.json for RUN.out.
inline std::string sidecar_path(const std::string& output) { return output + ".json"; }

/// The object's text, with a trailing newline.
std::string sidecar_json(const RunSidecar& run);

/// Writes sidecar_path(output) atomically (a temporary file renamed over it). Throws OutputWriteError naming it.
void write_sidecar(const std::string& output, const RunSidecar& run);

/// The sidecar of the run whose frames are in `output`: none when there is no such file; throws
/// std::runtime_error (one line naming the file and what is wrong) when there is one that is not a sidecar.
std::optional<RunSidecar> read_sidecar(const std::string& output);

/// The commit this executable was built from ("3e4db62", "3e4db62-dirty", or "unknown" outside a checkout).
const char* build_commit();

}  // namespace sph
