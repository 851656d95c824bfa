// The list family's rung driver (variants/lists/): what SoA, Gather, SIMD, SimdPar, IdOrder and Rows share. A rung is
// ListRung<Traversal, Exec, Order>: how its lists are stored and walked (variants/lists/half_lists.hpp, full_lists.hpp,
// sell.hpp), the execution policy its passes run under (Serial, variants/lists/serial.hpp; Threads,
// variants/simdpar.hpp) and the order of its boxes (variants/lists/boxes.hpp). Each rung's file states its delta.
//
// Rebuild (when the skin rule fires, variants/lists/skin.hpp): the particles are sorted by box (the policy's counting
// sort, variants/lists/counting_sort.hpp), so that a particle's neighbours sit near it in memory; then the Traversal
// builds its lists by scanning the 3 x 3 boxes around each particle (variants/lists/candidates.hpp). Both passes
// are deterministic functions of the previous order, so the lists, and with them every sum, are the same at any
// thread count.
//
// Step: density, force, then one pass that integrates (the shared leapfrog and walls), measures the displacement
// since the build, and runs the state check's fast filter: all three passes are the Traversal's (the SELL one's in
// Highway). A particle the filter flags is checked exactly by common/check.hpp's check_particle, so the outcome is
// that of the shared check. The check phase therefore costs nothing of its own: its time is inside integrate.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "common/integrate.hpp"
#include "common/kernels.hpp"
#include "common/simulation.hpp"
#include "variants/lists/boxes.hpp"
#include "variants/lists/candidates.hpp"
#include "variants/lists/counting_sort.hpp"
#include "variants/lists/particles.hpp"
#include "variants/lists/simd_kernels.hpp"
#include "variants/lists/skin.hpp"

namespace sph {

template <class Traversal, class Exec, BoxOrder Order = BoxOrder::z_order>
class ListRung final : public Simulation<float> {
 public:
  explicit ListRung(const RungConfig& config)
      : params_(config.params), skin_(config.params), boxes_(static_cast<float>(skin_.box_side), Order) {}

  void load(const ParticleState<float>& state) override {
    mass_ = state.mass;
    SoaParticles& p = current_;
    p.resize(state.n, params_.rho0);
    for (std::size_t i = 0; i < state.n; ++i) load_particle(p, i, state, i);
    checked_ = false;
    untimed([&](PhaseStopwatch& watch) { rebuild(watch); });
  }

  // The particles in memory order with their build positions, and the displacement the skin rule has seen: resuming
  // rebuilds the lists from the build positions, which gives back the lists the uninterrupted run has.
  void save(SnapshotWriter& out) const override {
    out.put(mass_);
    save_particles(out, current_);
    out.put(largest_displacement2_);
  }
  void resume(SnapshotReader& in) override {
    in.get(mass_);
    resume_particles(in, current_, params_.rho0);
    checked_ = false;
    rebuild_as_last_built(current_, [&] { untimed([&](PhaseStopwatch& watch) { rebuild(watch); }); });
    in.get(largest_displacement2_);
  }

  void compute_forces(PhaseTimes& times) override {
    PhaseStopwatch watch(times);
    ++stats_.force_passes;
    checked_ = false;
    share_.prepare(current_.padded(), Exec::team());
    share_.rebalance();  // before a rebuild, whose passes follow the same ranges
    if (skin_.needs_rebuild(largest_displacement2_)) rebuild(watch, ForceOutputs::recomputed);
    const KernelConstants<float> K(mass_, params_);
    traversal_.template forces<Exec>(current_, K, share_, watch);
  }

  void integrate(bool first, double dt, PhaseTimes& times) override {
    PhaseStopwatch watch(times);
    SoaParticles& p = current_;
    const CheckLimits limits = params_.check_limits();
    const FilterLimits filter = FilterLimits::from(limits);
    const std::size_t n = p.n;
    double largest = largest_displacement2_;
    // The exact check's failure with the smallest original index, as a rung that checks in original order
    // reports it (and the same at any thread or rank count: the MPI rung's slabs hold another order).
    std::size_t first_bad = std::numeric_limits<std::size_t>::max();
    std::optional<CheckFailure> failure;
    share_.prepare(p.padded(), Exec::team());
    traversal_.begin_integrate(p);
    with_walls(params_.physics().walls, [&](auto walls) {
      Exec::region(share_.threads(), [&] {
        double thread_largest = 0;  // combined into largest below: a maximum, exact in any order
        Exec::for_my_share(share_, [&](std::size_t lo, std::size_t hi_padded) {
          const std::size_t hi = std::min(hi_padded, n);
          if (lo >= hi) return;
          const IntegrateResult r =
              traversal_.template integrate_range<decltype(walls)::value>(p, lo, hi, first, dt, filter);
          // A NaN position fails the filter, so the exact check below reports it (a NaN displacement is
          // never the largest, but the run stops at that check).
          thread_largest = std::max(thread_largest, static_cast<double>(r.largest_displacement2));
          if (r.flagged)
            for (std::size_t i = lo; i < hi; ++i)
              if (!filter.surely_fine(p.x[i], p.y[i], p.vx[i], p.vy[i], p.vxh[i], p.vyh[i], p.ax[i], p.ay[i], p.rho[i]))
                note_exact_check(i, limits, first_bad, failure);
        });
        Exec::critical([&] { largest = std::max(largest, thread_largest); });
      });
    });
    largest_displacement2_ = largest;
    failure_ = std::move(failure);
    checked_ = true;
    watch.lap(Phase::integrate);
  }

