// MPI (after the report): IdOrder's arithmetic on slabs of grid columns, one slab per MPI rank.
//
// Delta against IdOrder: the unit square is cut into slabs of whole columns of the list grid (boxes of side
// R = h (1 + skin)), one per rank, balanced by particle count with the report's partitionJobs (across ranks
// instead of threads). A rank holds its own particles, first, and after them ghosts: copies of the other
// ranks' particles in the columns beside its slab, which are all a listed pair can reach (a box is at least
// R wide). The rank builds lists for its own particles only, over own and ghost, sorted by the neighbours'
// original indices (as IdOrder) so that every sum adds the same terms in the same order however the domain
// is cut; and every step it refreshes the ghosts' positions and velocities before the density pass and
// their densities before the force pass (the halo). At a list rebuild (the skin rule, decided on the largest
// displacement over all ranks, so it fires at the same step as IdOrder's), each particle moves to the rank
// that owns its column now, and the slabs are rebalanced when one holds more than kSlabRebalanceImbalance times
// the mean. Every exchange is between neighbouring slabs only (point to point; the owners of the columns either
// side of a slab, past any empty slab), except the migration right after the slabs were re-planned, which may send
// a particle to any rank (one all-to-all): between rebuilds a particle moves less than a column. Between rebuilds a
// particle that crossed a slab edge stays with its rank: its list was built with the skin, so it still finds every
// neighbour within h. The state check agrees over the ranks on the failure with the smallest original index.
//
// So 1 to 8 ranks, with any thread count inside a rank, write the same bytes as IdOrder
// (tests/mpi_ranks.sh). In-process (the registry, the ladder tests, the benchmark) it runs on one rank
// with no MPI library (variants/mpi/ranks.hpp); sph-mpi is the same class over MPI_COMM_WORLD.
//
// Expect: at one rank, IdOrder's speed less the cost of keeping own and ghost apart; at two ranks on two
// cores, close to IdOrder on two threads (the halo is a few per cent of the particles at 16,900 and fewer
// as n grows); beyond the cores, oversubscribed.

#include "variants/mpi.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>

#include "common/integrate.hpp"
#include "variants/idorder.hpp"
#include "variants/lists/particles.hpp"
#include "variants/lists/sell.hpp"
#include "variants/lists/skin.hpp"
#include "variants/mpi/halo.hpp"
#include "variants/mpi/slabs.hpp"
#include "variants/simdpar.hpp"

namespace sph {

class SlabRung final : public Simulation<float> {
 public:
  SlabRung(const RungConfig& config, Ranks& ranks, std::vector<double> fixed_edges)
      : params_(config.params),
        skin_(config.params),
        boxes_(static_cast<float>(skin_.box_side)),
        ranks_(ranks),
        slabs_(boxes_, ranks.size(), std::move(fixed_edges)),
        halo_(ranks) {}

  void load(const ParticleState<float>& state) override {
    mass_ = state.mass;
    total_ = state.n;
    // Every rank was given the whole initial state: each keeps the particles of the columns it owns under the first
    // partition (computed identically everywhere), so no particle travels at load.
    std::vector<long long> counts(slabs_.columns(), 0);
    for (std::size_t i = 0; i < state.n; ++i) ++counts[slabs_.column_of(state.x[2 * i])];
    slabs_.plan(counts);
    std::vector<std::uint32_t> mine;
    for (std::size_t i = 0; i < state.n; ++i)
      if (slabs_.owner_of(state.x[2 * i]) == ranks_.rank()) mine.push_back(static_cast<std::uint32_t>(i));
    SoaParticles& p = particles_;
    p.resize_keeping(mine.size(), params_.rho0);
    for (std::size_t s = 0; s < mine.size(); ++s) load_particle(p, s, state, mine[s]);
    checked_ = false;
    untimed([&](PhaseStopwatch& watch) { rebuild(watch); });
  }

  void compute_forces(PhaseTimes& times) override {
    PhaseStopwatch watch(times);
    checked_ = false;
    ++stats_.force_passes;
    if (skin_.needs_rebuild(largest_displacement2_)) {
      rebuild(watch, ForceOutputs::recomputed);
    } else {
      halo_.refresh_kinematics(particles_);
      watch.lap(Phase::halo);
    }
    // The threads' ranges after a migration, which changes how many particles this rank owns.
    share_.prepare(particles_.padded(), Threads::team());
    share_.rebalance();
    const SimdConstants S = simd_constants(KernelConstants<float>(mass_, params_));
    traversal_.density<Threads>(particles_, S, share_);
    watch.lap(Phase::density);
    halo_.refresh_densities(particles_);
    watch.lap(Phase::halo);
    traversal_.force<Threads>(particles_, S, share_);
    watch.lap(Phase::force);
  }

