// The machine's memory bandwidth, for plots/limit.png: a STREAM-style triad a[i] = b[i] + s c[i] over float
// arrays far larger than the caches (3 x 128 MiB), one thread, pinned to the core given (default 0), best
// of 7 passes; and a copy pass. Bytes counted as the arrays read and written (the write-allocate read of a is
// not counted, as STREAM does not).
//
// Then what the SIMD rungs' pair kernels pay to fetch a neighbour's fields (variants/lists/simd_kernels.cpp), on an
// array that fits the core's caches (16,900 records of 16 bytes, the neighbours of each lane within 128 slots of
// it, as a sorted list's are): ns per float fetched by the vector gather instruction (Highway's GatherIndex,
// this machine's best target), and ns per 16-byte record fetched by one vector load. Best of 7 passes each.
// And the core's measured float FMA peak: 12 independent chains of vector multiply-adds on registers (enough to
// cover the FMA latency on every target), in GFLOP/s counting an FMA as two flops (the wcsph rungs' fraction of peak,
// docs/wcsph_limit.md). Prints one JSON object.
//
//   build/bin/sph_probe [--core=K]
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "bench/probe.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
// clang-format off: foreach_target.h must come before highway.h
#include "hwy/highway.h"
// clang-format on

#include <sched.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

HWY_BEFORE_NAMESPACE();
namespace probe {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Sum of data[index[k]] over k, a vector of lanes per gather.
float GatherSum(const float* HWY_RESTRICT data, const std::int32_t* HWY_RESTRICT index, std::size_t count) {
  const hn::ScalableTag<float> d;
  const hn::RebindToSigned<decltype(d)> di;
  auto sum = hn::Zero(d);
  for (std::size_t k = 0; k + hn::Lanes(d) <= count; k += hn::Lanes(d))
    sum = hn::Add(sum, hn::GatherIndex(d, data, hn::LoadU(di, index + k)));
  return hn::GetLane(hn::SumOfLanes(d, sum));
}

// Sum of the 16-byte records records[4 index[k] ..] over k, one 128-bit load each.
float RecordSum(const float* HWY_RESTRICT records, const std::int32_t* HWY_RESTRICT index, std::size_t count) {
#if HWY_TARGET == HWY_SCALAR  // no 128-bit vectors: four scalar loads
  float sum = 0;
  for (std::size_t k = 0; k < count; ++k)
    for (std::size_t f = 0; f < 4; ++f) sum += records[4 * static_cast<std::size_t>(index[k]) + f];
  return sum;
#else
  const hn::FixedTag<float, 4> d;
  auto at = [&](std::size_t k) { return hn::LoadU(d, records + 4 * static_cast<std::size_t>(index[k])); };
  auto s0 = hn::Zero(d), s1 = s0, s2 = s0, s3 = s0;  // four chains: the loads, not the adds' latency, bound it
  for (std::size_t k = 0; k + 4 <= count; k += 4)
    s0 = hn::Add(s0, at(k)), s1 = hn::Add(s1, at(k + 1)), s2 = hn::Add(s2, at(k + 2)), s3 = hn::Add(s3, at(k + 3));
  return hn::GetLane(hn::SumOfLanes(d, hn::Add(hn::Add(s0, s1), hn::Add(s2, s3))));
#endif
}

// `rounds` x 12 independent vector FMA chains; returns the sum (so nothing is optimised away) and sets `flops`.
float FmaChains(std::size_t rounds, double* flops) {
  const hn::ScalableTag<float> d;
  const auto a = hn::Set(d, 0.999999f), b = hn::Set(d, 1e-7f);
  auto c0 = hn::Set(d, 1.0f), c1 = c0, c2 = c0, c3 = c0, c4 = c0, c5 = c0;
  auto c6 = c0, c7 = c0, c8 = c0, c9 = c0, c10 = c0, c11 = c0;
  for (std::size_t r = 0; r < rounds; ++r) {
    c0 = hn::MulAdd(c0, a, b), c1 = hn::MulAdd(c1, a, b), c2 = hn::MulAdd(c2, a, b), c3 = hn::MulAdd(c3, a, b);
    c4 = hn::MulAdd(c4, a, b), c5 = hn::MulAdd(c5, a, b), c6 = hn::MulAdd(c6, a, b), c7 = hn::MulAdd(c7, a, b);
    c8 = hn::MulAdd(c8, a, b), c9 = hn::MulAdd(c9, a, b), c10 = hn::MulAdd(c10, a, b), c11 = hn::MulAdd(c11, a, b);
  }
  *flops = 2.0 * 12 * static_cast<double>(hn::Lanes(d)) * static_cast<double>(rounds);
  const auto sum =
      hn::Add(hn::Add(hn::Add(c0, c1), hn::Add(c2, c3)),
              hn::Add(hn::Add(hn::Add(c4, c5), hn::Add(c6, c7)), hn::Add(hn::Add(c8, c9), hn::Add(c10, c11))));
  return hn::GetLane(hn::SumOfLanes(d, sum));
}

const char* TargetName() { return hwy::TargetName(HWY_TARGET); }

}  // namespace HWY_NAMESPACE
}  // namespace probe
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace probe {
HWY_EXPORT(GatherSum);
HWY_EXPORT(RecordSum);
HWY_EXPORT(FmaChains);
HWY_EXPORT(TargetName);

// Best of 7 passes of f(), in ns per fetched item.
template <class F>
double best_ns(std::size_t items, F&& f) {
  double best = 1e30;
  for (int pass = 0; pass < 7; ++pass) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return best * 1e9 / static_cast<double>(items);
}
}  // namespace probe

