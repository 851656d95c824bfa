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
// that owns its column now, however many slabs away that is (one all-to-all), and the slabs are rebalanced
// when one holds more than kSlabRebalanceImbalance times the mean. Between rebuilds a particle that crossed
// a slab edge stays with its rank: its list was built with the skin, so it still finds every neighbour
// within h. The state check agrees over the ranks on the failure with the smallest original index.
//
// So 1, 2, 3 or 4 ranks, with any thread count inside a rank, write the same bytes as IdOrder
// (tests/mpi_ranks.sh). In-process (the registry, the ladder tests, the benchmark) it runs on one rank
// with no MPI library (variants/mpi/ranks.hpp); sph-mpi is the same class over MPI_COMM_WORLD.
//
// Expect: at one rank, IdOrder's speed less the cost of keeping own and ghost apart; at two ranks on two
// cores, close to IdOrder on two threads (the halo is a few per cent of the particles at 16,900 and fewer
// as n grows); beyond the cores, oversubscribed.

#include "variants/mpi.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

#include "variants/loadbal.hpp"
#include "variants/idorder.hpp"
#include "variants/lists/sell.hpp"
#include "variants/lists/skin.hpp"
#include "variants/simdpar.hpp"

namespace sph {

namespace {

/// What a particle carries to its new owner at a rebuild: its whole state (the next force pass recomputes the
/// density and acceleration, but store() and check() may be asked before it).
struct Migrant {
  std::uint32_t id;
  float x, y, vx, vy, vxh, vyh, ax, ay, rho;
};
/// A ghost's first copy at a rebuild, then its refreshes each step.
struct GhostInit {
  std::uint32_t id;
  float x, y, vx, vy;
};
struct GhostKinematics {
  float x, y, vx, vy;
};

template <class T>
std::size_t count_of(const std::vector<std::byte>& bytes) {
  return bytes.size() / sizeof(T);
}

}  // namespace

class SlabRung final : public Simulation<float> {
  static constexpr std::size_t kGroupsPerChunk = 16;  // 256 particles per chunk of a pass

 public:
  SlabRung(const RungConfig& config, Ranks& ranks, std::vector<double> fixed_edges)
      : params_(config.params),
        skin_(config.params),
        boxes_(static_cast<float>(skin_.box_side)),
        ranks_(ranks),
        send_(static_cast<std::size_t>(ranks.size())),
        recv_(static_cast<std::size_t>(ranks.size())),
        exports_(static_cast<std::size_t>(ranks.size())),
        fixed_edges_(std::move(fixed_edges)) {}

  void load(const ParticleState<float>& state) override {
    mass_ = state.mass;
    total_ = state.n;
    // Every rank was given the whole initial state: each keeps the particles of the columns it owns under
    // the first partition (computed identically everywhere), so no particle travels at load.
    std::vector<long long> counts(static_cast<std::size_t>(boxes_.columns()), 0);
    for (std::size_t i = 0; i < state.n; ++i) ++counts[column_of(state.x[2 * i])];
    plan_slabs(counts);
    std::vector<std::uint32_t> mine;
    for (std::size_t i = 0; i < state.n; ++i)
      if (owner_of_column_[column_of(state.x[2 * i])] == ranks_.rank()) mine.push_back(static_cast<std::uint32_t>(i));
    resize_owned(mine.size());
    for (std::size_t s = 0; s < mine.size(); ++s) {
      const std::size_t i = mine[s];
      ids_[s] = mine[s];
      x_[s] = state.x[2 * i], y_[s] = state.x[2 * i + 1];
      vx_[s] = state.v[2 * i], vy_[s] = state.v[2 * i + 1];
      vxh_[s] = state.vh[2 * i], vyh_[s] = state.vh[2 * i + 1];
      ax_[s] = state.a[2 * i], ay_[s] = state.a[2 * i + 1];
      rho_[s] = state.rho[i];
    }
    checked_ = false;
    PhaseTimes ignored;
    PhaseStopwatch watch(ignored);
    rebuild(watch);
  }

