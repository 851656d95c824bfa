// Helpers shared by the test files: running an executable, temporary files, rung lookup.
#pragma once

#include <gtest/gtest.h>
#include <omp.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "common/observables.hpp"
#include "common/registry.hpp"
#include "common/scene.hpp"

namespace sph::test {

/// Restores the OpenMP thread count a test changed.
class ThreadCount {
 public:
  ThreadCount() : saved_(omp_get_max_threads()) {}
  ~ThreadCount() { omp_set_num_threads(saved_); }
  void set(int threads) const { omp_set_num_threads(threads); }

 private:
  int saved_;
};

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

/// Every registered rung's ident, for the registry-parameterised suites (a rung added to the registry
/// is covered with no edit to a test).
inline std::vector<std::string> rung_idents() {
  std::vector<std::string> idents;
  for (const RungEntry& entry : rungs_of(Model::starter)) idents.push_back(entry.info->ident);
  return idents;
}

/// gtest's name for a rung parameter: the ident itself.
inline std::string rung_param_name(const ::testing::TestParamInfo<std::string>& info) { return info.param; }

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

/// What a run in-process saw: observables every `every` steps (frame 0 first), and how it ended.
template <class Real>
struct ObservedRun {
  std::vector<double> t;
  std::vector<Observables> frames;
  std::optional<CheckFailure> failure;  // with step and time filled in
  ParticleState<Real> last;             // the last observed state, with the densities of its positions
};

/// Runs `rung` from the scene's initial state for `steps` steps as the driver does (check every step),
/// observing every `every` steps; stops at the first failed check.
template <class Real>
ObservedRun<Real> run_observed(const RungEntry& entry, const Params& params, long long steps, long long every) {
  ObservedRun<Real> run;
  auto sim = make_rung<Real>(entry, params);
  sim->load(initial_state<Real>(params));
  PhaseTimes times;
  auto observe_now = [&](long long step) {
    sim->store(run.last);
    frame_densities(run.last, params);
    run.t.push_back(static_cast<double>(step) * params.dt);
    run.frames.push_back(observe(run.last, params));
  };
  observe_now(0);
  for (long long step = 1; step <= steps; ++step) {
    if (auto failure = timed_step(*sim, step == 1, params.dt, times)) {
      failure->step = step;
      failure->time = static_cast<double>(step) * params.dt;
      run.failure = failure;
      return run;
    }
    if (step % every == 0) observe_now(step);
  }
  return run;
}

/// Every pair (i < j) closer than h, by the float test r2 < h2 the rungs use: the neighbour-set tests' truth.
inline std::vector<std::pair<std::uint32_t, std::uint32_t>> brute_force_pairs(const ParticleState<float>& s, float h) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  const float h2 = h * h;
  for (std::uint32_t i = 0; i < s.n; ++i) {
    for (std::uint32_t j = i + 1; j < s.n; ++j) {
      const float dx = s.x[2 * i] - s.x[2 * j], dy = s.x[2 * i + 1] - s.x[2 * j + 1];
      if (dx * dx + dy * dy < h2) pairs.emplace_back(i, j);
    }
  }
  return pairs;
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
