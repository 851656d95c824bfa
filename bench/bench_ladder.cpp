// Google Benchmark over every registered rung x particle count (x threads, for parallel rungs).
//
// Workload (bench/workload.hpp): the default dam break at size h with dt scaled to keep c0 dt / h at
// or below its h = 1e-2 value, warmed up for 0.1 simulated seconds by Static so the column is
// falling; every point is then validated on that state by its rung's gate (same-state densities and
// accelerations against Naive or the double reference, common/validate.hpp) before anything is timed, and
// a failure stops the run with exit 3: nothing is timed after it, and before the first timing nothing is. Each
// iteration loads the warm state (untimed) and runs a window of steps (forces, leapfrog, walls, state check; no
// output), timed in wall-clock time.
//
//   build/bin/sph_bench [--sizes=0.05,0.02,0.01,0.005] [--rungs=naive,nostate] [--window=10]
//                       [--max-threads=N] [--max-step-seconds=S] [--scene=dam] [--progress]
//                       [--calibrate] [--pin-core=K|fastest] [--warm-rung=static] [--warm-seconds=0.1] [--skin=S]
//                       [--box-scale=S] [--spacing-ratio=R] [--leaf-size=L] [--evict-every=K] [--evict-margin=M]
//                       [--physics=starter|wcsph] [Google Benchmark flags]
// --physics: which model's rungs are timed (their gate's model; default starter). Under wcsph, h is the smoothing
// length (the spacing h / 1.5 unless --spacing-ratio is given), dt the model's default (c0 dt / h = 0.2), the warm-up
// WcsphPar's unless --warm-rung is given, n the fluid particles (the wall particles are reported beside it), and the
// neighbours those within the support 2h.
// --scene: any scene of --help (default dam, the report's workload); e.g. dam-mm, a small fluid body,
// for BBox against NoState.
// --calibrate: each core's one-thread rate (NoState, pinned) before and after, in the JSON context and in
// $SPH_CALIBRATION_OUT; --pin-core: where one-thread points run (fastest: the faster core of the calibration);
// --warm-rung / --warm-seconds: the warm-up (the large sweep warms with SimdPar for 0.02 s).
// The rung options --skin, --box-scale, --spacing-ratio, --leaf-size, --evict-every and --evict-margin are the
// simulators' (common/params.hpp, set_rung_option: the same ranges and messages), for every point; --box-scale
// applies after the warm-up (which runs at 1), so every scale times the same state.
// --fault=RUNG: a test hook; RUNG is built with h 1% too large, so its gate must stop the run (exit 3).
// --max-step-seconds: a point whose validation step took longer is skipped (with its measured step
// time as the reason), never extrapolated: how the sweep keeps Naive to the sizes it can afford.
#include <benchmark/benchmark.h>
#include <omp.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "bench/provenance.hpp"
#include "bench/workload.hpp"
#include "common/reference.hpp"
#include "common/registry.hpp"
#include "common/scene.hpp"
#include "common/validate.hpp"
#include "common/wcsph.hpp"
#include "variants/grids/box_pairs.hpp"
#include "variants/lists/simd_kernels.hpp"

namespace {

using namespace sph;

std::size_t& benchmark_point_count();

/// --pin-core's two values that are not a core: any core (no pinning), and the fastest of the calibration.
constexpr int kAnyCore = -1;
constexpr int kFastestCore = -2;

/// The harness's options: all of them, read from the command line once (parse_options) and then only read.
struct Options {
  std::vector<float> sizes = {5e-2f, 2e-2f, 1e-2f, 5e-3f};
  std::vector<std::string> rungs;  // empty: all
  int window = 10;
  int max_threads = 0;          // 0: the number of processors
  double max_step_seconds = 0;  // 0: no limit
  bool progress = false;
  Scene scene = Scene::dam;
  // --calibrate: each core's one-thread rate, before and after the timings, and again next to every timed point
  // (3 rounds of 20 steps, about 50 ms), because which core is slow changes within minutes (results/limit_cores.json:
  // the two swapped during one sweep).
  bool calibrate = false;
  int pin_core = kAnyCore;               // --pin-core=K: one-thread points run pinned to core K, or the fastest
  std::string warm_rung = "static";      // --warm-rung: the rung that warms the dam up before timing
  double warm_seconds = kWarmupSeconds;  // --warm-seconds: how long it falls before timing
  std::string fault_rung;                // --fault=RUNG (a test hook): RUNG is built with h 1% too large
  Model physics = Model::starter;        // --physics: whose rungs, and the workload's model
  bool warm_rung_given = false;
  bool spacing_ratio_given = false;
  // The rung options (set_rung_option): --skin, --box-scale, --spacing-ratio, --leaf-size, --evict-every,
  // --evict-margin. Only those fields are read.
  Params rung;