  void compute_forces(PhaseTimes& times) override {
    PhaseStopwatch watch(times);
    ++stats_.force_passes;
    checked_ = false;
    if (skin_.needs_rebuild(largest_displacement2_))
      rebuild(watch);
    else
      refresh_ghost_kinematics(watch);
    const KernelConstants<float> K(mass_, params_);
    const SimdConstants S = simd_constants(K);
    const std::size_t local = padded_ + ghosts_, groups = padded_ / kSimdGroup;
    records_.resize(4 * local);
#pragma omp parallel
    {
#pragma omp for schedule(static)
      for (std::size_t b = 0; b < local; b += kSimdGroup) {
        fill_records(x_.data(), y_.data(), vx_.data(), vy_.data(), b, std::min(local, b + kSimdGroup), records_.data());
      }
      // Chunks of groups handed out dynamically: each lane's sum is its own, so chunking changes no bit.
#pragma omp for schedule(dynamic, 1)
      for (std::size_t c = 0; c < groups; c += kGroupsPerChunk)
        simd_density(lists_, records_.data(), rho_.data(), c, std::min(groups, c + kGroupsPerChunk), S);
    }
    watch.lap(Phase::density);
    refresh_ghost_densities(watch);
#pragma omp parallel for schedule(dynamic, 1)
    for (std::size_t c = 0; c < groups; c += kGroupsPerChunk)
      simd_forces(lists_, records_.data(), rho_.data(), ax_.data(), ay_.data(), c,
                  std::min(groups, c + kGroupsPerChunk), S);
    watch.lap(Phase::force);
  }

  void integrate(bool first, double dt, PhaseTimes& times) override {
    PhaseStopwatch watch(times);
    const CheckLimits limits = params_.check_limits();
    const FilterLimits filter = FilterLimits::from(limits);
    const bool walls = params_.physics().walls;
    const SoaStreams streams{x_.data(),  y_.data(),  vx_.data(),  vy_.data(), vxh_.data(), vyh_.data(),
                             ax_.data(), ay_.data(), rho_.data(), x0_.data(), y0_.data()};
    const std::size_t chunk = kGroupsPerChunk * kSimdGroup, chunks = (owned_ + chunk - 1) / chunk;
    double largest = largest_displacement2_;
    bool flagged = false;
#pragma omp parallel for schedule(dynamic, 1) reduction(max : largest) reduction(|| : flagged)
    for (std::size_t c = 0; c < chunks; ++c) {
      const IntegrateResult r =
          simd_integrate(streams, c * chunk, std::min(owned_, (c + 1) * chunk), first, dt, walls, filter);
      largest = std::max(largest, static_cast<double>(r.largest_displacement2));
      flagged = flagged || r.flagged;
    }
    watch.lap(Phase::integrate);
    failure_ = agree(flagged ? exact_check(filter, limits) : std::nullopt, largest);
    largest_displacement2_ = largest;
    checked_ = true;
    watch.lap(Phase::check);
  }

  [[nodiscard]] std::optional<CheckFailure> check() const override {
    if (checked_) return failure_;  // run inside integrate's pass, agreed over the ranks there
    double unused = 0;
    return agree(exact_check(std::nullopt, params_.check_limits()), unused);
  }

  void store(ParticleState<float>& out) const override {
    std::vector<std::byte> mine, all;
    put_all<Migrant>(mine, owned_, [&](std::size_t s) { return carried(s); });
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
    std::vector<std::byte> mine, all;
    put_all<Position>(mine, owned_, [&](std::size_t s) { return Position{ids_[s], x_[s], y_[s]}; });
    ranks_.gather(mine, all);
    xy.resize(ranks_.rank() == 0 ? 2 * total_ : 0);
    take_all<Position>(all, [&](const Position& p) { xy[2 * p.id] = p.x, xy[2 * p.id + 1] = p.y; });
  }

  /// The pairs this rank's lists find within h (each once, from the particle with the smaller index when
  /// both are its own): on one rank, every pair.
  [[nodiscard]] std::vector<std::pair<std::uint32_t, std::uint32_t>> interacting_pairs() override {
    PhaseTimes ignored;
    PhaseStopwatch watch(ignored);
    if (skin_.needs_rebuild(largest_displacement2_)) rebuild(watch);
    const float h2 = params_.h * params_.h;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
    for (std::size_t s = 0; s < owned_; ++s) {
      const std::size_t g = s / kSimdGroup, lane = s % kSimdGroup;
      for (std::int32_t k = 0; k < lists_.length[s]; ++k) {
        const std::size_t t = lists_.neighbour(g, lane, static_cast<std::size_t>(k));
        const bool both_mine = t < owned_;
        if (both_mine && ids_[s] > ids_[t]) continue;
        const float dx = x_[s] - x_[t], dy = y_[s] - y_[t];
        if (dx * dx + dy * dy < h2) out.emplace_back(std::min(ids_[s], ids_[t]), std::max(ids_[s], ids_[t]));
      }
    }
    return out;
  }

