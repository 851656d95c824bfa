#include "observables.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "reference.hpp"
#include "scene.hpp"
#include "sphview.hpp"
#include "wcsph.hpp"

namespace sph {

namespace {

std::FILE* open_for_writing(const std::string& path) {
  std::FILE* file = std::fopen(path.c_str(), "w");
  if (!file) throw std::runtime_error("cannot open '" + path + "' for writing: " + std::strerror(errno));
  return file;
}

}  // namespace

namespace {

/// p(rho) under the run's model, with the wcsph constants the caller computed once for its whole pass.
double pressure_of(double rho, const Params& params, const WcsphConstants& c) {
  if (params.model == Model::wcsph) return tait_pressure(rho, c);
  return double(params.k) * (rho - double(params.rho0));
}

double elastic_energy_per_mass(double rho, const Params& params, const WcsphConstants& c) {
  if (params.model == Model::wcsph) return tait_elastic_energy(rho, c);
  const double rho0 = params.rho0;
  return double(params.k) * (std::log(rho / rho0) + rho0 / rho - 1);
}

double model_spacing(const Params& params) {
  return params.model == Model::wcsph ? wcsph_spacing(params)
                                      : static_cast<double>(lattice_spacing(params.h, params.spacing_ratio));
}

}  // namespace

double particle_pressure(double rho, const Params& params) { return pressure_of(rho, params, wcsph_constants(params)); }

template <class Real>
double wall_sensor_pressure(const ParticleState<Real>& s, const Params& params, double x, double y) {
  const WendlandC2<double> kernel(1.5 * model_spacing(params));
  const WcsphConstants c = wcsph_constants(params);
  double cover = 0, sum = 0;
  for (std::size_t i = 0; i < s.n; ++i) {
    const double dx = x - double(s.x[2 * i]), dy = y - double(s.x[2 * i + 1]);
    const double r2 = dx * dx + dy * dy;
    if (r2 >= kernel.support2) continue;
    const double rho = s.rho[i];
    const double wv = kernel.w(std::sqrt(r2)) * double(s.mass) / rho;
    cover += wv;
    sum += wv * pressure_of(rho, params, c);
  }
  if (!(cover >= kSensorMinCover)) return 0;
  return std::fmax(0.0, sum / cover);
}

template <class Real>
Observables observe(const ParticleState<Real>& s, const Params& params) {
  Observables o;
  if (s.n == 0) return o;
  const double m = s.mass;
  const double g = params.physics().gravity ? params.g : 0.0;
  const double rho0 = params.rho0;
  o.x_max = -std::numeric_limits<double>::infinity();
  o.rho_min = std::numeric_limits<double>::infinity();
  o.rho_max = -std::numeric_limits<double>::infinity();
  double rel2 = 0;
  const WcsphConstants c = wcsph_constants(params);
  const double depth = params.physics().gravity ? wcsph_water_height(params.scene) : 0.0;
  double sy = 0, sp = 0, syy = 0, syp = 0, deviation = 0;
  for (std::size_t i = 0; i < s.n; ++i) {
    const double x = s.x[2 * i], y = s.x[2 * i + 1];
    const double vx = s.v[2 * i], vy = s.v[2 * i + 1];
    const double rho = s.rho[i];
    o.com_x += x;
    o.com_y += y;
    o.kinetic_energy += 0.5 * m * (vx * vx + vy * vy);
    o.potential_energy += m * g * y;
    o.x_max = std::fmax(o.x_max, x);
    if (y >= kGaugeHeight) o.x_gauge = std::fmax(o.x_gauge, x);
    o.rho_mean += rho;
    o.rho_min = std::fmin(o.rho_min, rho);
    o.rho_max = std::fmax(o.rho_max, rho);
    rel2 += (rho / rho0 - 1) * (rho / rho0 - 1);
    o.volume += m / rho;
    o.y_mean += y;
    o.elastic_energy += m * elastic_energy_per_mass(rho, params, c);
    const double p = pressure_of(rho, params, c);
    sy += y, sp += p, syy += y * y, syp += y * p;
    deviation += std::fabs(p - rho0 * g * (depth - y));
  }
  const double n = static_cast<double>(s.n);
  o.com_x /= n;
  o.com_y /= n;
  o.rho_mean /= n;
  o.rho_rel_rms = std::sqrt(rel2 / n);
  o.y_mean /= n;
  if (depth > 0 && g > 0) {
    const double spread = n * syy - sy * sy;
    o.pressure_slope = spread > 0 ? -(n * syp - sy * sp) / spread / (rho0 * g) : 0.0;
    o.hydrostatic_error = deviation / n / (rho0 * g * depth);
  }
  if (depth > 0 && params.physics().walls) {
    o.sensor_p1 = wall_sensor_pressure(s, params, 1.0, kSensorHeights[0] * depth);
    o.sensor_p2 = wall_sensor_pressure(s, params, 1.0, kSensorHeights[1] * depth);
  }
  return o;
}

template <class Real>
void frame_densities(ParticleState<Real>& state, const Params& params) {
  if (params.model == Model::wcsph) return;
  reference_density(state, params);
}

void check_creatable(const std::string& path, const std::string& what) {
  auto refuse = [&](const std::string& why) {
    throw std::runtime_error(what + " '" + path + "' cannot be written: " + why);
  };
  if (path.empty()) refuse("empty path");
  struct stat info {};
  if (::stat(path.c_str(), &info) == 0) {
    if (S_ISDIR(info.st_mode)) refuse("it is a directory");
    if (::access(path.c_str(), W_OK) != 0) refuse(std::strerror(errno));
    return;
  }
  if (errno != ENOENT) refuse(std::strerror(errno));
  // A new file: its directory must exist and take new entries.
  const std::size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
  if (::stat(dir.c_str(), &info) != 0) refuse("its directory '" + dir + "': " + std::strerror(errno));
  if (!S_ISDIR(info.st_mode)) refuse("'" + dir + "' is not a directory");
  if (::access(dir.c_str(), W_OK | X_OK) != 0) refuse("its directory '" + dir + "': " + std::strerror(errno));
}

ObservablesWriter::ObservablesWriter(const std::string& path) : file_(open_for_writing(path)), path_(path) {
  flushed_or_throw(std::fprintf(file_, "%s\n", kObservablesHeader) > 0, "the header");
}

ObservablesWriter::ObservablesWriter(const std::string& path, std::uint64_t whole_bytes)
    : file_(reopen_cut_back(path, whole_bytes, std::string(kObservablesHeader) + "\n", "--observables")),
      path_(path),
      whole_bytes_(static_cast<long>(whole_bytes)) {}

// After each row: on success remember the length, else close, cut the file back to its whole rows and throw.
void ObservablesWriter::flushed_or_throw(bool printed, const std::string& what) {
  if (printed && std::fflush(file_) == 0 && !std::ferror(file_)) {
    whole_bytes_ = std::ftell(file_);
    return;
  }
  const int error = errno;
  const std::string not_cut = close_and_cut_back(file_, path_, static_cast<std::uint64_t>(whole_bytes_));
  throw OutputWriteError("cannot write " + what + " to '" + path_ + "' (--observables): " + std::strerror(error) +
                         "; " +
                         (not_cut.empty() ? std::string("the rows before it are whole")
                                          : "the file could not be cut back to its whole rows (" + not_cut + ")"));
}

ObservablesWriter::~ObservablesWriter() {
  if (file_) std::fclose(file_);
}

void ObservablesWriter::write(int frame, double t, std::size_t n, const Observables& o) {
  const int printed = std::fprintf(
      file_, "%d,%.9g,%zu,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n",
      frame, t, n, o.com_x, o.com_y, o.kinetic_energy, o.potential_energy, o.x_max, o.rho_mean, o.rho_min, o.rho_max,
      o.rho_rel_rms, o.volume, o.y_mean, o.elastic_energy, o.sensor_p1, o.sensor_p2, o.x_gauge, o.pressure_slope,
      o.hydrostatic_error);
  flushed_or_throw(printed > 0, "frame " + std::to_string(frame) + "'s row");
}

template <class Real>
void write_state_csv(const std::string& path, const ParticleState<Real>& s, const Params& params) {
  std::FILE* file = open_for_writing(path);
  const WcsphConstants c = wcsph_constants(params);
  std::fprintf(file, "id,x,y,vx,vy,rho,p\n");
  for (std::size_t i = 0; i < s.n; ++i) {
    const double rho = s.rho[i];
    std::fprintf(file, "%zu,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", i, double(s.x[2 * i]), double(s.x[2 * i + 1]),
                 double(s.v[2 * i]), double(s.v[2 * i + 1]), rho, pressure_of(rho, params, c));
  }
  const bool failed = std::ferror(file) != 0 || std::fflush(file) != 0;
  const int error = errno;
  if (std::fclose(file) != 0 || failed)
    throw OutputWriteError("cannot write the final state to '" + path +
                           "' (--final-state): " + std::strerror(failed ? error : errno));
}

template Observables observe<float>(const ParticleState<float>&, const Params&);
template Observables observe<double>(const ParticleState<double>&, const Params&);
template void frame_densities<float>(ParticleState<float>&, const Params&);
template void frame_densities<double>(ParticleState<double>&, const Params&);
template double wall_sensor_pressure<float>(const ParticleState<float>&, const Params&, double, double);
template double wall_sensor_pressure<double>(const ParticleState<double>&, const Params&, double, double);
template void write_state_csv<float>(const std::string&, const ParticleState<float>&, const Params&);
template void write_state_csv<double>(const std::string&, const ParticleState<double>&, const Params&);

}  // namespace sph