  /// Whether the cores are measured next to every point: for --calibrate, and to find the fastest one.
  [[nodiscard]] bool calibrates_each_point() const { return calibrate || pin_core == kFastestCore; }
};

// ---- the machine's cores ------------------------------------------------------------------------------

/// The machine's processors, counted before anything is pinned (omp_get_num_procs counts the calling
/// thread's affinity mask, so it says 1 once the thread is pinned).
int machine_processors() {
  static const int processors = static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN));
  return processors;
}

/// Pins the calling thread to one core (or, with core < 0, lets it run on all of them again).
void pin_to(int core) {
  cpu_set_t set;
  CPU_ZERO(&set);
  const int processors = machine_processors();
  for (int c = 0; c < processors; ++c)
    if (core < 0 || c == core) CPU_SET(c, &set);
  sched_setaffinity(0, sizeof set, &set);
}

/// The one-thread rate (particle-steps per second) of a fixed small workload, pinned to each core in turn,
/// interleaved over 5 rounds, median per core: what each core delivers now. On this VM the cores differ and
/// which one is slower changes (results/limit_cores.json), so a parallel figure is read against the
/// sum of these (the machine's capacity), not against twice one core.
std::vector<double> calibrate_cores(int rounds = 5, int steps = 40) {
  const int processors = machine_processors();
  Params p = workload_params(1e-2f);
  static const ParticleState<float> start = initial_state<float>(p);
  std::vector<std::vector<double>> rates(processors);
  const int saved_threads = omp_get_max_threads();
  omp_set_num_threads(1);
  for (int round = 0; round < rounds; ++round) {
    for (int core = 0; core < processors; ++core) {
      pin_to(core);
      auto sim = find_rung_entry("nostate").make_float(RungConfig{p, start.n});
      sim->load(start);
      PhaseTimes ignored;
      const auto t0 = WallClock::now();
      for (int s = 0; s < steps; ++s) timed_step(*sim, s == 0, p.dt, ignored);
      rates[core].push_back(steps * static_cast<double>(start.n) / seconds_since(t0));
    }
  }
  pin_to(-1);
  omp_set_num_threads(saved_threads);
  std::vector<double> medians;
  for (auto& r : rates) {
    std::sort(r.begin(), r.end());
    medians.push_back(r[r.size() / 2]);
  }
  return medians;
}

std::string format_rates(const std::vector<double>& rates) {
  std::ostringstream out;
  out.precision(4);
  for (std::size_t c = 0; c < rates.size(); ++c) out << (c ? "," : "") << rates[c];
  return out.str();
}

/// "which rung, which n, how far" on stderr, once per point and repetition.
void report_progress(const std::string& name, std::size_t n) {
  static std::map<std::string, int> runs;
  static int points = 0;
  const int run = ++runs[name];
  if (run == 1) ++points;
  std::fprintf(stderr, "sph_bench: %s (n = %zu), run %d; %d of %d points started\n", name.c_str(), n, run, points,
               static_cast<int>(benchmark_point_count()));
}

std::size_t& benchmark_point_count() {
  static std::size_t count = 0;
  return count;
}