  /// Collective: the lists (SimdPar's counters, summed over the ranks), the decomposition and its traffic (ghosts,
  /// bytes, migrations, summed), the imbalance from the most particles any rank owns, and each rank's first
  /// column.
  [[nodiscard]] Counters counters() const override {
    ListStats stats = stats_;
    stats.listed = real_entries_;
    std::size_t bytes = 0;
    for (const std::vector<float>* f : {&x_, &y_, &vx_, &vy_, &vxh_, &vyh_, &ax_, &ay_, &rho_, &x0_, &y0_, &records_})
      bytes += f->capacity() * sizeof(float);
    bytes += (ids_.capacity() + box_start_.capacity() + members_.capacity()) * sizeof(std::uint32_t);
    stats.list_bytes = lists_.bytes() + runs_.bytes();
    stats.bytes = bytes + stats.list_bytes;
    std::vector<long long> sums{static_cast<long long>(ghosts_), halo_bytes_, migrate_bytes_, migrated_, migrated_far_,
                                static_cast<long long>(stats.listed), static_cast<long long>(stats.bytes),
                                static_cast<long long>(stats.list_bytes)};
    ranks_.sum(sums);
    std::vector<double> most{static_cast<double>(owned_)};
    ranks_.max(most);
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
    c["repartitions_total"] = static_cast<double>(repartitions_);
    c["imbalance"] = mean > 0 ? most[0] / mean : 1;
    for (std::size_t q = 0; q < first_column_.size(); ++q)
      c["first_column_" + std::to_string(q)] = static_cast<double>(first_column_[q]);
    return c;
  }

 private:
  [[nodiscard]] std::size_t column_of(float x) const { return static_cast<std::size_t>(boxes_.column_of(x)); }
  [[nodiscard]] Migrant carried(std::size_t s) const {
    return {ids_[s], x_[s], y_[s], vx_[s], vy_[s], vxh_[s], vyh_[s], ax_[s], ay_[s], rho_[s]};
  }

  // The owned particles' arrays sized for `owned` (padded to whole groups with inert particles far outside),
  // ghosts none yet.
  void resize_owned(std::size_t owned) {
    owned_ = owned;
    padded_ = (owned + kSimdGroup - 1) / kSimdGroup * kSimdGroup;
    ghosts_ = 0;
    for (std::vector<float>* f : {&x_, &y_}) f->resize(padded_), std::fill(f->begin() + owned, f->end(), 4.0f);
    for (std::vector<float>* f : {&vx_, &vy_, &vxh_, &vyh_, &ax_, &ay_})
      f->resize(padded_), std::fill(f->begin() + owned, f->end(), 0.0f);
    rho_.resize(padded_), std::fill(rho_.begin() + owned, rho_.end(), params_.rho0);
    ids_.resize(padded_), std::fill(ids_.begin() + owned, ids_.end(), std::numeric_limits<std::uint32_t>::max());
    x0_.resize(owned), y0_.resize(owned);
  }

  // Slabs from the particle count of every column (all ranks compute the same boundaries from the same counts);
  // counted as a repartition when they move.
  void plan_slabs(const std::vector<long long>& counts) {
    std::vector<std::size_t> column_count(counts.size());
    for (std::size_t c = 0; c < counts.size(); ++c) column_count[c] = static_cast<std::size_t>(counts[c]);
    std::vector<int> first;
    if (fixed_edges_.empty()) {
      first = partition_jobs(column_count, ranks_.size());
    } else {  // the edges the user fixed: the column an edge falls in starts the next slab
      first.push_back(0);
      for (const double x : fixed_edges_)
        first.push_back(x >= 1 ? boxes_.columns() : boxes_.column_of(static_cast<float>(x)));
      first.push_back(boxes_.columns());
    }
    if (first == first_column_) return;
    first_column_ = std::move(first);
    owner_of_column_.assign(counts.size(), 0);
    for (int q = 0; q < ranks_.size(); ++q)
      for (int c = first_column_[q]; c < first_column_[q + 1]; ++c) owner_of_column_[static_cast<std::size_t>(c)] = q;
    ++repartitions_;
  }

