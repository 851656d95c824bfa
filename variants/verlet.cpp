// Verlet (after the report): NoState with per-particle neighbour lists kept across steps.
//
// Delta against NoState: the particles are re-sorted into boxes only when the lists are rebuilt, and the
// pair loops no longer search boxes. At a rebuild the boxes are R = h (1 + skin) wide (variants/lists/skin.hpp)
// and the half-shell traversal records, for every slot s, the slots t > s closer than R: a compact list
// (CSR: offsets per slot, one array of neighbours), each pair once. Density and force then walk the lists,
// evaluating each listed pair with the shared kernels exactly as NoState does (the pair test r2 < h2
// decides). The lists are rebuilt when the largest displacement since the build passes skin h / 2, which
// integrate measures as it moves the particles. Between rebuilds a particle stays in its slot, so frames
// and the check read the particles as NoState does.
//
// Why: NoState's half-shell searches 3 x 3 boxes, 9 h^2, for the neighbours within pi h^2 of a particle (sph_bench
// counts both: grid_candidates_per_particle, neighbours_per_particle), in short loops over boxes of about 1.7
// particles; a half list holds only the pairs within (1 + skin) h, walked in one tight loop. What it costs: a
// rebuild (sort and list search over boxes of side R, 1.69x the area of NoState's) every few steps, and 4 bytes per
// listed pair. The arithmetic of each pair is the starter's; a particle's sum runs in list order instead of box order,
// so it keeps the naive gate (its results are Naive's to rounding, not bit for bit).
//
// Expect: the pair loops about 2x faster than NoState's; the rebuild amortised over 5-10 steps.
// Measured: docs/limit.md's table (results/limit.csv, make sweep SWEEP=large), with its candidates and rebuilds
// per step beside NoState's.

#include <algorithm>
#include <utility>
#include <vector>

#include "common/simulation.hpp"
#include "variants/lists/skin.hpp"
#include "variants/ptrmath_build.hpp"

namespace sph {

template <class Real>
class Verlet final : public Simulation<Real> {
  using P = Particle<Real>;

 public:
  explicit Verlet(const RungConfig& config)
      : params_(config.params), skin_(config.params), grid_(static_cast<float>(skin_.box_side)) {}

  void load(const ParticleState<Real>& state) override {
    mass_ = state.mass;
    build_grid_ptrmath(grid_, state, current_, box_end_);
    build_lists();
  }

  // The grid in memory order, the positions at the last build and the displacement the skin rule has seen: resuming
  // builds the lists from those positions, the lists the uninterrupted run has.
  void save(SnapshotWriter& out) const override {
    out.put(mass_);
    save_grid(out, current_);
    std::vector<Real> built_at;  // x0, y0, x1, ...
    for (const auto& [x, y] : built_at_) built_at.push_back(x), built_at.push_back(y);
    out.put(built_at);
    out.put(largest_displacement2_);
  }
  void resume(SnapshotReader& in) override {
    in.get(mass_);
    resume_grid(in, current_);
    std::vector<Real> built_at;
    get_sized(in, built_at, 2 * current_.particles.size(), "the build positions");
    std::vector<P>& p = current_.particles;
    const std::vector<P> now = p;
    for (std::size_t s = 0; s < p.size(); ++s) p[s].x = built_at[2 * s], p[s].y = built_at[2 * s + 1];
    build_lists();
    p = now;
    in.get(largest_displacement2_);
  }

  void compute_forces(PhaseTimes& times) override {
    PhaseStopwatch watch(times);
    ++stats_.force_passes;
    rebuild_if_moved(watch);
    const KernelConstants<Real> K(mass_, params_);
    P* const p = current_.particles.data();
    const std::size_t n = current_.particles.size();
    for (std::size_t s = 0; s < n; ++s) p[s].rho = 0;
    for (std::size_t s = 0; s < n; ++s) {
      add_self_density(p[s].rho, K);
      for (std::uint32_t k = offsets_[s]; k < offsets_[s + 1]; ++k) {
        P& q = p[neighbours_[k]];
        Real rho_ij;
        if (density_contribution(p[s].x - q.x, p[s].y - q.y, K, rho_ij)) {
          p[s].rho += rho_ij;
          q.rho += rho_ij;
        }
      }
    }
    watch.lap(Phase::density);
    for (std::size_t s = 0; s < n; ++s) {
      p[s].ax = 0;
      p[s].ay = -K.gravity;
    }
    with_pair_terms(K.viscous, [&](auto terms) {
      for (std::size_t s = 0; s < n; ++s) {
        for (std::uint32_t k = offsets_[s]; k < offsets_[s + 1]; ++k) {
          P& q = p[neighbours_[k]];
          Real fx, fy;
          if (force_contribution(terms, p[s].x - q.x, p[s].y - q.y, p[s].vx - q.vx, p[s].vy - q.vy, p[s].rho, q.rho, K,
                                 fx, fy)) {
            p[s].ax += fx;
            p[s].ay += fy;
            q.ax -= fx;
            q.ay -= fy;
          }
        }
      }
    });
    watch.lap(Phase::force);
  }

