// Helpers shared by the test files: running an executable, temporary files, rung lookup.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "common/registry.hpp"
#include "common/scene.hpp"

namespace sph::test {

struct CommandResult {
  int exit_status = -1;  // the process's exit code; 128 + signal when it was killed
  std::string output;    // stdout and stderr together
};

inline CommandResult run_command(const std::string& command) {
  CommandResult result;
  std::FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return result;
  char buffer[4096];
  std::size_t got;
  while ((got = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) result.output.append(buffer, got);
  const int status = pclose(pipe);
  if (WIFEXITED(status))
    result.exit_status = WEXITSTATUS(status);
  else if (WIFSIGNALED(status))
    result.exit_status = 128 + WTERMSIG(status);
  return result;
}

inline const RungEntry& rung_entry(const std::string& ident) { return find_rung_entry(ident); }

/// A rung's simulation in the requested precision.
template <class Real>
std::unique_ptr<Simulation<Real>> make_rung(const RungEntry& entry, const Params& params) {
  if constexpr (std::is_same_v<Real, float>) {
    return entry.make_float(RungConfig{params});
  } else {
    if (!entry.make_double) throw std::logic_error(entry.info->ident + " has no double build");
    return entry.make_double(RungConfig{params});
  }
}

/// A fallen dam: the default scene after `steps` Naive steps, disordered, moving, touching the walls.
template <class Real>
ParticleState<Real> fallen_dam(const Params& params, int steps = 3000) {
  auto naive = make_rung<Real>(rung_entry("naive"), params);
  naive->load(initial_state<Real>(params));
  PhaseTimes times;
  for (int step = 0; step < steps; ++step) {
    naive->compute_forces(times);
    naive->integrate(step == 0, params.dt, times);
  }
  ParticleState<Real> state;
  naive->store(state);
  return state;
}

inline std::string bin(const std::string& name) { return std::string(SPH_BIN_DIR) + "/" + name; }

/// A fresh directory under the system temp dir, removed when the object goes.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "sph-test-XXXXXX").string();
    path_ = mkdtemp(pattern.data()) ? pattern : throw std::runtime_error("mkdtemp failed");
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  [[nodiscard]] std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

inline std::string sha256_of(const std::string& path) {
  const CommandResult r = run_command("sha256sum '" + path + "'");
  return r.exit_status == 0 ? r.output.substr(0, 64) : "sha256sum failed: " + r.output;
}

inline std::uintmax_t file_size(const std::string& path) { return std::filesystem::file_size(path); }

}  // namespace sph::test
