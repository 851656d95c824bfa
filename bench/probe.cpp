// The machine's memory bandwidth, for plots/limit.png: a STREAM-style triad a[i] = b[i] + s c[i] over float
// arrays far larger than the caches (3 x 128 MiB), one thread, pinned to the core given (default 0), best
// of 7 passes; and a copy pass. Prints one JSON object. Bytes counted as the arrays read and written
// (the write-allocate read of a is not counted, as STREAM does not).
//
//   build/bin/sph_probe [--core=K]
#include <sched.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  int core = 0;
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--core=", 7) == 0) {
      core = std::atoi(argv[i] + 7);
    } else {
      std::fprintf(stderr, "usage: %s [--core=K]\n", argv[0]);
      return 2;
    }
  }
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(core, &set);
  if (sched_setaffinity(0, sizeof set, &set) != 0) {
    std::fprintf(stderr, "sph_probe: cannot pin to core %d\n", core);
    return 2;
  }
  const std::size_t n = std::size_t{32} << 20;  // 32 Mi floats = 128 MiB per array
  std::vector<float> a(n, 0.0f), b(n, 1.0f), c(n, 2.0f);
  double best_triad = 1e30, best_copy = 1e30;
  for (int pass = 0; pass < 7; ++pass) {
    auto t0 = std::chrono::steady_clock::now();
    for (std::size_t i = 0; i < n; ++i) a[i] = b[i] + 3.0f * c[i];
    best_triad = std::min(best_triad, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    t0 = std::chrono::steady_clock::now();
    std::memcpy(c.data(), a.data(), n * sizeof(float));
    best_copy = std::min(best_copy, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  double check = 0;
  for (std::size_t i = 0; i < n; i += 4096) check += a[i] + c[i];
  std::printf("{\"core\": %d, \"triad_GBps\": %.2f, \"copy_GBps\": %.2f, \"checksum\": %.1f}\n", core,
              3.0 * n * sizeof(float) / best_triad / 1e9, 2.0 * n * sizeof(float) / best_copy / 1e9, check);
  return 0;
}