  void integrate(bool first, double dt, PhaseTimes& times) override {
    PhaseStopwatch watch(times);
    double largest = largest_displacement2_;
    with_walls(params_.physics().walls, [&](auto walls) {
      for (std::size_t s = 0; s < current_.particles.size(); ++s) {
        P& p = current_.particles[s];
        integrate_particle(p, first, dt, walls);
        const double dx = double(p.x) - double(built_at_[s].first), dy = double(p.y) - double(built_at_[s].second);
        largest = std::max(largest, dx * dx + dy * dy);
      }
    });
    largest_displacement2_ = largest;
    watch.lap(Phase::integrate);
  }

  [[nodiscard]] std::optional<CheckFailure> check() const override {
    return check_grid(current_, params_.check_limits());  // limits once, not per particle
  }

  void store(ParticleState<Real>& out) const override { store_grid(current_, mass_, out); }

  void positions(std::vector<float>& xy) const override { grid_positions(current_, xy); }

  /// The listed pairs within h, rebuilding first exactly when compute_forces would.
  [[nodiscard]] std::vector<std::pair<std::uint32_t, std::uint32_t>> interacting_pairs() override {
    untimed([&](PhaseStopwatch& watch) { rebuild_if_moved(watch); });
    const Real h2 = static_cast<Real>(params_.h) * static_cast<Real>(params_.h);
    std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
    const P* p = current_.particles.data();
    for (std::size_t s = 0; s + 1 < offsets_.size(); ++s) {
      for (std::uint32_t k = offsets_[s]; k < offsets_[s + 1]; ++k) {
        const std::uint32_t t = neighbours_[k];
        const Real dx = p[s].x - p[t].x, dy = p[s].y - p[t].y;
        if (dx * dx + dy * dy < h2)
          out.emplace_back(std::min(current_.ids[s], current_.ids[t]), std::max(current_.ids[s], current_.ids[t]));
      }
    }
    return out;
  }

  [[nodiscard]] Counters counters() override {
    ListStats stats = stats_;
    stats.listed = neighbours_.size();
    stats.bytes = 2 * current_.particles.size() * (sizeof(P) + sizeof(std::uint32_t)) +
                  built_at_.size() * sizeof(built_at_[0]) + offsets_.size() * sizeof(std::uint32_t) +
                  neighbours_.capacity() * sizeof(std::uint32_t) + current_.box_start.size() * sizeof(std::uint32_t);
    stats.list_bytes = (offsets_.size() + neighbours_.capacity()) * sizeof(std::uint32_t);
    return stats.counters();
  }

 private:
  // The skin rule: re-sort into boxes and rebuild the lists once a particle has moved skin h / 2.
  void rebuild_if_moved(PhaseStopwatch& watch) {
    if (!skin_.needs_rebuild(largest_displacement2_)) return;
    reshuffle(grid_, current_, next_, box_end_);
    std::swap(current_, next_);
    watch.lap(Phase::bin);
    build_lists();
    watch.lap(Phase::lists);
  }

  // The half-shell over boxes of side R, recording for every slot the later slots closer than R.
  void build_lists() {
    const std::size_t n = current_.particles.size();
    const Real r2_list = static_cast<Real>(skin_.list_radius * skin_.list_radius);
    const P* p = current_.particles.data();
    const std::uint32_t* start = current_.box_start.data();
    offsets_.assign(n + 1, 0);
    neighbours_.clear();
    for (int c = 0; c < grid_.columns(); ++c) {
      for (int r = 0; r < grid_.rows(); ++r) {
        const std::size_t b = grid_.box_index(c, r);
        for (std::uint32_t s = start[b]; s < start[b + 1]; ++s) {
          auto consider = [&](std::uint32_t t) {
            const Real dx = p[s].x - p[t].x, dy = p[s].y - p[t].y;
            if (dx * dx + dy * dy < r2_list) neighbours_.push_back(t);
          };
          for (std::uint32_t t = s + 1; t < start[b + 1]; ++t) consider(t);
          for_each_higher_neighbour(grid_, c, r, [&](std::size_t q) {
            for (std::uint32_t t = start[q]; t < start[q + 1]; ++t) consider(t);
          });
          offsets_[s + 1] = static_cast<std::uint32_t>(neighbours_.size());
        }
      }
    }
    built_at_.resize(n);
    for (std::size_t s = 0; s < n; ++s) built_at_[s] = {p[s].x, p[s].y};
    largest_displacement2_ = 0;
    ++stats_.rebuilds;
  }

  Params params_;
  SkinRule skin_;
  GridGeometry grid_;  // boxes of side >= R
  Real mass_ = 1;
  ParticleGrid<P> current_, next_;
  std::vector<P*> box_end_;
  std::vector<std::uint32_t> offsets_;           // n + 1: slot s's list is neighbours_[offsets_[s] .. offsets_[s+1])
  std::vector<std::uint32_t> neighbours_;        // later slots closer than R at the last build
  std::vector<std::pair<Real, Real>> built_at_;  // each slot's position at the last build
  double largest_displacement2_ = 0;
  ListStats stats_;
};

}  // namespace sph

SPH_RUNG_FLOAT_AND_DOUBLE(verlet, sph::Verlet)
