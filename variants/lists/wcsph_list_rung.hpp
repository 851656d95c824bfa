// The second physics model (common/wcsph.hpp) in the list family: what WcsphSimd (one core) and WcsphPar (every
// core) share. WcsphListRung<Exec> is Rows' machinery (variants/rows.cpp: boxes numbered row by row, the counting
// sort, the skin rule, full lists in sliced ELLPACK built by the vector test) around the wcsph model's step; Exec is
// the execution policy (Serial, variants/lists/serial.hpp; Threads, variants/simdpar.hpp).
//
// What differs from the starter's ListRung (variants/lists/list_rung.hpp), and why:
//  - Lists reach the support: R = 2h + skin h (the starter's h (1 + skin) with 2h for h), so --skin keeps its
//    meaning, a rebuild still fires when a particle has moved skin h / 2, and the list test is the same code.
//  - One pass over the fluid's neighbours a step, not two: continuity and momentum both read the state the step
//    starts from, so the density rate, the pressure gradient, the viscosity and the diffusion are summed together
//    (variants/lists/wcsph_kernels.cpp).
//  - Two short passes before it, each timed as its own phase: the equation of state once per particle, p / rho^2
//    and 1 / rho written into the pair kernel's two 16-byte records (phase `density`); the walls' pressure extrapolated
//    from the fluid's records around them (phase `walls`, on a partition of its own resized by measured time).
//  - Walls: the wall particles are fixed, so they are kept apart from the fluid (not sorted, never integrated):
//    the boxes along the walls know their candidate walls from construction; each rebuild lists, for every fluid
//    particle of those boxes, its walls within R, and, transposed, for every wall its fluid slots (its
//    extrapolation's). A wall is about 1% of the particles and is touched by a few per cent of the fluid, so both
//    are scalar loops; a fluid particle's wall terms are added after its fluid sum, in wall order, so the sums are
//    still a function of the lists alone.
//  - The density is state: it is sorted with the particles at a rebuild, and its half-step value (the leapfrog's)
//    follows by original index.
// Every pass writes only its own particles (or its own walls), so the same bits at any thread count.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <utility>
#include <vector>

#include "common/integrate.hpp"
#include "common/simulation.hpp"
#include "common/wcsph.hpp"
#include "variants/lists/boxes.hpp"
#include "variants/lists/candidates.hpp"
#include "variants/lists/counting_sort.hpp"
#include "variants/lists/particles.hpp"
#include "variants/lists/sell.hpp"
#include "variants/lists/skin.hpp"
#include "variants/lists/wcsph_kernels.hpp"

namespace sph {

/// The skin rule of lists that reach the support 2h: the starter's rule with 2h for h and half the skin, so that
/// R = 2h + skin h and the rebuild trigger is skin h / 2, as for the starter's lists.
inline SkinRule wcsph_skin_rule(const Params& params) {
  Params support = params;
  support.h = 2 * params.h;
  support.skin = params.skin / 2;
  return SkinRule(support);
}

/// The fluid pass's float constants.
inline WcsphSimdConstants wcsph_simd_constants(const WcsphConstants& c) {
  const WendlandC2<double> kernel(c.h);
  WcsphSimdConstants K;
  K.support2 = static_cast<float>(kernel.support2);
  K.inv_h = static_cast<float>(1 / c.h);
  K.mass_f = static_cast<float>(c.mass * kernel.f_scale);
  K.viscosity = static_cast<float>(2 * c.alpha * c.c0 * c.h);
  K.eta2 = static_cast<float>(kViscosityEta2 * c.h * c.h);
  K.diffusion = static_cast<float>(2 * c.delta * c.h * c.c0);
  K.hydrostatic = static_cast<float>(c.rho0 * c.g / (c.c0 * c.c0));
  K.gravity = static_cast<float>(c.g);
  return K;
}

template <class Exec>
class WcsphListRung final : public Simulation<float> {
 public:
  explicit WcsphListRung(const RungConfig& config)
      : params_(config.params),
        c_(wcsph_constants(config.params)),
        K_(wcsph_simd_constants(c_)),
        kernel_(c_.h),
        skin_(wcsph_skin_rule(config.params)),
        boxes_(static_cast<float>(skin_.box_side), BoxOrder::rows) {
    const std::vector<double> walls = wcsph_wall_positions(params_);
    for (std::size_t w = 0; w < walls.size() / 2; ++w)
      wall_x_.push_back(static_cast<float>(walls[2 * w])), wall_y_.push_back(static_cast<float>(walls[2 * w + 1]));
    wall_pressure_term_.assign(wall_x_.size(), 0.0f);
    bin_walls();
  }