  void integrate(bool first, double dt, PhaseTimes& times) override {
    PhaseStopwatch watch(times);
    SoaParticles& p = particles_;
    const CheckLimits limits = params_.check_limits();
    const FilterLimits filter = FilterLimits::from(limits);
    share_.prepare(p.padded(), Threads::team());
    double largest = largest_displacement2_;
    bool flagged = false;
    traversal_.begin_integrate(p);  // the next force pass's records of the own particles, written as it goes
    with_walls(params_.physics().walls, [&](auto walls) {
      Threads::region(share_.threads(), [&] {
        IntegrateResult mine;
        Threads::for_my_share(share_, [&](std::size_t lo, std::size_t hi) {
          if (lo < std::min(hi, p.n))
            mine = traversal_.integrate_range<decltype(walls)::value>(p, lo, std::min(hi, p.n), first, dt, filter);
        });
        Threads::critical([&] {
          largest = std::max(largest, static_cast<double>(mine.largest_displacement2));
          flagged = flagged || mine.flagged;
        });
      });
    });
    watch.lap(Phase::integrate);
    failure_ = agree(flagged ? first_failure(p, limits, &filter) : std::nullopt, largest);
    largest_displacement2_ = largest;
    checked_ = true;
    watch.lap(Phase::check);
  }

  [[nodiscard]] std::optional<CheckFailure> check() const override {
    if (checked_) return failure_;  // run inside integrate's pass, agreed over the ranks there
    double unused = 0;
    return agree(first_failure(particles_, params_.check_limits()), unused);
  }

  void store(ParticleState<float>& out) const override {
    const SoaParticles& p = particles_;
    std::vector<std::byte> mine, all;
    put_all<Migrant>(mine, p.n, [&](std::size_t s) {
      return Migrant{p.ids[s], p.x[s], p.y[s], p.vx[s], p.vy[s], p.vxh[s], p.vyh[s], p.ax[s], p.ay[s], p.rho[s]};
    });
    ranks_.gather(mine, all);
    out.resize(ranks_.rank() == 0 ? total_ : 0);
    out.mass = mass_;
    take_all<Migrant>(all, [&](const Migrant& m) {
      const std::size_t i = m.id;
      out.x[2 * i] = m.x, out.x[2 * i + 1] = m.y, out.v[2 * i] = m.vx, out.v[2 * i + 1] = m.vy;
      out.vh[2 * i] = m.vxh, out.vh[2 * i + 1] = m.vyh, out.a[2 * i] = m.ax, out.a[2 * i + 1] = m.ay;
      out.rho[i] = m.rho;
    });
  }

  /// Collective: rank 0 receives the frame, in original order; the other ranks an empty one.
  void positions(std::vector<float>& xy) const override {
    struct Position {
      std::uint32_t id;
      float x, y;
    };
    const SoaParticles& p = particles_;
    std::vector<std::byte> mine, all;
    put_all<Position>(mine, p.n, [&](std::size_t s) { return Position{p.ids[s], p.x[s], p.y[s]}; });
    ranks_.gather(mine, all);
    xy.resize(ranks_.rank() == 0 ? 2 * total_ : 0);
    take_all<Position>(all, [&](const Position& q) { xy[2 * q.id] = q.x, xy[2 * q.id + 1] = q.y; });
  }

  /// The pairs this rank's lists find within h (each once, from the particle with the smaller index when
  /// both are its own): on one rank, every pair.
  [[nodiscard]] std::vector<std::pair<std::uint32_t, std::uint32_t>> interacting_pairs() override {
    if (skin_.needs_rebuild(largest_displacement2_)) untimed([&](PhaseStopwatch& watch) { rebuild(watch); });
    const float h2 = params_.h * params_.h;
    const SoaParticles& p = particles_;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
    traversal_.for_each_listed([&](std::size_t s, std::size_t t) {
      if (s >= p.n || (t < p.n && p.ids[s] > p.ids[t])) return;
      const float dx = p.x[s] - p.x[t], dy = p.y[s] - p.y[t];
      if (dx * dx + dy * dy < h2) out.emplace_back(std::min(p.ids[s], p.ids[t]), std::max(p.ids[s], p.ids[t]));
    });
    return out;
  }

