// Observables that survive chaos (SPEC section 9: single trajectories diverge, aggregates do not):
// energies, centre of mass, the front, density statistics. The driver writes one CSV row per frame with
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
  double rho_rel_rms = 0;  // sqrt(mean((rho / rho0 - 1)^2))
};

/// The observables of a state whose densities are those of its positions (see frame_densities).
template <class Real>
Observables observe(const ParticleState<Real>& state, const Params& params);

/// Recomputes state.rho for the state's positions with the O(n) reference (a rung's stored rho belongs
/// to the positions of its last force evaluation, one step before the frame).
template <class Real>
void frame_densities(ParticleState<Real>& state, const Params& params);

/// The CSV column names, in the order observables rows are written.
inline constexpr const char* kObservablesHeader =
    "frame,t,n,com_x,com_y,kinetic_energy,potential_energy,x_max,rho_mean,rho_min,rho_max,rho_rel_rms";

/// One CSV row per frame, flushed as written (a run that stops early keeps whole rows).
class ObservablesWriter {
 public:
  /// Opens (truncates) the file and writes the header; throws std::runtime_error when it cannot.
  explicit ObservablesWriter(const std::string& path);
  ~ObservablesWriter();
  ObservablesWriter(const ObservablesWriter&) = delete;
  ObservablesWriter& operator=(const ObservablesWriter&) = delete;

  void write(int frame, double t, std::size_t n, const Observables& o);

 private:
  std::FILE* file_ = nullptr;
};

/// Refuses, before any file is created, an output path that could not be written: a directory, an existing
/// file without write permission, or a parent directory that is missing or not writable. Creates nothing, so
/// a run refused for its third output leaves neither of the other two behind. Throws std::runtime_error
/// naming `what` (the flag), the path and the reason.
void check_creatable(const std::string& path, const std::string& what);

/// The final state as CSV (id,x,y,vx,vy,rho,p with p = k (rho - rho0)), for profiles such as the
/// hydrostatic pressure of the `still` scene. Throws std::runtime_error when the file cannot be written.
template <class Real>
void write_state_csv(const std::string& path, const ParticleState<Real>& state, const Params& params);

}  // namespace sph
