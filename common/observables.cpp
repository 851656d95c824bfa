#include "observables.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "reference.hpp"

namespace sph {

namespace {

std::FILE* open_for_writing(const std::string& path) {
  std::FILE* file = std::fopen(path.c_str(), "w");
  if (!file) throw std::runtime_error("cannot open '" + path + "' for writing: " + std::strerror(errno));
  return file;
}

}  // namespace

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
  for (std::size_t i = 0; i < s.n; ++i) {
    const double x = s.x[2 * i], y = s.x[2 * i + 1];
    const double vx = s.v[2 * i], vy = s.v[2 * i + 1];
    const double rho = s.rho[i];
    o.com_x += x;
    o.com_y += y;
    o.kinetic_energy += 0.5 * m * (vx * vx + vy * vy);
    o.potential_energy += m * g * y;
    o.x_max = std::fmax(o.x_max, x);
    o.rho_mean += rho;
    o.rho_min = std::fmin(o.rho_min, rho);
    o.rho_max = std::fmax(o.rho_max, rho);
    rel2 += (rho / rho0 - 1) * (rho / rho0 - 1);
  }
  const double n = static_cast<double>(s.n);
  o.com_x /= n;
  o.com_y /= n;
  o.rho_mean /= n;
  o.rho_rel_rms = std::sqrt(rel2 / n);
  return o;
}

template <class Real>
void frame_densities(ParticleState<Real>& state, const Params& params) {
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

ObservablesWriter::ObservablesWriter(const std::string& path) : file_(open_for_writing(path)) {
  std::fprintf(file_, "%s\n", kObservablesHeader);
  std::fflush(file_);
}

ObservablesWriter::~ObservablesWriter() {
  if (file_) std::fclose(file_);
}

void ObservablesWriter::write(int frame, double t, std::size_t n, const Observables& o) {
  std::fprintf(file_, "%d,%.9g,%zu,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", frame, t, n, o.com_x, o.com_y,
               o.kinetic_energy, o.potential_energy, o.x_max, o.rho_mean, o.rho_min, o.rho_max, o.rho_rel_rms);
  std::fflush(file_);
}

template <class Real>
void write_state_csv(const std::string& path, const ParticleState<Real>& s, const Params& params) {
  std::FILE* file = open_for_writing(path);
  std::fprintf(file, "id,x,y,vx,vy,rho,p\n");
  for (std::size_t i = 0; i < s.n; ++i) {
    const double rho = s.rho[i];
    std::fprintf(file, "%zu,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", i, double(s.x[2 * i]), double(s.x[2 * i + 1]),
                 double(s.v[2 * i]), double(s.v[2 * i + 1]), rho, double(params.k) * (rho - double(params.rho0)));
  }
  if (std::fclose(file) != 0) throw std::runtime_error("cannot write '" + path + "'");
}

template Observables observe<float>(const ParticleState<float>&, const Params&);
template Observables observe<double>(const ParticleState<double>&, const Params&);
template void frame_densities<float>(ParticleState<float>&, const Params&);
template void frame_densities<double>(ParticleState<double>&, const Params&);
template void write_state_csv<float>(const std::string&, const ParticleState<float>&, const Params&);
template void write_state_csv<double>(const std::string&, const ParticleState<double>&, const Params&);

}  // namespace sph