struct Workload {
  Params params;
  ParticleState<float> start;
  double neighbours_per_particle = 0;       // others within h (wcsph: 2h), on average (each pair counted for both)
  double grid_candidates_per_particle = 0;  // pairs the half-shell over h-boxes tests, counted for both
};

/// Others within h per particle, and the candidates per particle of the report's half-shell traversal over
/// boxes of side >= h x --box-scale (each pair counted for both particles): the work the traversal does
/// against the work the physics needs.
void count_neighbours(Workload& w) {
  const std::size_t n = w.start.n;
  const bool wcsph = w.params.model == Model::wcsph;
  const float support = wcsph ? 2 * w.params.h : w.params.h;
  w.neighbours_per_particle = static_cast<double>(find_neighbours(w.start, support).neighbours.size()) / n;
  if (wcsph) return;  // the report's half-shell is the starter's traversal
  const GridGeometry grid(w.params.grid_box_side());
  struct BoxCounts {
    std::vector<std::size_t> of;
    [[nodiscard]] std::size_t count(std::size_t b) const { return of[b]; }
  } boxes{std::vector<std::size_t>(grid.boxes(), 0)};
  for (std::size_t i = 0; i < n; ++i) ++boxes.of[grid.box_of(w.start.x[2 * i], w.start.x[2 * i + 1])];
  const double pairs = count_candidate_pairs(grid, boxes);
  w.grid_candidates_per_particle = 2 * pairs / static_cast<double>(n);
}

/// The workload at size h (options: the scene, the warm-up and the rung options), built once per size.
const Workload& workload(float h, const Options& options) {
  static std::map<float, std::unique_ptr<Workload>> cache;
  auto& slot = cache[h];
  if (!slot) {
    slot = std::make_unique<Workload>();
    slot->params = workload_params(h);
    slot->params.scene = options.scene;
    slot->params.skin = options.rung.skin;
    slot->params.leaf_size = options.rung.leaf_size;
    slot->params.evict_every = options.rung.evict_every;
    slot->params.evict_margin = options.rung.evict_margin;
    slot->params.spacing_ratio = options.rung.spacing_ratio;
    if (options.physics == Model::wcsph) {
      slot->params.use_wcsph();  // the model's spacing ratio and its default dt at this h
      if (options.spacing_ratio_given) {
        slot->params.spacing_ratio = options.rung.spacing_ratio;
        slot->params.dt = static_cast<float>(wcsph_default_dt(slot->params));
      }
    }
#pragma omp parallel
    pin_to(-1);  // the warm-up runs on every core, whatever the last point was pinned to
    // Static on every core: all parallel rungs give the same bits at any thread count, so the warm state
    // is the same on every machine, and large sizes warm up in parallel.
    omp_set_num_threads(machine_processors());
    const std::string& warm_rung =
        options.physics == Model::wcsph && !options.warm_rung_given ? std::string("wcsphpar") : options.warm_rung;
    std::unique_ptr<Simulation<float>> warm = find_rung_entry(warm_rung).make_float(RungConfig{slot->params, 0});
    warm->load(initial_state<float>(slot->params));
    PhaseTimes ignored;
    const long long steps = static_cast<long long>(options.warm_seconds / static_cast<double>(slot->params.dt) + 0.5);
    for (long long s = 0; s < steps; ++s) {
      warm->compute_forces(ignored);
      warm->integrate(s == 0, slot->params.dt, ignored);
    }
    if (auto failure = warm->check()) {
      std::fprintf(stderr, "warm-up at h = %g failed: %s\n", h, failure->describe().c_str());
      std::exit(3);
    }
    warm->store(slot->start);
    // After the warm-up, so that every --box-scale times the same state (the warm rung's sums depend on
    // its boxes).
    slot->params.box_scale = options.rung.box_scale;
    count_neighbours(*slot);
  }
  return *slot;
}

std::string point_key(const RungEntry& entry, float h) { return entry.info->ident + "/" + std::to_string(h); }