  // Each rank's particle count under the current slabs, from the column counts.
  [[nodiscard]] double imbalance(const std::vector<long long>& counts) const {
    long long most = 0, total = 0;
    for (int q = 0; q < ranks_.size(); ++q) {
      long long load = 0;
      for (int c = first_column_[q]; c < first_column_[q + 1]; ++c) load += counts[static_cast<std::size_t>(c)];
      most = std::max(most, load), total += load;
    }
    return total > 0 ? static_cast<double>(most) * ranks_.size() / static_cast<double>(total) : 1.0;
  }

  // send_ to every rank, recv_ from every rank; counts the bytes that leave this rank.
  long long exchange() {
    long long bytes = 0;
    for (int q = 0; q < ranks_.size(); ++q)
      if (q != ranks_.rank()) bytes += static_cast<long long>(send_[static_cast<std::size_t>(q)].size());
    ranks_.exchange(send_, recv_);
    for (std::vector<std::byte>& b : send_) b.clear();
    return bytes;
  }

  // Moves every particle to the rank that owns its column (after rebalancing the slabs if needed).
  void migrate() {
    std::vector<long long> counts(static_cast<std::size_t>(boxes_.columns()), 0);
    for (std::size_t s = 0; s < owned_; ++s) ++counts[column_of(x_[s])];
    ranks_.sum(counts);
    if (fixed_edges_.empty() && imbalance(counts) > kSlabRebalanceImbalance) plan_slabs(counts);
    std::size_t kept = 0;
    for (std::size_t s = 0; s < owned_; ++s) {
      const int q = owner_of_column_[column_of(x_[s])];
      if (q == ranks_.rank()) {  // compact the stayers in place, in order
        ids_[kept] = ids_[s], x_[kept] = x_[s], y_[kept] = y_[s], vx_[kept] = vx_[s], vy_[kept] = vy_[s];
        vxh_[kept] = vxh_[s], vyh_[kept] = vyh_[s], ax_[kept] = ax_[s], ay_[kept] = ay_[s], rho_[kept] = rho_[s];
        ++kept;
      } else {
        put(send_[static_cast<std::size_t>(q)], carried(s));
        ++migrated_;
        migrated_far_ += std::abs(q - ranks_.rank()) > 1;  // past a slab between (an empty one: a slab is
      }                                                    // wider than a particle moves between rebuilds)
    }
    migrate_bytes_ += exchange();
    std::size_t arriving = 0;
    for (const std::vector<std::byte>& b : recv_) arriving += count_of<Migrant>(b);
    // Stayers keep their values through the resize; arrivals are appended in rank order.
    resize_owned(kept + arriving);
    std::size_t s = kept;
    for (const std::vector<std::byte>& b : recv_)
      take_all<Migrant>(b, [&](const Migrant& m) {
        ids_[s] = m.id, x_[s] = m.x, y_[s] = m.y, vx_[s] = m.vx, vy_[s] = m.vy, vxh_[s] = m.vxh, vyh_[s] = m.vyh;
        ax_[s] = m.ax, ay_[s] = m.ay, rho_[s] = m.rho;
        ++s;
      });
  }