int main(int argc, char** argv) {
  int core = 0;
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--core=", 7) == 0) {
      core = std::atoi(argv[i] + 7);
    } else if (std::strcmp(argv[i], "--target") == 0) {
      // The Highway target this machine dispatches to (tests/rung_bytes.sh keys the rungs' hashes by it).
      std::printf("%s\n", HWY_DYNAMIC_DISPATCH(probe::TargetName)());
      return 0;
    } else {
      std::fprintf(stderr, "usage: %s [--core=K | --target]\n", argv[0]);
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

  const std::size_t particles = 16900, fetches = std::size_t{1} << 20, rounds = 16;
  std::vector<float> records(4 * particles + 64, 1.0f);
  std::vector<std::int32_t> index(fetches);
  std::uint32_t state = 1;  // a fixed linear congruential sequence: the same indices on every run
  for (std::size_t k = 0; k < fetches; ++k) {
    state = state * 1664525u + 1013904223u;
    const std::size_t near = (k / 16) % particles;  // lanes of one group, neighbours within 128 slots
    index[k] = static_cast<std::int32_t>((near + (state >> 25)) % particles);
  }
  float sink = 0;
  const double gather_ns = probe::best_ns(rounds * fetches, [&] {
    for (std::size_t r = 0; r < rounds; ++r)
      sink += HWY_DYNAMIC_DISPATCH(probe::GatherSum)(records.data(), index.data(), fetches);
  });
  const double record_ns = probe::best_ns(rounds * fetches, [&] {
    for (std::size_t r = 0; r < rounds; ++r)
      sink += HWY_DYNAMIC_DISPATCH(probe::RecordSum)(records.data(), index.data(), fetches);
  });
  double fma_flops = 0;
  const double fma_ns = probe::best_ns(1, [&] { sink += HWY_DYNAMIC_DISPATCH(probe::FmaChains)(1 << 24, &fma_flops); });
  std::printf(
      "{\"core\": %d, \"triad_GBps\": %.2f, \"copy_GBps\": %.2f, \"simd_target\": \"%s\", "
      "\"gather_ns_per_float\": %.3f, \"load_ns_per_record\": %.3f, \"fma_peak_GFLOPs\": %.1f, "
      "\"checksum\": %.1f}\n",
      core, 3.0 * n * sizeof(float) / best_triad / 1e9, 2.0 * n * sizeof(float) / best_copy / 1e9,
      HWY_DYNAMIC_DISPATCH(probe::TargetName)(), gather_ns, record_ns, fma_flops / fma_ns,
      check + (sink > 0 ? 0.0 : 1.0));
  return 0;
}
#endif  // HWY_ONCE