/// The rung as the sweep builds it, on the workload's state: with the workload's parameters, except the
/// --fault rung, whose h is 1% too large (its densities and forces are then wrong by far more than any gate
/// allows, while it still runs like any rung).
std::unique_ptr<Simulation<float>> make_point_rung(const RungEntry& entry, const Workload& w, const Options& options) {
  Params params = w.params;
  if (entry.info->ident == options.fault_rung) params.h *= 1.01f;
  return entry.make_float(RungConfig{params, w.start.n});
}

/// Stops the sweep: a rung that fails its gate is never timed, nor is anything after it.
[[noreturn]] void stop_on_validation_failure(const RungEntry& entry, float h, std::size_t n,
                                             const SameStateErrors& errors) {
  std::fprintf(stderr, "sph_bench: VALIDATION FAILED (gate %s): %s at h = %g (n = %zu): %s; nothing more is timed\n",
               gate_name(entry.info->gate), entry.info->ident.c_str(), static_cast<double>(h), n,
               errors.describe().c_str());
  std::exit(3);
}

/// Points skipped for cost, with their reasons (filled by plan_affordability before any timing).
std::map<std::string, std::string>& unaffordable() {
  static std::map<std::string, std::string> skips;
  return skips;
}

/// With --max-step-seconds, decides before timing which points are affordable, rung by rung in order
/// of increasing n: one untimed force evaluation (at one thread) measures a step; a step over the limit
/// is skipped with its measured time. Once a rung has been measured, a step predicted from its measured
/// growth (t ~ n^p, p from its last two sizes, 2 after one) to exceed four times the limit is not run at
/// all: Naive at 1e6 particles would take minutes for its one probe. Skipped points are recorded with
/// their reason; no time is ever extrapolated into the results.
void plan_affordability(const Options& options, const std::vector<const RungEntry*>& rungs) {
  if (options.max_step_seconds <= 0) return;
  std::vector<float> sizes = options.sizes;
  std::sort(sizes.begin(), sizes.end(), std::greater<>());  // larger h first: increasing n
  omp_set_num_threads(1);
  for (const RungEntry* entry : rungs) {
    std::vector<std::pair<double, double>> probes;  // (n, seconds per force evaluation)
    for (float h : sizes) {
      const Workload& w = workload(h, options);
      omp_set_num_threads(1);
      const double n = static_cast<double>(w.start.n);
      std::ostringstream why;
      why.precision(3);
      std::unique_ptr<Simulation<float>> sim;
      try {
        sim = make_point_rung(*entry, w, options);
      } catch (const BadInput&) {
        continue;  // the rung refuses the size itself; run_window records its own message
      }
      if (!probes.empty()) {
        const auto [n1, t1] = probes.back();
        double p = 2;
        if (probes.size() >= 2 && n1 > probes[probes.size() - 2].first) {
          const auto [n0, t0] = probes[probes.size() - 2];
          p = std::clamp(std::log(t1 / t0) / std::log(n1 / n0), 1.0, 3.0);
        }
        const double predicted = t1 * std::pow(n / n1, p);
        if (predicted > 4 * options.max_step_seconds) {
          why << "skipped: a step would take about " << predicted << " s (measured " << t1 << " s at n = " << n1
              << ", growth n^" << p << "), over the limit of " << options.max_step_seconds
              << " s per step; not run, not extrapolated";
          unaffordable()[point_key(*entry, h)] = why.str();
          continue;
        }
      }
      sim->load(w.start);
      PhaseTimes untimed;
      const auto start = WallClock::now();
      sim->compute_forces(untimed);
      const double seconds = seconds_since(start);
      probes.emplace_back(n, seconds);
      if (seconds > options.max_step_seconds) {
        why << "skipped: one force evaluation took " << seconds << " s, over the limit of " << options.max_step_seconds
            << " s per step (not extrapolated)";
        unaffordable()[point_key(*entry, h)] = why.str();
      }
    }
  }
}