  void load(const ParticleState<float>& state) override {
    SoaParticles& p = current_;
    p.resize(state.n, static_cast<float>(c_.rho0));
    for (std::size_t i = 0; i < state.n; ++i) load_particle(p, i, state, i);
    rho_half_.assign(p.rho.begin(), p.rho.end());
    drho_.assign(p.padded(), 0.0f);
    pressure_term_.assign(p.padded(), 0.0f);
    checked_ = false;
    untimed([&](PhaseStopwatch& watch) { rebuild(watch); });
    reserve_list_headroom();
  }

  // The particles in memory order with their build positions, the half-step densities and the density rates, and
  // the displacement the skin rule has seen: resuming rebuilds the lists from the build positions (ListRung's way).
  void save(SnapshotWriter& out) const override {
    const SoaParticles& p = current_;
    save_particles(out, p);
    out.put_span(rho_half_.data(), p.n);
    out.put_span(drho_.data(), p.n);
    out.put(largest_displacement2_);
  }
  void resume(SnapshotReader& in) override {
    SoaParticles& p = current_;
    resume_particles(in, p, static_cast<float>(c_.rho0));
    std::vector<float> values;
    rho_half_.assign(p.rho.begin(), p.rho.end());
    get_sized(in, values, p.n, "the half-step densities");
    std::copy(values.begin(), values.end(), rho_half_.begin());
    drho_.assign(p.padded(), 0.0f);
    get_sized(in, values, p.n, "the density rates");
    std::copy(values.begin(), values.end(), drho_.begin());
    pressure_term_.assign(p.padded(), 0.0f);
    checked_ = false;
    rebuild_as_last_built(p, [&] { untimed([&](PhaseStopwatch& watch) { rebuild(watch); }); });
    in.get(largest_displacement2_);
    reserve_list_headroom();
  }

  void compute_forces(PhaseTimes& times) override {
    PhaseStopwatch watch(times);
    ++stats_.force_passes;
    checked_ = false;
    SoaParticles& p = current_;
    share_.prepare(p.padded(), Exec::team());
    share_.rebalance();
    // The walls' own partition, resized by each thread's measured time like the fluid's: the walls next to the fluid
    // have long lists and the rest none, so equal counts would not be equal work.
    wall_share_.prepare((wall_x_.size() + kSimdGroup - 1) / kSimdGroup * kSimdGroup, Exec::team());
    wall_share_.rebalance();
    if (skin_.needs_rebuild(largest_displacement2_)) rebuild(watch);
    kinematic_.resize(kWcsphRecordFloats * p.padded());
    state_.resize(kWcsphRecordFloats * p.padded());
    const WcsphFluidStreams streams{
        p.x.data(),        p.y.data(),    p.vx.data(), p.vy.data(), p.rho.data(), pressure_term_.data(),
        kinematic_.data(), state_.data(), p.ax.data(), p.ay.data(), drho_.data()};
    Exec::region(share_.threads(), [&] {
      Exec::for_my_share(share_, [&](std::size_t lo, std::size_t hi) { equation_of_state(lo, hi); });
      Exec::barrier();  // the walls read the fluid's pressures across ranges
      Exec::master([&] { watch.lap(Phase::density); });
      Exec::for_my_share(wall_share_,
                         [&](std::size_t lo, std::size_t hi) { extrapolate_walls(lo, std::min(hi, wall_x_.size())); });
      Exec::barrier();  // the fluid pass reads every wall's pressure
      Exec::master([&] { watch.lap(Phase::walls); });
      Exec::for_my_share(share_, [&](std::size_t lo, std::size_t hi) {
        simd_wcsph_fluid(lists_, streams, lo / kSimdGroup, hi / kSimdGroup, K_);
        add_wall_terms(lo, hi);
      });
    });
    watch.lap(Phase::force);
  }