  // The owned particles sorted by box along the list grid's Z-order (locality only: no sum depends on it).
  void sort_owned() {
    std::vector<std::uint32_t> box(owned_), order(owned_);
    for (std::size_t s = 0; s < owned_; ++s) box[s] = boxes_.rank(boxes_.column_of(x_[s]), boxes_.column_of(y_[s]));
    for (std::size_t s = 0; s < owned_; ++s) order[s] = static_cast<std::uint32_t>(s);
    std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return box[a] < box[b]; });
    auto permute = [&](auto& field) {
      auto copy = field;
      for (std::size_t s = 0; s < owned_; ++s) field[s] = copy[order[s]];
    };
    for (std::vector<float>* f : {&x_, &y_, &vx_, &vy_, &vxh_, &vyh_, &ax_, &ay_, &rho_}) permute(*f);
    permute(ids_);
  }

  // Copies of the particles beside every other rank's slab, sent to it; the export lists kept for the halo.
  void send_ghosts() {
    for (std::vector<std::uint32_t>& e : exports_) e.clear();
    const int me = ranks_.rank();
    const std::size_t columns = static_cast<std::size_t>(boxes_.columns());
    for (std::size_t s = 0; s < owned_; ++s) {
      const std::size_t c = column_of(x_[s]);
      const int left = c > 0 ? owner_of_column_[c - 1] : me;
      const int right = c + 1 < columns ? owner_of_column_[c + 1] : me;
      for (const int q : {left, right}) {
        if (q == me || (q == right && right == left)) continue;
        exports_[static_cast<std::size_t>(q)].push_back(static_cast<std::uint32_t>(s));
        put(send_[static_cast<std::size_t>(q)], GhostInit{ids_[s], x_[s], y_[s], vx_[s], vy_[s]});
      }
    }
    halo_bytes_ += exchange();
    ghosts_ = 0;
    for (const std::vector<std::byte>& b : recv_) ghosts_ += count_of<GhostInit>(b);
    const std::size_t local = padded_ + ghosts_;
    for (std::vector<float>* f : {&x_, &y_, &vx_, &vy_, &rho_}) f->resize(local);
    ids_.resize(local);
    std::size_t g = padded_;
    for (const std::vector<std::byte>& b : recv_)
      take_all<GhostInit>(b, [&](const GhostInit& ghost) {
        ids_[g] = ghost.id, x_[g] = ghost.x, y_[g] = ghost.y, vx_[g] = ghost.vx, vy_[g] = ghost.vy;
        ++g;
      });
  }

  // The halo between rebuilds: the same ghosts, in the same order, with their owners' new values.
  void refresh_ghost_kinematics(PhaseStopwatch& watch) {
    for (std::size_t q = 0; q < exports_.size(); ++q) {
      const std::vector<std::uint32_t>& e = exports_[q];
      put_all<GhostKinematics>(send_[q], e.size(), [&](std::size_t k) {
        const std::uint32_t s = e[k];
        return GhostKinematics{x_[s], y_[s], vx_[s], vy_[s]};
      });
    }
    halo_bytes_ += exchange();
    std::size_t g = padded_;
    for (const std::vector<std::byte>& b : recv_)
      take_all<GhostKinematics>(b, [&](const GhostKinematics& k) {
        x_[g] = k.x, y_[g] = k.y, vx_[g] = k.vx, vy_[g] = k.vy;
        ++g;
      });
    watch.lap(Phase::halo);
  }
  void refresh_ghost_densities(PhaseStopwatch& watch) {
    for (std::size_t q = 0; q < exports_.size(); ++q) {
      const std::vector<std::uint32_t>& e = exports_[q];
      put_all<float>(send_[q], e.size(), [&](std::size_t k) { return rho_[e[k]]; });
    }
    halo_bytes_ += exchange();
    std::size_t g = padded_;
    for (const std::vector<std::byte>& b : recv_) take_all<float>(b, [&](float rho) { rho_[g++] = rho; });
    watch.lap(Phase::halo);
  }

  // Lists for the owned particles over own and ghost: every other particle closer than R (the test and
  // rounding of ChunkedRuns::collect, so the same set as IdOrder's), sorted by original index, as SELL.
  void build_lists() {
    const std::size_t local = padded_ + ghosts_;
    const std::size_t boxes = boxes_.boxes();
    std::vector<std::uint32_t> box_of(local, 0);
    box_start_.assign(boxes + 1, 0);
    auto real = [&](std::size_t s) { return s < owned_ || s >= padded_; };
    for (std::size_t s = 0; s < local; ++s)
      if (real(s)) ++box_start_[(box_of[s] = boxes_.rank(boxes_.column_of(x_[s]), boxes_.column_of(y_[s]))) + 1];
    for (std::size_t b = 0; b < boxes; ++b) box_start_[b + 1] += box_start_[b];
    members_.resize(box_start_[boxes]);
    {
      std::vector<std::uint32_t> next(box_start_.begin(), box_start_.end() - 1);
      for (std::size_t s = 0; s < local; ++s)
        if (real(s)) members_[next[box_of[s]]++] = static_cast<std::uint32_t>(s);
    }
    const float r2_list = static_cast<float>(skin_.list_radius * skin_.list_radius);
    const int top = boxes_.columns() - 1;
    const std::size_t chunk = kGroupsPerChunk * kSimdGroup;
    runs_.chunk = chunk;
    runs_.buffers.resize((owned_ + chunk - 1) / chunk);
    runs_.local_start.resize(owned_);
    runs_.length.assign(padded_, 0);
    runs_.lowest.resize(padded_ / kSimdGroup);
    runs_.highest.resize(padded_ / kSimdGroup);
    for (std::size_t g = 0; g < padded_ / kSimdGroup; ++g) runs_.reset_span(g);
#pragma omp parallel
    Threads::for_chunks(owned_, chunk, [&](std::size_t lo, std::size_t hi) {
      std::vector<std::uint32_t>& buffer = runs_.buffers[lo / chunk];
      std::size_t used = 0;
      for (std::size_t s = lo; s < hi; ++s) {
        const int c = boxes_.column_of(x_[s]), r = boxes_.column_of(y_[s]);
        std::size_t candidates = 0;
        for (int cc = std::max(0, c - 1); cc <= std::min(top, c + 1); ++cc)
          for (int rr = std::max(0, r - 1); rr <= std::min(top, r + 1); ++rr) {
            const std::uint32_t b = boxes_.rank(cc, rr);
            candidates += box_start_[b + 1] - box_start_[b];
          }
        if (buffer.size() < used + candidates) buffer.resize(2 * (used + candidates));
        runs_.local_start[s] = static_cast<std::uint32_t>(used);
        const float xs = x_[s], ys = y_[s];
        auto nearest = static_cast<std::uint32_t>(s), farthest = nearest;
        for (int cc = std::max(0, c - 1); cc <= std::min(top, c + 1); ++cc)
          for (int rr = std::max(0, r - 1); rr <= std::min(top, r + 1); ++rr) {
            const std::uint32_t b = boxes_.rank(cc, rr);
            for (std::uint32_t m = box_start_[b]; m < box_start_[b + 1]; ++m) {
              const std::uint32_t t = members_[m];
              const float dx = xs - x_[t], dy = ys - y_[t];
              buffer[used] = t;
              used += static_cast<std::size_t>((dx * dx + dy * dy < r2_list) & (t != s));
              nearest = std::min(nearest, t), farthest = std::max(farthest, t);
            }
          }
        runs_.length[s] = static_cast<std::int32_t>(used - runs_.local_start[s]);
        runs_.widen_spans(s, s + 1, nearest, farthest);
      }
    });
    ByIdentity::arrange<Threads>(runs_, ids_.data(), owned_, chunk);
    real_entries_ = lay_out_sell<Threads>(runs_, owned_, padded_, chunk, lists_);
  }

  void rebuild(PhaseStopwatch& watch) {
    migrate();
    watch.lap(Phase::migrate);
    sort_owned();
    std::copy_n(x_.begin(), owned_, x0_.begin());
    std::copy_n(y_.begin(), owned_, y0_.begin());
    watch.lap(Phase::bin);
    send_ghosts();
    watch.lap(Phase::halo);
    build_lists();
    largest_displacement2_ = 0;
    ++stats_.rebuilds;
    watch.lap(Phase::lists);
  }

  // This rank's failure with the smallest original index among the particles the filter flags (all of
  // them when no filter is given).
  [[nodiscard]] std::optional<CheckFailure> exact_check(const std::optional<FilterLimits>& filter,
                                                        const CheckLimits& limits) const {
    std::optional<CheckFailure> first;
    for (std::size_t s = 0; s < owned_; ++s) {
      if (first && ids_[s] > first->particle) continue;
      if (filter && filter->surely_fine(x_[s], y_[s], vx_[s], vy_[s], vxh_[s], vyh_[s], ax_[s], ay_[s], rho_[s]))
        continue;
      if (auto failure =
              check_particle(ids_[s], x_[s], y_[s], vx_[s], vy_[s], vxh_[s], vyh_[s], ax_[s], ay_[s], rho_[s], limits))
        first = std::move(failure);
    }
    return first;
  }

  // Collective: the largest displacement over the ranks (into `largest`) and the failure with the smallest
  // original index over the ranks, sent by the rank that found it.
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
    std::vector<std::byte> bytes;
    if (ranks_.rank() == root) {
      put(bytes, mine->value), put(bytes, mine->allowance);
      for (const std::string* text : {&mine->field, &mine->reason}) {
        put(bytes, static_cast<std::uint32_t>(text->size()));
        for (const char ch : *text) put(bytes, ch);
      }
    }
    std::vector<std::byte> size(sizeof(std::uint64_t));
    const std::uint64_t length = bytes.size();
    std::memcpy(size.data(), &length, sizeof length);
    ranks_.broadcast(size, root);
    std::uint64_t received = 0;
    std::memcpy(&received, size.data(), sizeof received);
    bytes.resize(received);
    ranks_.broadcast(bytes, root);
    CheckFailure failure;
    failure.particle = particle;
    std::size_t at = 0;
    failure.value = take<double>(bytes, at);
    failure.allowance = take<double>(bytes, at);
    for (std::string* text : {&failure.field, &failure.reason}) {
      const auto chars = take<std::uint32_t>(bytes, at);
      for (std::uint32_t k = 0; k < chars; ++k) text->push_back(take<char>(bytes, at));
    }
    return failure;
  }

  Params params_;
  SkinRule skin_;
  BoxRanks boxes_;
  Ranks& ranks_;
  float mass_ = 1;
  std::size_t total_ = 0;  // particles over all ranks
  // This rank's particles: [0, owned_) its own, [owned_, padded_) inert padding to whole groups,
  // [padded_, padded_ + ghosts_) the ghosts (x, y, vx, vy, rho and ids only).
  std::size_t owned_ = 0, padded_ = 0, ghosts_ = 0;
  std::vector<float> x_, y_, vx_, vy_, vxh_, vyh_, ax_, ay_, rho_, x0_, y0_;
  std::vector<std::uint32_t> ids_;
  std::vector<int> first_column_;     // ranks + 1 slab boundaries (list-grid columns)
  std::vector<int> owner_of_column_;  // column -> rank
  std::vector<std::vector<std::byte>> send_, recv_;
  std::vector<std::vector<std::uint32_t>> exports_;  // per rank: the owned slots it holds as ghosts, in order
  std::vector<double> fixed_edges_;                  // --slabs, or empty: balanced by particle count
  std::vector<std::uint32_t> box_start_, members_;   // the local particles (own and ghost) by box, at the build
  ChunkedRuns runs_;
  SellLists lists_;
  std::size_t real_entries_ = 0;
  std::vector<float> records_;  // (x, y, vx, vy) per local particle, the kernels' neighbour records
  double largest_displacement2_ = 0;
  bool checked_ = false;
  std::optional<CheckFailure> failure_;
  ListStats stats_;
  long long halo_bytes_ = 0, migrate_bytes_ = 0, migrated_ = 0, migrated_far_ = 0, repartitions_ = 0;
};

