// Observables that survive chaos (docs/physics.md, facts used for validation: single trajectories diverge, aggregates
// do not): energies, centre of mass, the front, density statistics. The driver writes one CSV row per frame with
// --observables FILE, and the final particle state with --final-state FILE; sph-compare and the accuracy
// and validation scripts read them.
#pragma once

#include <cstdio>
#include <string>

#include "params.hpp"
#include "state.hpp"

namespace sph {

struct Observables {
  double com_x = 0, com_y = 0;  // centre of mass (all particles have the same mass)
  double kinetic_energy = 0;    // sum 0.5 m |v|^2, full-step velocities
  double potential_energy = 0;  // sum m g y (0 in a weightless run)
  double x_max = 0;             // the front: the largest x of any particle
  double rho_mean = 0, rho_min = 0, rho_max = 0;
  double rho_rel_rms = 0;     // sqrt(mean((rho / rho0 - 1)^2))
  double volume = 0;          // sum m / rho: the water's area in 2D
  double y_mean = 0;          // mean particle height (the centre of mass's y, kept apart for the hydrostatic study)
  double elastic_energy = 0;  // sum m e(rho), e' = p / rho^2 (starter: k [ln(rho/rho0) + rho0/rho - 1]; wcsph: Tait)
  double sensor_p1 = 0;       // pressure on the right wall at 0.267 H (see wall_sensor_pressure)
  double sensor_p2 = 0;       // ... and at 0.973 H: Buchner's (2002) sensor heights, H the scene's water height
  double x_gauge = 0;         // a level gauge: the largest x of a particle at least kGaugeHeight above the floor
  // Hydrostatics (meaningful at rest: the still scene), from every particle's pressure p under the run's model, with
  // H the scene's water height (0 in a weightless scene: both 0):
  double pressure_slope = 0;     // the least-squares slope of p against y, over -rho0 g (1 is hydrostatic)
  double hydrostatic_error = 0;  // mean |p - rho0 g (H - y)| over rho0 g H
};

/// The level gauge's height: 2.5 cm, a tenth of dam-mm's column width (the front read where the water is at least
/// this deep, not by its one leading particle).
inline constexpr double kGaugeHeight = 0.025;

/// The pressure of a particle of density rho under the run's model: k (rho - rho0) for the starter, Tait for wcsph.
double particle_pressure(double rho, const Params& params);

/// The heights of the two wall sensors as fractions of the scene's water height (Buchner's P1 and P2).
inline constexpr double kSensorHeights[2] = {0.267, 0.973};
/// A sensor reads 0 where the fluid covers less than this of its kernel (sum of W m / rho over the fluid).
inline constexpr double kSensorMinCover = 0.25;

/// The pressure a wall sensor at (x, y) reads, the same way for both models: a Shepard-normalised kernel sum of the
/// fluid's pressures, sum p W m / rho over sum W m / rho, with a Wendland C2 kernel of support 3 dp (dp the model's
/// particle spacing) centred on the wall face itself; 0 where the fluid covers less than kSensorMinCover of the
/// kernel, and negative readings clipped to 0 (a wall sensor reads compression only).
template <class Real>
double wall_sensor_pressure(const ParticleState<Real>& state, const Params& params, double x, double y);

/// The observables of a state whose densities are those of its positions (see frame_densities).
template <class Real>
Observables observe(const ParticleState<Real>& state, const Params& params);

/// Recomputes state.rho for the state's positions with the O(n) reference (a rung's stored rho belongs
/// to the positions of its last force evaluation, one step before the frame). Under wcsph the density is a state
/// variable of its own (the continuity equation), advanced with the positions: nothing to do.
template <class Real>
void frame_densities(ParticleState<Real>& state, const Params& params);

/// The CSV column names, in the order observables rows are written.
inline constexpr const char* kObservablesHeader =
    "frame,t,n,com_x,com_y,kinetic_energy,potential_energy,x_max,rho_mean,rho_min,rho_max,rho_rel_rms,volume,y_mean,"
    "elastic_energy,sensor_p1,sensor_p2,x_gauge,pressure_slope,hydrostatic_error";

/// One CSV row per frame, flushed as written (a run that stops early keeps whole rows).
class ObservablesWriter {
 public:
  /// Opens (truncates) the file and writes the header; throws std::runtime_error when it cannot.
  explicit ObservablesWriter(const std::string& path);
  /// Goes on with a file whose first `whole_bytes` are the header and whole rows (--restart): cuts it back to them
  /// and appends. Throws std::runtime_error when it is not such a file, before changing it.
  ObservablesWriter(const std::string& path, std::uint64_t whole_bytes);
  /// The header and the rows written whole so far, in bytes.
  [[nodiscard]] std::uint64_t whole_bytes() const { return static_cast<std::uint64_t>(whole_bytes_); }
  ~ObservablesWriter();
  ObservablesWriter(const ObservablesWriter&) = delete;
  ObservablesWriter& operator=(const ObservablesWriter&) = delete;

  /// One row; throws OutputWriteError when it cannot be written, after cutting the file back to its whole rows.
  void write(int frame, double t, std::size_t n, const Observables& o);

 private:
  void flushed_or_throw(bool printed, const std::string& what);
  std::FILE* file_ = nullptr;
  std::string path_;
  long whole_bytes_ = 0;  // the header and the rows written whole so far
};

/// Refuses, before any file is created, an output path that could not be written: a directory, an existing
/// file without write permission, or a parent directory that is missing or not writable. Creates nothing, so
/// a run refused for its third output leaves neither of the other two behind. Throws std::runtime_error
/// naming `what` (the flag), the path and the reason.
void check_creatable(const std::string& path, const std::string& what);

/// The final state as CSV (id,x,y,vx,vy,rho,p with p = particle_pressure(rho)), for profiles such as the
/// hydrostatic pressure of the `still` scene. Throws std::runtime_error when the file cannot be written.
template <class Real>
void write_state_csv(const std::string& path, const ParticleState<Real>& state, const Params& params);

}  // namespace sph