  [[nodiscard]] std::optional<CheckFailure> check() const override {
    if (checked_) return failure_;  // run inside integrate's pass
    return first_failure(current_, params_.check_limits());
  }

  void store(ParticleState<float>& out) const override {
    store_particles(current_, out);
    out.mass = mass_;
  }

  void positions(std::vector<float>& xy) const override { store_positions(current_, xy); }

  [[nodiscard]] std::vector<std::pair<std::uint32_t, std::uint32_t>> interacting_pairs() override {
    if (skin_.needs_rebuild(largest_displacement2_)) untimed([&](PhaseStopwatch& watch) { rebuild(watch); });
    const float h2 = params_.h * params_.h;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
    const SoaParticles& p = current_;
    traversal_.for_each_listed([&](std::size_t s, std::size_t t) {
      if (s >= t && Traversal::kFullLists) return;  // a full list holds each pair twice
      const float dx = p.x[s] - p.x[t], dy = p.y[s] - p.y[t];
      if (dx * dx + dy * dy < h2) out.emplace_back(std::min(p.ids[s], p.ids[t]), std::max(p.ids[s], p.ids[t]));
    });
    return out;
  }

  [[nodiscard]] Counters counters() override {
    ListStats stats = stats_;
    stats.listed = traversal_.listed();
    stats.slots = traversal_.slots();
    if constexpr (requires { traversal_.wide_slots(); }) stats.wide_slots = traversal_.wide_slots();
    std::size_t bytes = 0;
    for (const std::vector<float>* f :
         {&current_.x, &current_.y, &current_.vx, &current_.vy, &current_.vxh, &current_.vyh, &current_.ax,
          &current_.ay, &current_.rho, &current_.x0, &current_.y0})
      bytes += f->capacity() * sizeof(float);
    bytes += current_.ids.capacity() * sizeof(std::uint32_t) + sort_.bytes() + boxes_.bytes();
    stats.list_bytes = traversal_.bytes();
    stats.bytes = bytes + stats.list_bytes;
    return stats.counters();
  }

 private:
  // The rebuild's chunks: about 32 per thread, whole groups, 256 to 4,096 particles (each chunk has its own run
  // buffer; a thread's block of chunks follows the partition).
  [[nodiscard]] std::size_t chunk() const {
    const auto threads = static_cast<std::size_t>(Exec::team());
    const std::size_t target = current_.padded() / (threads * 32);
    return std::clamp<std::size_t>(target / kSimdGroup * kSimdGroup, 16 * kSimdGroup, 256 * kSimdGroup);
  }

  void note_exact_check(std::size_t i, const CheckLimits& limits, std::size_t& first_bad,
                        std::optional<CheckFailure>& failure) const {
    const SoaParticles& p = current_;
    auto exact = check_particle(p.ids[i], p.x[i], p.y[i], p.vx[i], p.vy[i], p.vxh[i], p.vyh[i], p.ax[i], p.ay[i],
                                p.rho[i], limits);
    if (!exact) return;
    Exec::critical([&] {
      if (p.ids[i] < first_bad) first_bad = p.ids[i], failure = std::move(exact);
    });
  }

  // The rebuild: the policy's counting sort by box rank (the fields permuted, the build positions taken), then the
  // Traversal's lists over the sorted particles, on the list build's own partition.
  void rebuild(PhaseStopwatch& watch, ForceOutputs outputs = ForceOutputs::sorted) {
    SoaParticles& p = current_;
    const int threads = Exec::team();
    share_.prepare(p.padded(), threads);
    sort_.sort(p, boxes_, share_, outputs, chunk());
    watch.lap(Phase::bin);
    const float r2_list = static_cast<float>(skin_.list_radius * skin_.list_radius);
    list_share_.prepare(p.padded(), threads);
    list_share_.rebalance();
    const BoxSlots& slots = sort_.slots();
    traversal_.template build<Exec>(ListBuildInput{p, boxes_, slots.box_start, slots.column, slots.row, r2_list},
                                    chunk(), &list_share_);
    largest_displacement2_ = 0;
    ++stats_.rebuilds;
    watch.lap(Phase::lists);
  }

  Params params_;
  SkinRule skin_;
  BoxRanks boxes_;
  float mass_ = 1;
  SoaParticles current_;
  Traversal traversal_;
  typename Exec::Partition share_;       // the step's passes and the sort, measured by the force pass
  typename Exec::Partition list_share_;  // the list build's, measured by its candidate pass
  typename Exec::Sort sort_;             // the rebuild's counting sort and its result (BoxSlots)
  double largest_displacement2_ = 0;
  bool checked_ = false;
  std::optional<CheckFailure> failure_;
  ListStats stats_;
};

}  // namespace sph
