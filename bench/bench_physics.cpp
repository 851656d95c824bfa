// What a physics term costs when a scene does not use it (Google Benchmark).
//
// A scene declares its terms (common/params.hpp, Physics) and the force pass is compiled for them
// (common/kernels.hpp, PairTerms): a run with -v 0 runs a pass that has no viscosity term, not a pass
// that multiplies by a zero viscosity. This benchmark times the two passes side by side on the same
// state, the fallen dam (warmed 0.1 s, NoState's grid), with mu = 0 so that both compute the same
// accelerations; the results are compared value by value before anything is timed, and a mismatch stops
// the run with exit 3. The walls are timed the same way: the integration pass with and without them.
//
//   build/bin/sph_bench_physics [--sizes=0.02,0.01,0.005] [Google Benchmark flags]
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "bench/provenance.hpp"
#include "bench/workload.hpp"
#include "common/registry.hpp"
#include "common/scene.hpp"
#include "variants/grids/struct_grid.hpp"
#include "variants/ptrmath_build.hpp"

namespace {

using namespace sph;

struct Workload {
  Params params;
  ParticleGrid<Particle<float>> grid;  // binned, densities computed: ready for a force pass
  GridGeometry geometry{0.05f};
  float mass = 1;
};

bool mismatch = false;

const Workload& workload(float h) {
  static std::map<float, std::unique_ptr<Workload>> cache;
  auto& slot = cache[h];
  if (slot) return *slot;
  slot = std::make_unique<Workload>();
  slot->params = workload_params(h);
  std::unique_ptr<Simulation<float>> warm = find_rung_entry("nostate").make_float(RungConfig{slot->params, 0});
  warm->load(initial_state<float>(slot->params));
  PhaseTimes ignored;
  for (long long s = 0, steps = warmup_steps(slot->params); s < steps; ++s) {
    warm->compute_forces(ignored);
    warm->integrate(s == 0, slot->params.dt, ignored);
  }
  ParticleState<float> state;
  warm->store(state);
  slot->mass = state.mass;
  slot->params.mu = 0;  // both passes then compute the same accelerations
  slot->geometry = GridGeometry(h);
  std::vector<Particle<float>*> box_end;
  build_grid_ptrmath(slot->geometry, state, slot->grid, box_end);
  ContiguousBoxes<Particle<float>> view(slot->grid);
  const KernelConstants<float> K(state.mass, slot->params);
  for (auto& p : slot->grid.particles) p.rho = 0;
  density_all(slot->geometry, view, K);
  return *slot;
}

// One force pass with the given terms: gravity into a, then the pair loop over the grid.
template <class Terms>
void force_pass(const Workload& w, ParticleGrid<Particle<float>>& grid, const KernelConstants<float>& K, Terms terms) {
  for (auto& p : grid.particles) p.ax = 0, p.ay = -K.gravity;
  ContiguousBoxes<Particle<float>> view(grid);
  for (int c = 0; c < w.geometry.columns(); ++c) force_column(w.geometry, view, c, K, terms);
}

template <class Terms>
void BM_ForcePass(benchmark::State& bench, float h) {
  const Workload& w = workload(h);
  ParticleGrid<Particle<float>> grid = w.grid;
  const KernelConstants<float> K(w.mass, w.params);
  // The other pass on a copy, then value equality: the inviscid pass must be the viscous one at mu = 0.
  ParticleGrid<Particle<float>> other = w.grid;
  force_pass(w, grid, K, Terms{});
  force_pass(w, other, K, PairTerms<!Terms::viscosity>{});
  for (std::size_t k = 0; k < grid.particles.size(); ++k) {
    if (grid.particles[k].ax != other.particles[k].ax || grid.particles[k].ay != other.particles[k].ay) {
      mismatch = true;
      bench.SkipWithError("the viscous and inviscid passes disagree at mu = 0");
      return;
    }
  }
  for (auto _ : bench) {
    force_pass(w, grid, K, Terms{});
    benchmark::ClobberMemory();
  }
  bench.counters["n"] = static_cast<double>(grid.particles.size());
  bench.counters["h"] = h;
  bench.counters["particles_per_s"] =
      benchmark::Counter(static_cast<double>(bench.iterations()) * static_cast<double>(grid.particles.size()),
                         benchmark::Counter::kIsRate);
}

template <bool Walls>
void BM_Integrate(benchmark::State& bench, float h) {
  const Workload& w = workload(h);
  ParticleGrid<Particle<float>> grid = w.grid;
  const double dt = w.params.dt;
  for (auto _ : bench) {
    bench.PauseTiming();
    grid.particles = w.grid.particles;  // the same state every time: a few particles at the walls
    bench.ResumeTiming();
    for (auto& p : grid.particles) integrate_particle(p, false, dt, std::bool_constant<Walls>{});
    benchmark::ClobberMemory();
  }
  bench.counters["n"] = static_cast<double>(grid.particles.size());
  bench.counters["h"] = h;
}

std::vector<float> parse_sizes(int& argc, char** argv) {
  std::vector<float> sizes = {2e-2f, 1e-2f, 5e-3f};
  int kept = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--sizes=", 0) == 0) {
      sizes.clear();
      std::stringstream in(arg.substr(8));
      for (std::string part; std::getline(in, part, ',');)
        sizes.push_back(static_cast<float>(parse_real("--sizes", part)));
    } else {
      argv[kept++] = argv[i];
    }
  }
  argc = kept;
  return sizes;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<float> sizes;
  try {
    sizes = parse_sizes(argc, argv);
  } catch (const BadInput& e) {
    std::fprintf(stderr, "sph_bench_physics: error: %s\n", e.what());
    return 2;
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  for (float h : sizes) {
    std::ostringstream suffix;
    suffix << "/h:" << h;
    benchmark::RegisterBenchmark(("force_pass/viscous" + suffix.str()).c_str(), [h](benchmark::State& s) {
      BM_ForcePass<ViscousPairs>(s, h);
    })->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("force_pass/inviscid" + suffix.str()).c_str(), [h](benchmark::State& s) {
      BM_ForcePass<InviscidPairs>(s, h);
    })->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("integrate/walls" + suffix.str()).c_str(), [h](benchmark::State& s) {
      BM_Integrate<true>(s, h);
    })->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("integrate/no_walls" + suffix.str()).c_str(), [h](benchmark::State& s) {
      BM_Integrate<false>(s, h);
    })->Unit(benchmark::kMicrosecond);
  }
  add_provenance_context(static_cast<int>(std::thread::hardware_concurrency()));
  benchmark::AddCustomContext("workload", "dam break warmed 0.1 s by NoState, mu = 0 for both force passes");
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (mismatch) {
    std::fprintf(stderr, "sph_bench_physics: the two force passes disagree; nothing was timed for them\n");
    return 3;
  }
  return 0;
}