std::unique_ptr<Simulation<float>> make_slab_rung(const RungConfig& config, Ranks& ranks,
                                                  std::vector<double> fixed_edges) {
  return std::make_unique<SlabRung>(config, ranks, std::move(fixed_edges));
}

std::vector<double> parse_slab_edges(const std::string& text, int ranks) {
  const std::string expect = "--slabs takes " + std::to_string(ranks - 1) +
                             " comma-separated x values in [0, 1], nondecreasing, one per edge between " +
                             std::to_string(ranks) + " ranks";
  std::vector<double> edges;
  std::size_t at = 0;
  while (ranks > 1 && at <= text.size()) {
    const std::size_t comma = std::min(text.find(',', at), text.size());
    const std::string item = text.substr(at, comma - at);
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size() || !(x >= 0 && x <= 1) ||
        (!edges.empty() && x < edges.back()))
      throw BadInput(expect + "; got '" + text + "'");
    edges.push_back(x);
    at = comma + 1;
  }
  if (static_cast<int>(edges.size()) != ranks - 1 || (ranks == 1 && !text.empty()))
    throw BadInput(expect + "; got '" + text + "'");
  return edges;
}

namespace {
OneRank in_process;  // the registry's instance: one rank, no MPI
}  // namespace

}  // namespace sph

std::unique_ptr<::sph::Simulation<float>> sph_rung_mpi_f32(const ::sph::RungConfig& config) {
  return ::sph::make_slab_rung(config, ::sph::in_process);
}