  void integrate(bool first, double dt, PhaseTimes& times) override {
    PhaseStopwatch watch(times);
    SoaParticles& p = current_;
    const std::size_t n = p.n;
    const CheckLimits limits = params_.check_limits();
    const FilterLimits filter = FilterLimits::from(limits);
    const bool walls = params_.physics().walls;
    double largest = largest_displacement2_, speed2 = 0, acceleration2 = 0;
    bool flagged = false;
    share_.prepare(p.padded(), Exec::team());
    const SoaStreams streams{p.x.data(),  p.y.data(),  p.vx.data(),  p.vy.data(), p.vxh.data(), p.vyh.data(),
                             p.ax.data(), p.ay.data(), p.rho.data(), p.x0.data(), p.y0.data()};
    Exec::region(share_.threads(), [&] {
      double my_speed2 = 0, my_acceleration2 = 0;
      IntegrateResult mine;
      Exec::for_my_share(share_, [&](std::size_t lo, std::size_t hi_padded) {
        const std::size_t hi = std::min(hi_padded, n);
        if (lo >= hi) return;
        // The kinematics, the walls, the displacement and the check's filter in the list family's pass
        // (simd_kernels.hpp), then the density's leapfrog with the step limit's maxima (wcsph_kernels.hpp), whose
        // non-finite densities are flagged for the exact check too.
        mine = simd_integrate(streams, lo, hi, first, dt, walls, filter);
        const WcsphStepMaxima m = simd_wcsph_density_step(rho_half_.data(), p.rho.data(), drho_.data(), p.vx.data(),
                                                          p.vy.data(), p.ax.data(), p.ay.data(), lo, hi, dt, first);
        mine.flagged = mine.flagged || m.flagged;
        my_speed2 = m.speed2, my_acceleration2 = m.acceleration2;
      });
      Exec::critical([&] {  // maxima and an or: exact in any order
        largest = std::max(largest, static_cast<double>(mine.largest_displacement2));
        flagged = flagged || mine.flagged;
        speed2 = std::max(speed2, my_speed2);
        acceleration2 = std::max(acceleration2, my_acceleration2);
      });
    });
    largest_displacement2_ = largest;
    // A particle the filter flags is checked exactly (the shared check's outcome, the smallest original index).
    failure_ = flagged ? first_failure(p, limits, &filter) : std::nullopt;
    checked_ = true;
    const double limit = wcsph_step_limit(c_, speed2, acceleration2);
    dt_limit_min_ = std::min(dt_limit_min_, limit);
    if (dt > limit) ++steps_over_limit_;
    watch.lap(Phase::integrate);
  }

  [[nodiscard]] std::optional<CheckFailure> check() const override {
    if (checked_) return failure_;
    return first_failure(current_, params_.check_limits());
  }

  void store(ParticleState<float>& out) const override {
    const SoaParticles& p = current_;
    store_particles(p, out);
    out.mass = static_cast<float>(c_.mass);
    out.drho.resize(p.n);
    for (std::size_t s = 0; s < p.n; ++s) out.drho[p.ids[s]] = drho_[s];
  }

  void positions(std::vector<float>& xy) const override { store_positions(current_, xy); }

  /// The fluid pairs within the support 2h that the lists hold (the neighbour-set tests compare them with
  /// wcsph_pairs' brute force).
  [[nodiscard]] std::vector<std::pair<std::uint32_t, std::uint32_t>> interacting_pairs() override {
    if (skin_.needs_rebuild(largest_displacement2_)) untimed([&](PhaseStopwatch& watch) { rebuild(watch); });
    const SoaParticles& p = current_;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
    for (std::size_t g = 0; g < lists_.groups(); ++g)
      for (std::size_t l = 0; l < kSimdGroup; ++l) {
        const std::size_t s = g * kSimdGroup + l;
        for (std::int32_t k = 0; k < lists_.length[s]; ++k) {
          const std::size_t t = lists_.neighbour(g, l, static_cast<std::size_t>(k));
          if (t <= s) continue;  // a full list holds each pair twice
          const float dx = p.x[s] - p.x[t], dy = p.y[s] - p.y[t];
          if (dx * dx + dy * dy < K_.support2)
            out.emplace_back(std::min(p.ids[s], p.ids[t]), std::max(p.ids[s], p.ids[t]));
        }
      }
    std::sort(out.begin(), out.end());
    return out;
  }

