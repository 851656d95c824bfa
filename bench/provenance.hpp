// The provenance every benchmark JSON carries (commit, dirty tree, compiler, flags, CPU, cores), added to
// Google Benchmark's context so that a result file says where it came from.
#pragma once

#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>
#include <thread>

#include "build_info.hpp"

namespace sph {

/// stdout of a shell command, trailing newlines and spaces removed; "unknown" when it printed nothing.
inline std::string command_output(const char* command) {
  std::string out;
  if (std::FILE* pipe = popen(command, "r")) {
    char buf[256];
    while (std::fgets(buf, sizeof buf, pipe)) out += buf;
    pclose(pipe);
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return out.empty() ? "unknown" : out;
}

inline void add_provenance_context(int cores) {
  benchmark::AddCustomContext("git_commit", command_output("git rev-parse --short HEAD 2>/dev/null"));
  benchmark::AddCustomContext("git_dirty", command_output("git status --porcelain 2>/dev/null | head -c1 | wc -c"));
  benchmark::AddCustomContext("compiler", std::string("g++ ") + __VERSION__);
  benchmark::AddCustomContext("flags", SPH_BUILD_FLAGS);
  benchmark::AddCustomContext("cpu_model", command_output("grep -m1 'model name' /proc/cpuinfo | cut -d: -f2"));
  benchmark::AddCustomContext("cores", std::to_string(cores));
}

}  // namespace sph