  /// Collective: the lists (SimdPar's counters, summed over the ranks), the decomposition and its traffic (ghosts,
  /// bytes, migrations, summed), the imbalance from the most particles any rank owns, and each rank's first column.
  [[nodiscard]] Counters counters() override {
    const SoaParticles& p = particles_;
    ListStats stats = stats_;
    std::size_t bytes = 0;
    for (const std::vector<float>* f : {&p.x, &p.y, &p.vx, &p.vy, &p.vxh, &p.vyh, &p.ax, &p.ay, &p.rho, &p.x0, &p.y0})
      bytes += f->capacity() * sizeof(float);
    bytes += p.ids.capacity() * sizeof(std::uint32_t) + sort_.bytes() + boxes_.bytes() +
             (box_end_.capacity() + box_begin_.capacity()) * sizeof(std::uint32_t);
    std::vector<long long> sums{static_cast<long long>(p.ghosts),
                                halo_.halo_bytes(),
                                halo_.migrate_bytes(),
                                halo_.migrated(),
                                halo_.migrated_far(),
                                static_cast<long long>(traversal_.listed()),
                                static_cast<long long>(bytes + traversal_.bytes()),
                                static_cast<long long>(traversal_.bytes())};
    ranks_.sum(sums);
    std::vector<double> most{static_cast<double>(p.n)};
    ranks_.max(most);
    // Each rank's peak resident memory so far (getrusage: the process's high-water mark), one slot per rank.
    std::vector<long long> peak(static_cast<std::size_t>(ranks_.size()), 0);
    struct rusage usage {};
    if (getrusage(RUSAGE_SELF, &usage) == 0) peak[static_cast<std::size_t>(ranks_.rank())] = usage.ru_maxrss * 1024LL;
    ranks_.sum(peak);
    stats.listed = static_cast<std::size_t>(sums[5]);
    stats.bytes = static_cast<std::size_t>(sums[6]);
    stats.list_bytes = static_cast<std::size_t>(sums[7]);
    Counters c = stats.counters();
    const double mean = static_cast<double>(total_) / ranks_.size();
    c["ranks"] = ranks_.size();
    c["ghosts"] = static_cast<double>(sums[0]);
    c["halo_bytes_total"] = static_cast<double>(sums[1]);
    c["migrate_bytes_total"] = static_cast<double>(sums[2]);
    c["migrated_total"] = static_cast<double>(sums[3]);
    c["migrated_past_a_slab_total"] = static_cast<double>(sums[4]);
    c["repartitions_total"] = static_cast<double>(slabs_.repartitions());
    // The same on every rank: each exchange is made by all of them, among neighbours or with every rank.
    c["neighbour_exchanges_total"] = static_cast<double>(halo_.neighbour_exchanges());
    c["global_exchanges_total"] = static_cast<double>(halo_.global_exchanges());
    c["imbalance"] = mean > 0 ? most[0] / mean : 1;
    for (std::size_t q = 0; q < peak.size(); ++q)
      c["peak_rss_bytes_rank_" + std::to_string(q)] = static_cast<double>(peak[q]);
    const std::vector<int>& first_columns = slabs_.first_columns();
    for (std::size_t q = 0; q < first_columns.size(); ++q)
      c["first_column_" + std::to_string(q)] = static_cast<double>(first_columns[q]);
    return c;
  }

 private:
  // Migration (after rebalancing the slabs if one holds too many), the family's counting sort of the own particles by
  // box, the ghosts, then IdOrder's lists over own and ghost.
  void rebuild(PhaseStopwatch& watch, ForceOutputs outputs = ForceOutputs::sorted) {
    SoaParticles& p = particles_;
    std::vector<long long> counts(slabs_.columns(), 0);
    for (std::size_t s = 0; s < p.n; ++s) ++counts[slabs_.column_of(p.x[s])];
    ranks_.sum(counts);
    const long long plans = slabs_.repartitions();
    slabs_.rebalance(counts);
    halo_.migrate(p, slabs_, params_.rho0, slabs_.repartitions() != plans || stats_.rebuilds == 0);
    watch.lap(Phase::migrate);
    share_.prepare(p.padded(), Threads::team());
    sort_.sort(p, boxes_, share_, outputs, kChunk);
    watch.lap(Phase::bin);
    halo_.send_ghosts(p, slabs_);
    watch.lap(Phase::halo);
    box_ranges();
    list_share_.prepare(p.padded(), Threads::team());
    list_share_.rebalance();
    const BoxSlots& slots = sort_.slots();
    const float r2_list = static_cast<float>(skin_.list_radius * skin_.list_radius);
    traversal_.build<Threads>(ListBuildInput{p, boxes_, box_begin_, slots.column, slots.row, r2_list, &box_end_},
                              kChunk, &list_share_);
    largest_displacement2_ = 0;
    ++stats_.rebuilds;
    watch.lap(Phase::lists);
  }