  [[nodiscard]] Counters counters() override {
    ListStats stats = stats_;
    stats.listed = listed_;
    stats.slots = lists_.slots();
    stats.wide_slots = lists_.wide.size();
    std::size_t bytes = 0;
    const SoaParticles& p = current_;
    for (const std::vector<float>* f : std::initializer_list<const std::vector<float>*>{
             &p.x, &p.y, &p.vx, &p.vy, &p.vxh, &p.vyh, &p.ax, &p.ay, &p.rho, &p.x0, &p.y0, &rho_half_, &drho_,
             &pressure_term_, &kinematic_, &state_, &wall_x_, &wall_y_, &wall_pressure_term_})
      bytes += f->capacity() * sizeof(float);
    bytes += p.ids.capacity() * sizeof(std::uint32_t) + sort_.bytes() + boxes_.bytes();
    stats.list_bytes =
        lists_.bytes() + runs_.bytes() +
        (wall_fluid_.capacity() + wall_start_.capacity() + near_wall_.capacity() * 3 + fluid_walls_.capacity()) *
            sizeof(std::uint32_t);
    stats.bytes = bytes + stats.list_bytes;
    Counters c = stats.counters();
    c["wall_particles"] = static_cast<double>(wall_x_.size());
    c["wall_listed"] = static_cast<double>(wall_fluid_.size());
    c["sound_speed"] = c_.c0;
    c["dt_limit_min"] = dt_limit_min_;
    c["steps_over_dt_limit_total"] = static_cast<double>(steps_over_limit_);
    return c;
  }

 private:
  /// A fluid particle with wall particles within R: its slot and its run in fluid_walls_.
  struct NearWall {
    std::uint32_t slot, begin, end;
  };

  // Tait once per particle (padding included: inert, zero pressure; tait_pressure_float says why it is expanded),
  // and the pair kernel's records (variants/lists/wcsph_kernels.cpp).
  void equation_of_state(std::size_t lo, std::size_t hi) {
    const SoaParticles& p = current_;
    simd_wcsph_state(p.x.data(), p.y.data(), p.vx.data(), p.vy.data(), p.rho.data(), lo, hi,
                     static_cast<float>(c_.rho0), static_cast<float>(c_.B), pressure_term_.data(), kinematic_.data(),
                     state_.data());
  }

  // Adami et al.'s extrapolation for walls [lo, hi) (common/wcsph.cpp has the formula and why it is clipped), from the
  // fluid's records: a neighbour's position and its density and p / rho^2 in two 16-byte records, not four streams.
  void extrapolate_walls(std::size_t lo, std::size_t hi) {
    const auto g = static_cast<float>(c_.g);
    for (std::size_t w = lo; w < hi; ++w) {
      float sum_w = 0, sum_pw = 0, sum_head = 0;
      for (std::uint32_t e = wall_start_[w]; e < wall_start_[w + 1]; ++e) {
        const float* at = &kinematic_[kWcsphRecordFloats * wall_fluid_[e]];
        const float* record = &state_[kWcsphRecordFloats * wall_fluid_[e]];
        const float dx = wall_x_[w] - at[0], dy = wall_y_[w] - at[1];
        const float r2 = dx * dx + dy * dy;
        if (r2 >= kernel_.support2) continue;
        const float wk = kernel_.w(std::sqrt(r2));
        const float rho = record[0], pk = record[1] * rho * rho;
        sum_w += wk, sum_pw += pk * wk, sum_head += rho * (-dy) * wk;
      }
      float pw = 0;
      if (sum_w > 0) pw = std::max(0.0f, (sum_pw + g * sum_head) / sum_w);
      // The density of that pressure; most walls have no fluid near them (p = 0, rho = rho0), and the power costs
      // more than the rest of a wall's work.
      const auto rho = pw > 0 ? static_cast<float>(tait_density(pw, c_)) : static_cast<float>(c_.rho0);
      wall_pressure_term_[w] = pw / (rho * rho);  // all the fluid pass reads of a wall
    }
  }

