// Comparison of two runs of the same scene, frame by frame: how far apart the particles are, when they
// part ways, and whether the bulk quantities (centre of mass, front, energies, densities) still agree.
// The metrics live here, as a library, so that the tests can check them on hand-built frames without
// going through files; tools/compare.cpp (sph-compare) is the command line around them.
//
// Every position difference is reported in units of the lattice spacing hh = (float)(h / 1.3)
// (docs/physics.md, the model): "0.5" means half the initial distance between neighbours, whatever h the runs used.
#pragma once

#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/params.hpp"
#include "common/sphview.hpp"

namespace sph {

/// The two inputs cannot be compared (different n, no common frame, a malformed observables file).
/// sph-compare exits with status 2 on it, like on BadInput.
class CompareError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The lattice spacing for interaction radius h, computed as the simulator does: h is a float there, and
/// the spacing is h over the spacing ratio (the starter's 1.3 unless the runs used --spacing-ratio).
double spacing_for(double h, double spacing_ratio = kStarterSpacingRatio);

/// (b - a) / max(|a|, |b|): symmetric, in [-2, 2], 0 when both are 0 (a run at rest has zero kinetic
/// energy, and "both zero" is agreement, not a division by zero). NaN when either is not finite.
double relative_difference(double a, double b);

// ---- observables CSV -----------------------------------------------------------------------------------

/// A companion CSV written by the simulator's --observables FILE: a header naming the columns, then one
/// row per frame written. Columns are found by name, so their order does not matter; a column the
/// simulator does not write is carried along, as NaN where it is not a number.
struct ObservablesTable {
  std::string path;
  std::vector<std::string> columns;       // as in the header
  std::vector<std::vector<double>> rows;  // indexed by the row's `frame` value
  std::vector<bool> present;              // present[f]: the file has a row for frame f

  /// The value of `column` at `frame`, or nothing when the frame or the column is absent.
  [[nodiscard]] std::optional<double> value(std::size_t frame, const std::string& column) const;
  [[nodiscard]] std::size_t frames() const { return rows.size(); }
};

/// The columns sph-compare needs; a file missing one of them is refused.
inline const std::vector<std::string>& required_observable_columns() {
  static const std::vector<std::string> columns = {"frame",   "kinetic_energy", "potential_energy", "rho_mean",
                                                   "rho_min", "rho_max",        "rho_rel_rms"};
  return columns;
}

/// Parses an observables CSV; `name` is used in messages. Throws CompareError naming the file and the
/// line on a missing column, a row with the wrong number of fields, a field of one of the simulator's
/// columns that is not a number, or a frame number that is negative, fractional or repeated. "nan" and
/// "inf" are accepted as values: a run that blew up writes them, and that is data, not a malformed file.
ObservablesTable parse_observables_csv(std::istream& in, const std::string& name);
/// Opens and parses `path`; throws CompareError when it cannot be opened or is a directory.
ObservablesTable read_observables_csv(const std::string& path);

// ---- per-frame metrics ---------------------------------------------------------------------------------

struct FrameComparison {
  double rms = 0;                   // sqrt(mean |pA - pB|^2), spacings
  double max = 0;                   // max |pA - pB|, spacings
  std::size_t max_index = 0;        // the particle of the max (the first one on a tie, the first non-finite one)
  std::size_t nonfinite = 0;        // particles with a NaN or infinite distance (a run that blew up)
  double com_a_x = 0, com_a_y = 0;  // centre of mass of A (equal masses: the mean position), metres
  double com_b_x = 0, com_b_y = 0;
  double com_diff = 0;  // |COM_B - COM_A|, spacings
  double x_max_a = 0;   // the front: max x over particles, metres
  double x_max_b = 0;
  double x_max_diff = 0;  // x_max_B - x_max_A, spacings (signed: positive when B's front is ahead)
  // Potential energy per unit mass and per unit g from positions, sum(y) / n = the mean height: the same
  // number as com_*_y, kept under its own name because its relative difference is the one to set against
  // the observables' potential_energy.
  double pe_pos_a = 0, pe_pos_b = 0;
  double pe_pos_rel = 0;  // relative_difference(pe_pos_a, pe_pos_b)
};

/// Compares one frame: a and b are 2n coordinates each (x0, y0, x1, y1, ...). O(n).
FrameComparison compare_frame(const std::vector<float>& a, const std::vector<float>& b, double spacing);

/// One observable of both runs over the compared frames; NaN where a file has no row for the frame.
struct ObservableSeries {
  std::string name;  // the CSV column
  std::vector<double> a, b, rel;
  std::vector<bool> present_a, present_b;  // the file has a row for the frame (else a, b are NaN)
};

struct CompareSettings {
  double h = 0.05;                              // the interaction radius both runs used (the simulator's -s default)
  double dt_frame = 0.01;                       // simulated seconds between frames: 100 steps x 1e-4 by default
  double horizon_threshold = 0.1;               // spacings of RMS difference that mark the divergence horizon
  double spacing_ratio = kStarterSpacingRatio;  // h over the lattice spacing (the simulator's --spacing-ratio)
};

struct Comparison {
  CompareSettings settings;
  std::string path_a, path_b;
  std::uint32_t n = 0;
  double spacing = 0;
  std::size_t frames_a = 0, frames_b = 0;
  std::vector<FrameComparison> frames;  // the common prefix: min(frames_a, frames_b) entries
  std::optional<std::size_t> horizon;   // first frame with RMS > threshold (or not finite)

  // Filled only when both runs have an observables file.
  std::string observables_a, observables_b;
  std::vector<ObservableSeries> observables;

  [[nodiscard]] std::size_t frames_compared() const { return frames.size(); }
  [[nodiscard]] double time_of(std::size_t frame) const { return static_cast<double>(frame) * settings.dt_frame; }
};

/// Compares the common prefix of frames. Throws CompareError when n differs, n is 0 or there is no
/// common frame. The observables are used only when both are given.
Comparison compare_runs(const SphViewFile& a, const SphViewFile& b, const CompareSettings& settings,
                        const ObservablesTable* observables_a = nullptr,
                        const ObservablesTable* observables_b = nullptr);

/// The same comparison streamed from two files, one frame of each in memory at a time, so that only the
/// per-frame metrics are kept however long the runs are: what sph-compare uses. The readers must be
/// fresh (no frame read yet). Throws CompareError as above before any frame is read, and SphViewError
/// when a file cannot deliver a frame its size promised.
Comparison compare_runs(SphViewReader& a, SphViewReader& b, const CompareSettings& settings,
                        const ObservablesTable* observables_a = nullptr,
                        const ObservablesTable* observables_b = nullptr);

/// The largest value of a per-frame quantity and its frame; NaN (and the first such frame) when any frame
/// has a NaN, since a run that blew up must not hide behind the frames that did not.
struct Extreme {
  double value = 0;
  std::size_t frame = 0;
};
Extreme max_over_frames(const Comparison& c, double FrameComparison::*field, bool absolute);

// ---- output --------------------------------------------------------------------------------------------

/// The human summary; with per_frame_table, one aligned line per frame after it.
std::string comparison_text(const Comparison& c, bool per_frame_table);
/// One JSON object: settings, summary fields and every per-frame array. Non-finite numbers are null.
std::string comparison_json(const Comparison& c);
/// The per-frame table as CSV, a header line first. Empty fields where observables are absent.
void write_comparison_csv(std::ostream& out, const Comparison& c);

}  // namespace sph