/// Before anything is timed, every point that will be timed is validated on its state by its gate (parallel
/// rungs on all their threads): a failure stops the sweep with exit 3 and no timings at all.
void validate_every_point(const Options& options, const std::vector<const RungEntry*>& rungs, int max_threads) {
  for (const RungEntry* entry : rungs) {
    for (float h : options.sizes) {
      if (unaffordable().count(point_key(*entry, h))) continue;
      const Workload& w = workload(h, options);
      omp_set_num_threads(entry->info->kind == RungKind::serial ? 1 : max_threads);
      std::unique_ptr<Simulation<float>> sim;
      try {
        sim = make_point_rung(*entry, w, options);
      } catch (const BadInput&) {
        continue;  // the rung refuses the size itself; run_window records its message
      }
      const SameStateErrors errors = gated_state_errors(entry->info->gate, *sim, w.start, w.params);
      if (!errors.pass()) stop_on_validation_failure(*entry, h, w.start.n, errors);
      if (options.progress)
        std::fprintf(stderr, "sph_bench: %s at h = %g (n = %zu) passed the %s gate\n", entry->info->ident.c_str(),
                     static_cast<double>(h), w.start.n, gate_name(entry->info->gate));
    }
  }
}

void run_window(benchmark::State& bench, const RungEntry& entry, float h, int threads, const Options& options) {
  const int window = options.window;
  const Workload& w = workload(h, options);
  if (options.progress) {
    std::ostringstream name;
    name << entry.info->ident << " h = " << h << " threads = " << threads;
    report_progress(name.str(), w.start.n);
  }
  if (const auto skip = unaffordable().find(point_key(entry, h)); skip != unaffordable().end()) {
    bench.SkipWithError(skip->second.c_str());
    return;
  }
  // The cores now: a one-thread point runs on the faster (with --pin-core=fastest) and records that core's
  // rate; a parallel point records the sum of both, the capacity it is read against (study.limit).
  std::vector<double> cores_now;
  if (options.calibrates_each_point()) cores_now = calibrate_cores(3, 20);
  int core = options.pin_core == kFastestCore ? kAnyCore : options.pin_core;  // where a one-thread point runs
  if (options.pin_core == kFastestCore && threads == 1)
    core = static_cast<int>(std::max_element(cores_now.begin(), cores_now.end()) - cores_now.begin());
  omp_set_num_threads(threads);
  // One-thread points on a named core; parallel ones on all cores. Every thread of the team is unpinned:
  // a pool thread started while the main thread was pinned inherited its single core, and two threads on
  // one core would time the scheduler's slices (many times slower, seen in development runs).
  if (threads == 1) {
    pin_to(core);
  } else {
#pragma omp parallel num_threads(threads)
    pin_to(-1);
  }
  std::unique_ptr<Simulation<float>> sim;
  try {
    sim = make_point_rung(entry, w, options);
  } catch (const BadInput& e) {
    bench.SkipWithError((std::string("skipped: ") + e.what()).c_str());
    return;
  }
  // Validated again on every invocation (Google Benchmark calls this once per repetition), at this thread
  // count: cheap next to the timing, and it is also what first touches a fresh rung's memory outside the
  // timed loop. Every point already passed before the first timing (validate_every_point).
  const SameStateErrors errors = gated_state_errors(entry.info->gate, *sim, w.start, w.params);
  if (!errors.pass()) stop_on_validation_failure(entry, h, w.start.n, errors);

  PhaseTimes phases;
  const Counters before = sim->counters();
  for (auto _ : bench) {
    bench.PauseTiming();
    sim->load(w.start);
    bench.ResumeTiming();
    for (int s = 0; s < window; ++s) {
      if (auto failure = timed_step(*sim, false, w.params.dt, phases)) {
        bench.SkipWithError(("state check failed: " + failure->describe()).c_str());
        return;
      }
    }
  }
  // The rung's own candidates (each pair its traversal tests, counted for both particles) on the window's
  // first state, outside the timing; rungs that do not count them report none.
  sim->load(w.start);
  if (const Counters first = sim->counters(); first.count("candidate_pairs") > 0 && first.at("candidate_pairs") > 0)
    bench.counters["candidates_per_particle"] = 2 * first.at("candidate_pairs") / static_cast<double>(w.start.n);
  const double steps = static_cast<double>(bench.iterations()) * window;
  const double particle_steps = steps * static_cast<double>(w.start.n);
  bench.counters["n"] = static_cast<double>(w.start.n);
  if (!cores_now.empty()) {
    if (threads == 1 && core >= 0) {
      bench.counters["core"] = core;
      bench.counters["core_rate"] = cores_now[static_cast<std::size_t>(core)];
    }
    double capacity = 0;
    for (double r : cores_now) capacity += r;
    bench.counters["capacity_rate"] = capacity;
  }
  bench.counters["neighbours_per_particle"] = w.neighbours_per_particle;
  if (w.params.model == Model::starter) bench.counters["grid_candidates_per_particle"] = w.grid_candidates_per_particle;
  if (const auto walls = sim->counters(); walls.count("wall_particles") > 0)
    bench.counters["wall_particles"] = walls.at("wall_particles");
  bench.counters["threads"] = threads;
  bench.counters["h"] = h;
  bench.counters["dt"] = w.params.dt;
  bench.counters["steps_per_iteration"] = window;
  bench.counters["particle_steps_per_s"] = benchmark::Counter(particle_steps, benchmark::Counter::kIsRate);
  // The rung's own counters (Simulation::counters). Neighbour-list rungs: entries per particle (a full list counts
  // each pair twice), rebuilds per step (each iteration's load() is one more build, not counted), and bytes per
  // particle. Every running total (<what>_total: Evict's re-grids and eviction-list lengths, force passes) as its
  // growth per timed step, <what>_per_step.
  const Counters after = sim->counters();
  const auto count = [](const Counters& c, const char* name) {
    const auto it = c.find(name);
    return it == c.end() ? 0.0 : it->second;
  };
  const double passes = count(after, "force_passes_total") - count(before, "force_passes_total");
  const auto per_particle = [&](const char* name) { return count(after, name) / static_cast<double>(w.start.n); };
  if (after.count("rebuilds_total") > 0 && passes > 0) {
    // Builds not made by the rung's own skin rule: each iteration's load() and the candidate count's above.
    const double loads = static_cast<double>(bench.iterations()) + 1;
    bench.counters["listed_per_particle"] = per_particle("listed");
    if (count(after, "slots") > 0) bench.counters["slots_per_particle"] = per_particle("slots");
    if (count(after, "slots") > 0 && after.count("wide_slots") > 0)
      bench.counters["wide_slot_fraction"] = count(after, "wide_slots") / count(after, "slots");
    bench.counters["rebuilds_per_step"] =
        (count(after, "rebuilds_total") - count(before, "rebuilds_total") - loads) / passes;
    bench.counters["bytes_per_particle"] = per_particle("bytes");
    bench.counters["list_bytes_per_particle"] = per_particle("list_bytes");
  }
  constexpr std::string_view kTotal = "_total";
  for (const auto& [name, value] : after) {
    if (name == "rebuilds_total" || name.size() <= kTotal.size() ||
        name.compare(name.size() - kTotal.size(), kTotal.size(), kTotal) != 0)
      continue;
    bench.counters[name.substr(0, name.size() - kTotal.size()) + "_per_step"] =
        (value - count(before, name.c_str())) / steps;
  }
  if (errors.baseline_acceleration >= 0) bench.counters["naive_f64_acceleration_error"] = errors.baseline_acceleration;
  bench.counters["density_error"] = errors.density;
  bench.counters["acceleration_error"] = errors.acceleration;
  for (std::size_t p = 0; p < static_cast<std::size_t>(Phase::count); ++p)
    bench.counters[std::string("s_per_step_") + kPhaseNames[p]] = phases.seconds[p] / steps;
}

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream in(text);
  for (std::string part; std::getline(in, part, ',');)
    if (!part.empty()) parts.push_back(part);
  return parts;
}