  // The wall terms of the fluid particles [lo, hi) that have walls within R, after their fluid sums: pressure only
  // (free-slip walls: no viscosity, no diffusion; common/wcsph.hpp).
  void add_wall_terms(std::size_t lo, std::size_t hi) {
    SoaParticles& p = current_;
    auto first = std::lower_bound(near_wall_.begin(), near_wall_.end(), lo,
                                  [](const NearWall& e, std::size_t s) { return e.slot < s; });
    for (auto it = first; it != near_wall_.end() && it->slot < hi; ++it) {
      const std::uint32_t i = it->slot;
      const float xi = p.x[i], yi = p.y[i], vxi = p.vx[i], vyi = p.vy[i], pi = pressure_term_[i];
      float ax = 0, ay = 0, drho = 0;
      for (std::uint32_t e = it->begin; e < it->end; ++e) {
        const std::uint32_t w = fluid_walls_[e];
        const float dx = xi - wall_x_[w], dy = yi - wall_y_[w];
        const float r2 = dx * dx + dy * dy;
        if (r2 >= kernel_.support2) continue;
        const float mf = static_cast<float>(c_.mass) * kernel_.f(std::sqrt(r2));
        const float coefficient = mf * (pi + wall_pressure_term_[w]);
        ax += coefficient * dx, ay += coefficient * dy;
        drho -= mf * (vxi * dx + vyi * dy);
      }
      p.ax[i] += ax, p.ay[i] += ay, drho_[i] += drho;
    }
  }

  // The list family's chunks of the rebuild (ListRung's rule: about 32 per thread, whole groups).
  [[nodiscard]] std::size_t chunk() const {
    const auto threads = static_cast<std::size_t>(Exec::team());
    const std::size_t target = current_.padded() / (threads * 32);
    return std::clamp<std::size_t>(target / kSimdGroup * kSimdGroup, 16 * kSimdGroup, 256 * kSimdGroup);
  }

  // Headroom for the lists, touched now: a later rebuild whose lists are a little longer would otherwise reallocate,
  // copy and fault in tens of MB inside a timed step (a development run at 270,400: the first rebuild after a load
  // took 45 ms in the layout instead of 3). Growing and shrinking back keeps the lists as they are.
  void reserve_list_headroom() {
    const std::size_t narrow = lists_.narrow.size(), wide = lists_.wide.size();
    lists_.narrow.resize(narrow * 5 / 4 + 1024), lists_.narrow.resize(narrow);
    lists_.wide.resize(wide * 5 / 4 + 1024), lists_.wide.resize(wide);
  }

  // Sort by box (the density and its half-step value with the rest), the fluid's lists, then the walls'.
  void rebuild(PhaseStopwatch& watch) {
    SoaParticles& p = current_;
    const std::size_t n = p.n;
    const int threads = Exec::team();
    by_id_.resize(n);
    for (std::size_t s = 0; s < n; ++s) by_id_[p.ids[s]] = rho_half_[s];
    share_.prepare(p.padded(), threads);
    sort_.sort(p, boxes_, share_, ForceOutputs::sorted, chunk());
    for (std::size_t s = 0; s < n; ++s) rho_half_[s] = by_id_[p.ids[s]];
    watch.lap(Phase::bin);
    const auto r2_list = static_cast<float>(skin_.list_radius * skin_.list_radius);
    list_share_.prepare(p.padded(), threads);
    list_share_.rebalance();
    const BoxSlots& slots = sort_.slots();
    const ListBuildInput in{p, boxes_, slots.box_start, slots.column, slots.row, r2_list};
    runs_.collect_full_vectorised<Exec>(in, chunk(), &list_share_);
    listed_ = lay_out_sell<Exec>(runs_, n, p.padded(), chunk(), lists_, kNarrowReach, &list_share_);
    list_walls(in);
    largest_displacement2_ = 0;
    ++stats_.rebuilds;
    watch.lap(Phase::lists);
  }

  // Each wall particle's box neighbourhood, once: the walls are fixed. A wall is listed as a candidate of the 3 x 3
  // boxes around the box its position clamps to (the clamp is monotone and a box is at least R wide, so no fluid
  // particle within R of it lies elsewhere); only the boxes along the walls get any.
  void bin_walls() {
    const std::size_t boxes = boxes_.boxes();
    std::vector<std::vector<std::uint32_t>> of_box(boxes);
    const int top = boxes_.columns() - 1;
    for (std::size_t w = 0; w < wall_x_.size(); ++w) {
      const int c = boxes_.column_of(wall_x_[w]), r = boxes_.column_of(wall_y_[w]);
      for (int rr = std::max(0, r - 1); rr <= std::min(top, r + 1); ++rr)
        for (int cc = std::max(0, c - 1); cc <= std::min(top, c + 1); ++cc)
          of_box[boxes_.rank(cc, rr)].push_back(static_cast<std::uint32_t>(w));
    }
    box_wall_start_.assign(boxes + 1, 0);
    for (std::size_t b = 0; b < boxes; ++b) {
      box_wall_start_[b + 1] = box_wall_start_[b] + static_cast<std::uint32_t>(of_box[b].size());
      box_walls_.insert(box_walls_.end(), of_box[b].begin(), of_box[b].end());
    }
  }