  // Each box's slots: an own box's from the sort; a ghost box's from the tail, where its ghosts are consecutive (a
  // rank sends its ghosts in slot order, sorted by box, and the ghosts' columns are other ranks', so no box holds
  // both own particles and ghosts at a build, just after the migration).
  void box_ranges() {
    const SoaParticles& p = particles_;
    const std::vector<std::uint32_t>& start = sort_.slots().box_start;
    box_begin_.assign(start.begin(), start.end() - 1);
    box_end_.assign(start.begin() + 1, start.end());
    std::uint32_t previous = std::numeric_limits<std::uint32_t>::max();
    for (std::size_t g = p.padded(); g < p.local(); ++g) {
      const std::uint32_t b = boxes_.rank(boxes_.column_of(p.x[g]), boxes_.column_of(p.y[g]));
      if (b == previous) {
        ++box_end_[b];
        continue;
      }
      if (box_begin_[b] != box_end_[b])
        throw std::logic_error("MPI rung: box " + std::to_string(b) + " holds own particles and ghosts, or its " +
                               "ghosts are not consecutive");
      box_begin_[b] = static_cast<std::uint32_t>(g), box_end_[b] = static_cast<std::uint32_t>(g + 1);
      previous = b;
    }
  }

  // Collective: the largest displacement over the ranks (into `largest`) and the failure with the smallest original
  // index over the ranks, sent by the rank that found it.
  std::optional<CheckFailure> agree(std::optional<CheckFailure> mine, double& largest) const {
    constexpr double none = -std::numeric_limits<double>::infinity();
    std::vector<double> values{largest, mine ? -static_cast<double>(mine->particle) : none};
    ranks_.max(values);
    largest = values[0];
    if (values[1] == none) return std::nullopt;
    const auto particle = static_cast<std::size_t>(-values[1]);
    std::vector<double> who{mine && mine->particle == particle ? static_cast<double>(ranks_.rank()) : -1.0};
    ranks_.max(who);
    const int root = static_cast<int>(who[0]);
    CheckFailure failure = ranks_.rank() == root ? *mine : CheckFailure{};
    ranks_.broadcast_value(failure.value, root);
    ranks_.broadcast_value(failure.allowance, root);
    ranks_.broadcast_text(failure.field, root);
    ranks_.broadcast_text(failure.reason, root);
    failure.particle = particle;
    return failure;
  }

  static constexpr std::size_t kChunk = 16 * kSimdGroup;  // the rebuild's chunks of particles

  Params params_;
  SkinRule skin_;
  BoxRanks boxes_;
  Ranks& ranks_;
  Slabs slabs_;
  Halo halo_;
  float mass_ = 1;
  std::size_t total_ = 0;  // particles over all ranks
  // This rank's particles: [0, n) its own, then padding to whole groups, then the ghosts (SoaParticles).
  SoaParticles particles_;
  ThreadedCountingSort sort_;
  std::vector<std::uint32_t> box_begin_, box_end_;  // each box's slots, own or ghost, at the last build
  SellTraversal<ByIdentity> traversal_;             // IdOrder's lists and kernels
  AdaptivePartition share_, list_share_;
  double largest_displacement2_ = 0;
  bool checked_ = false;
  std::optional<CheckFailure> failure_;
  ListStats stats_;
};

std::unique_ptr<Simulation<float>> make_slab_rung(const RungConfig& config, Ranks& ranks,
                                                  std::vector<double> fixed_edges) {
  return std::make_unique<SlabRung>(config, ranks, std::move(fixed_edges));
}

namespace {
OneRank in_process;  // the registry's instance: one rank, no MPI
}  // namespace

}  // namespace sph

std::unique_ptr<::sph::Simulation<float>> sph_rung_mpi_f32(const ::sph::RungConfig& config) {
  return ::sph::make_slab_rung(config, ::sph::in_process);
}