Options parse_options(int& argc, char** argv) {
  Options o;
  int kept = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&](const char* name) { return arg.substr(std::strlen(name)); };
    const std::size_t equals = arg.find('=');
    try {
      if (equals != std::string::npos && set_rung_option(o.rung, arg.substr(0, equals), arg.substr(equals + 1))) {
        // a rung option, parsed and checked as the simulators do
        if (arg.rfind("--spacing-ratio=", 0) == 0) o.spacing_ratio_given = true;
      } else if (arg.rfind("--sizes=", 0) == 0) {
        o.sizes.clear();
        for (const std::string& s : split(value("--sizes=")))
          o.sizes.push_back(static_cast<float>(parse_real("--sizes", s)));
      } else if (arg.rfind("--rungs=", 0) == 0) {
        o.rungs = split(value("--rungs="));
        for (const std::string& r : o.rungs) find_rung(r);
      } else if (arg.rfind("--window=", 0) == 0) {
        o.window = static_cast<int>(parse_integer("--window", value("--window=")));
      } else if (arg.rfind("--max-step-seconds=", 0) == 0) {
        o.max_step_seconds = parse_real("--max-step-seconds", value("--max-step-seconds="));
      } else if (arg.rfind("--scene=", 0) == 0) {
        const auto scene = find_scene(value("--scene="));
        if (!scene) {
          std::fprintf(stderr, "sph_bench: error: --scene got '%s'; see sph-naive --help for the scenes\n",
                       value("--scene=").c_str());
          std::exit(2);
        }
        o.scene = *scene;
      } else if (arg.rfind("--warm-seconds=", 0) == 0) {
        o.warm_seconds = parse_real("--warm-seconds", value("--warm-seconds="));
      } else if (arg == "--calibrate") {
        o.calibrate = true;
      } else if (arg.rfind("--pin-core=", 0) == 0) {
        const std::string v = value("--pin-core=");
        o.pin_core = v == "fastest" ? kFastestCore : static_cast<int>(parse_integer("--pin-core", v));
        if (o.pin_core < kFastestCore || o.pin_core >= omp_get_num_procs()) {
          std::fprintf(stderr, "sph_bench: error: --pin-core must be fastest or a core in [0, %d)\n",
                       omp_get_num_procs());
          std::exit(2);
        }
      } else if (arg.rfind("--physics=", 0) == 0) {
        const std::string v = value("--physics=");
        if (v != "starter" && v != "wcsph") {
          std::fprintf(stderr, "sph_bench: error: --physics got '%s'; accepted: starter, wcsph\n", v.c_str());
          std::exit(2);
        }
        o.physics = v == "wcsph" ? Model::wcsph : Model::starter;
      } else if (arg.rfind("--warm-rung=", 0) == 0) {
        o.warm_rung = value("--warm-rung=");
        o.warm_rung_given = true;
        find_rung(o.warm_rung);  // throws, naming the known rungs
      } else if (arg.rfind("--fault=", 0) == 0) {
        o.fault_rung = value("--fault=");
        find_rung(o.fault_rung);
      } else if (arg == "--progress") {
        o.progress = true;
      } else if (arg.rfind("--max-threads=", 0) == 0) {
        o.max_threads = static_cast<int>(parse_integer("--max-threads", value("--max-threads=")));
      } else {
        argv[kept++] = argv[i];
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "sph_bench: error: %s\n", e.what());
      std::exit(2);
    }
  }
  argc = kept;
  if (o.warm_rung_given && gate_model(find_rung(o.warm_rung).gate) != o.physics) {
    std::fprintf(stderr, "sph_bench: error: --warm-rung=%s is a rung of the other physics model than --physics=%s\n",
                 o.warm_rung.c_str(), model_name(o.physics));
    std::exit(2);
  }
  if (o.window < 1) {
    std::fprintf(stderr, "sph_bench: error: --window must be >= 1\n");
    std::exit(2);
  }
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  machine_processors();  // counted now, before any thread is pinned
  const Options options = parse_options(argc, argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;

  const int processors = machine_processors();
  const int max_threads = options.max_threads > 0 ? options.max_threads : processors;
  std::vector<const RungEntry*> selected;
  for (const RungEntry& entry : all_rungs()) {  // entries of the static table: their addresses stay valid
    if (gate_model(entry.info->gate) != options.physics) continue;  // --physics: one model's rungs
    if (options.rungs.empty() ||
        std::find(options.rungs.begin(), options.rungs.end(), entry.info->ident) != options.rungs.end())
      selected.push_back(&entry);
  }
  std::vector<double> rates_before;
  if (options.calibrates_each_point()) {
    rates_before = calibrate_cores();
    std::fprintf(stderr, "sph_bench: one-thread rate per core (NoState, h = 0.01, particle-steps/s): %s\n",
                 format_rates(rates_before).c_str());
    benchmark::AddCustomContext("core_rates_before", format_rates(rates_before));
  }
  benchmark::AddCustomContext("one_thread_core", options.pin_core == kFastestCore ? "fastest"
                                                 : options.pin_core < 0           ? "any"
                                                                                  : std::to_string(options.pin_core));
  plan_affordability(options, selected);
  validate_every_point(options, selected, max_threads);
  for (const RungEntry* selected_entry : selected) {
    const RungEntry& entry = *selected_entry;
    const RungInfo& info = *entry.info;
    const int top = info.kind == RungKind::serial ? 1 : max_threads;
    for (float h : options.sizes) {
      for (int threads = 1; threads <= top; ++threads) {
        std::ostringstream name;
        name << info.ident << "/h:" << h << "/threads:" << threads;
        benchmark::RegisterBenchmark(
            name.str().c_str(),
            [&entry, h, threads, &options](benchmark::State& s) { run_window(s, entry, h, threads, options); })
            ->UseRealTime()
            ->Unit(benchmark::kMillisecond);
        ++benchmark_point_count();
      }
    }
  }

  add_provenance_context(processors);
  benchmark::AddCustomContext("simd_target", simd_target_name());
  benchmark::AddCustomContext("skin", std::to_string(options.rung.skin));
  benchmark::AddCustomContext("box_scale", std::to_string(options.rung.box_scale));
  benchmark::AddCustomContext("leaf_size", std::to_string(options.rung.leaf_size));
  benchmark::AddCustomContext("evict_every", std::to_string(options.rung.evict_every));
  benchmark::AddCustomContext("evict_margin", std::to_string(options.rung.evict_margin));
  benchmark::AddCustomContext("spacing_ratio", std::to_string(options.rung.spacing_ratio));
  const std::string warm_rung =
      options.physics == Model::wcsph && !options.warm_rung_given ? "wcsphpar" : options.warm_rung;
  benchmark::AddCustomContext("physics", model_name(options.physics));
  benchmark::AddCustomContext(
      "workload",
      std::string(scene_name(options.scene)) +
          (options.physics == Model::wcsph ? ", wcsph, dt = 0.2 h / c0" : ", dt = 1e-4 * min(1, h / 1e-2)") +
          ", warmed " + std::to_string(options.warm_seconds).substr(0, 5) + " s by " + warm_rung + ", window of " +
          std::to_string(options.window) + " steps, no output");
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (options.calibrate) {
    // Again after the timings: the JSON is written, so the second reading goes to stderr and to
    // SPH_CALIBRATION_OUT (the sweep's sidecar file), for summarise.py to average with the first.
    const std::vector<double> rates_after = calibrate_cores();
    std::fprintf(stderr, "sph_bench: one-thread rate per core after the timings: %s\n",
                 format_rates(rates_after).c_str());
    if (const char* path = std::getenv("SPH_CALIBRATION_OUT")) {
      if (std::FILE* f = std::fopen(path, "w")) {
        std::fprintf(f, "{\"core_rates_before\": [%s], \"core_rates_after\": [%s]}\n",
                     format_rates(rates_before).c_str(), format_rates(rates_after).c_str());
        std::fclose(f);
      }
    }
  }
  return 0;
}