  // At a rebuild: each fluid particle's walls within R, from its box's candidates (boxes in rank order, so the
  // particles near a wall come out in slot order, each one's walls in wall order); then the transpose, each wall's
  // fluid slots (in slot order), for the extrapolation. Only the particles of the boxes along the walls are visited.
  void list_walls(const ListBuildInput& in) {
    const SoaParticles& p = current_;
    near_wall_.clear();
    fluid_walls_.clear();
    for (std::size_t b = 0; b + 1 < box_wall_start_.size(); ++b) {
      const std::uint32_t first = box_wall_start_[b], last = box_wall_start_[b + 1];
      if (first == last) continue;
      for (std::uint32_t t = in.box_start[b]; t < in.end_of(static_cast<std::uint32_t>(b)); ++t) {
        const auto begin = static_cast<std::uint32_t>(fluid_walls_.size());
        for (std::uint32_t e = first; e < last; ++e) {
          const std::uint32_t w = box_walls_[e];
          const float dx = p.x[t] - wall_x_[w], dy = p.y[t] - wall_y_[w];
          if (dx * dx + dy * dy < in.r2_list) fluid_walls_.push_back(w);
        }
        const auto end = static_cast<std::uint32_t>(fluid_walls_.size());
        if (end > begin) near_wall_.push_back({t, begin, end});
      }
    }
    const std::size_t walls = wall_x_.size();
    wall_start_.assign(walls + 1, 0);
    for (std::uint32_t w : fluid_walls_) ++wall_start_[w + 1];
    for (std::size_t w = 1; w <= walls; ++w) wall_start_[w] += wall_start_[w - 1];
    std::vector<std::uint32_t>& fill = wall_fill_;
    fill.assign(wall_start_.begin(), wall_start_.end() - 1);
    wall_fluid_.resize(fluid_walls_.size());
    for (const NearWall& near : near_wall_)
      for (std::uint32_t e = near.begin; e < near.end; ++e) wall_fluid_[fill[fluid_walls_[e]]++] = near.slot;
  }

  Params params_;
  WcsphConstants c_;
  WcsphSimdConstants K_;
  WendlandC2<float> kernel_;
  SkinRule skin_;
  BoxRanks boxes_;
  SoaParticles current_;
  std::vector<float> rho_half_, drho_, pressure_term_;  // per slot (padded)
  std::vector<float> kinematic_, state_;                // the pair kernel's records (wcsph_kernels.hpp), per slot
  std::vector<float> by_id_;                            // the rebuild's scratch: rho_half by original index
  ChunkedRuns runs_;
  SellLists lists_;
  std::size_t listed_ = 0;
  // The walls: fixed positions, and each step's p / rho^2 of the extrapolated pressure.
  std::vector<float> wall_x_, wall_y_, wall_pressure_term_;
  std::vector<std::uint32_t> wall_start_, wall_fluid_;     // per wall: its fluid slots (CSR)
  std::vector<NearWall> near_wall_;                        // fluid particles with walls, in slot order
  std::vector<std::uint32_t> fluid_walls_;                 // their walls, run by run
  std::vector<std::uint32_t> wall_fill_;                   // the transpose's fill cursors, per wall
  std::vector<std::uint32_t> box_wall_start_, box_walls_;  // per box: the walls that may lie within R (CSR)
  typename Exec::Partition share_, list_share_, wall_share_;
  typename Exec::Sort sort_;
  double largest_displacement2_ = 0;
  bool checked_ = false;
  std::optional<CheckFailure> failure_;
  ListStats stats_;
  double dt_limit_min_ = INFINITY;
  long long steps_over_limit_ = 0;
};

}  // namespace sph
