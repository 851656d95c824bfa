// sph_balance: how well LoadBal's and WorkBal's column ranges would balance 2-64 threads, from timed per-column
// costs (issue 11, "load balancing by work"). Nothing here is a rung; it measures the partitions.
//
// For each size and moment of the dam break: the state (SimdPar, the fastest rung, run from the initial
// lattice), put into LoadBal's grid; every column's density and force pass (variants/grids/box_pairs.hpp, the
// half-shell traversal all the grid rungs share) timed on its own, one thread, the minimum of --repeats; then
// for each thread count the two partitions (partitionJobs over particle counts, LoadBal; over the columns'
// estimated work, WorkBal) and the step time each predicts: the report's even/odd phases each end at a
// barrier, so a phase lasts as long as its busiest thread, and the prediction is the sum over the four phases
// (density even, odd; force even, odd) of the largest thread's cost. Imbalance = predicted / (total / threads).
// A third partition, over the timed costs themselves, shows what partitionJobs does given exact weights.
//
//   sph_balance [--sizes=0.005,0.0025] [--times=0.1,0.3] [--threads=2,4,8,16,64] [--repeats=5]
// Prints CSV: h,n,t,threads,columns,imbalance_count,imbalance_work,imbalance_measured,predicted_count_ms,
// predicted_work_ms.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "common/registry.hpp"
#include "common/scene.hpp"
#include "variants/grids/box_pairs.hpp"
#include "variants/loadbal.hpp"
#include "variants/padpart.hpp"
#include "variants/parallel_rung.hpp"
#include "variants/workbal.hpp"

namespace {

using namespace sph;

std::vector<double> numbers(const std::string& text, const char* what) {
  std::vector<double> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !(v > 0)) {
      std::cerr << "sph_balance: error: " << what << " takes comma-separated positive numbers, got '" << text << "'\n";
      std::exit(2);
    }
    out.push_back(v);
  }
  return out;
}

/// LoadBal's layout with its box arrays open to the timing loop.
struct OpenLayout : ContiguousLayout<PaddedParticle<float>> {
  [[nodiscard]] const ParticleGrid<PaddedParticle<float>>& grid() const { return current_; }
};

/// Predicted step seconds of a partition: per phase (density/force x even/odd columns), the busiest thread.
double predicted(const std::vector<int>& first, const std::vector<double>& density, const std::vector<double>& force) {
  double total = 0;
  for (const std::vector<double>* pass : {&density, &force})
    for (int parity = 0; parity < 2; ++parity) {
      double busiest = 0;
      for (std::size_t t = 0; t + 1 < first.size(); ++t) {
        double cost = 0;
        for (int c = first[t]; c < first[t + 1]; ++c)
          if ((c & 1) == parity) cost += (*pass)[static_cast<std::size_t>(c)];
        busiest = std::max(busiest, cost);
      }
      total += busiest;
    }
  return total;
}

}  // namespace

int main(int argc, char** argv) {
  std::string sizes = "0.005,0.0025", times = "0.1,0.3", threads = "2,4,8,16,64";
  int repeats = 5;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&](const char* key) -> const char* {
      const std::string k = std::string(key) + "=";
      return arg.rfind(k, 0) == 0 ? argv[i] + k.size() : nullptr;
    };
    if (const char* v = value("--sizes")) {
      sizes = v;
    } else if (const char* v2 = value("--times")) {
      times = v2;
    } else if (const char* v3 = value("--threads")) {
      threads = v3;
    } else if (const char* v4 = value("--repeats")) {
      repeats = std::atoi(v4);
    } else {
      std::cerr << "usage: sph_balance [--sizes=H,..] [--times=T,..] [--threads=P,..] [--repeats=K]\n"
                   "  the imbalance LoadBal's (count) and WorkBal's (work) column ranges would have at P threads, "
                   "from timed per-column costs of the dam break at size H, time T\n";
      return arg == "--help" || arg == "-h" ? 0 : 2;
    }
  }
  const std::vector<double> hs = numbers(sizes, "--sizes"), ts = numbers(times, "--times");
  std::vector<int> team;
  for (double p : numbers(threads, "--threads")) team.push_back(static_cast<int>(p));
  if (repeats < 1) {
    std::cerr << "sph_balance: error: --repeats must be at least 1\n";
    return 2;
  }

  std::cout << "h,n,t,threads,columns,imbalance_count,imbalance_work,imbalance_measured,predicted_count_ms,"
               "predicted_work_ms\n";
  for (const double h : hs) {
    Params params;
    params.h = static_cast<float>(h);
    params.dt = static_cast<float>(1e-4 * std::min(1.0, h / 0.01));  // the ladder's workload (bench/workload.hpp)
    ParticleState<float> state = place_particles<float>(params.scene, params.h, params.spacing_ratio);
    normalise_mass(state, params);
    auto sim = find_rung_entry("simdpar").make_float(RungConfig{params, state.n});
    sim->load(state);
    PhaseTimes ignored;
    long long step = 0;
    for (const double t : ts) {
      for (; static_cast<double>(step) * params.dt < t; ++step) {
        if (auto failure = timed_step(*sim, step == 0, params.dt, ignored)) {
          std::cerr << "sph_balance: " << failure->describe() << "\n";
          return 3;
        }
      }
      ParticleState<float> now;
      sim->store(now);
      const GridGeometry grid(params.h);
      OpenLayout layout;
      layout.build(grid, now);
      auto boxes = layout.view();
      const KernelConstants<float> K(now.mass, params);
      const int columns = grid.columns();
      std::vector<double> density(static_cast<std::size_t>(columns), 1e300), force = density;
      std::vector<std::size_t> count(static_cast<std::size_t>(columns)), work(count.size());
      for (int c = 0; c < columns; ++c) {
        count[c] = layout.column_count(grid, c);
        work[c] = column_work(grid, boxes, c);
      }
      using Clock = std::chrono::steady_clock;
      for (int r = 0; r < repeats; ++r) {
        for (int c = 0; c < columns; ++c) {  // densities of every column first: the force pass reads them
          const auto t0 = Clock::now();
          density_column(grid, boxes, c, K);
          density[c] = std::min(density[c], std::chrono::duration<double>(Clock::now() - t0).count());
        }
        with_pair_terms(K.viscous, [&](auto terms) {
          for (int c = 0; c < columns; ++c) {
            const auto t0 = Clock::now();
            force_column(grid, boxes, c, K, terms);
            force[c] = std::min(force[c], std::chrono::duration<double>(Clock::now() - t0).count());
          }
        });
      }
      double total = 0;
      for (int c = 0; c < columns; ++c) total += density[c] + force[c];
      // The measured costs themselves as weights (in nanoseconds): partitionJobs given this state's true
      // per-column costs (it balances whole ranges, not the even and odd phases separately).
      std::vector<std::size_t> measured(count.size());
      for (int c = 0; c < columns; ++c) measured[c] = static_cast<std::size_t>(1e9 * (density[c] + force[c]));
      for (const int p : team) {
        const double by_count = predicted(partition_jobs(count, p), density, force);
        const double by_work = predicted(partition_jobs(work, p), density, force);
        const double by_time = predicted(partition_jobs(measured, p), density, force);
        const double ideal = total / p;
        std::printf("%g,%zu,%g,%d,%d,%.4f,%.4f,%.4f,%.4f,%.4f\n", h, now.n, t, p, columns, by_count / ideal,
                    by_work / ideal, by_time / ideal, 1e3 * by_count, 1e3 * by_work);
      }
      std::fflush(stdout);
    }
  }
  return 0;
}
