// Struct (report section V-A, Code Block 3): particles as one compact array of particle_t.
//
// Delta against SingleAlloc: the grid is no longer boxes x n slots of separate field arrays but a single
// array of n 36-byte particle_t records {rho, x, y, vxh, vyh, vx, vy, ax, ay}, grouped by box, with an
// array of per-box offsets saying where each box begins (variants/grids/struct_grid.hpp). Building it is a
// counting sort: a counting pass, a prefix sum, then an assignment pass that writes each field through
// nested indexing, boxes[boxEnd[box]].field = state[particle] (Code Block 4). Memory is O(n) again. The
// state vector, the copies in and out and leapfrog on the state remain.
//
// Report: "the data compaction provides a significant speedup boost for larger particle sizes" (Figs. 3-4):
// SingleAlloc's data had outgrown the caches.
// Expect: faster than SingleAlloc at every n, most at large n; and it runs at sizes SingleAlloc refuses.
// Measured: docs/ladder.md's tables (results/sweep.csv, make sweep).

#include <vector>

#include "common/state_rung.hpp"
#include "variants/grids/particle.hpp"
#include "variants/grids/struct_grid.hpp"

namespace sph {

template <class Real>
class Struct final : public StateVectorRung<Real> {
  using Base = StateVectorRung<Real>;
  using Base::s_;

 public:
  explicit Struct(const RungConfig& config) : Base(config), grid_(config.params.grid_box_side()) {}

  void compute_forces(PhaseTimes& times) override {
    PhaseStopwatch watch(times);
    build_grid();
    watch.lap(Phase::bin);
    struct_grid_forces(grid_, g_, this->constants(), watch);
    read_state_from_grid();
    watch.lap(Phase::bin);
  }

  [[nodiscard]] std::vector<std::pair<std::uint32_t, std::uint32_t>> interacting_pairs() override {
    build_grid();
    return collect_pairs(grid_, ContiguousBoxes<Particle<Real>>(g_), this->h2());
  }

 private:
  // buildGrid with nested indexing (Code Block 4).
  void build_grid() {
    const std::size_t n = s_.n;
    g_.resize(n, grid_.boxes());
    count_box_starts(
        grid_, n,
        [&](std::size_t i) {
          return std::pair{s_.x[2 * i], s_.x[2 * i + 1]};
        },
        g_.box_start);
    box_end_.assign(g_.box_start.begin(), g_.box_start.end() - 1);
    std::vector<Particle<Real>>& boxes = g_.particles;
    for (std::size_t particle = 0; particle < n; ++particle) {
      const int column = grid_.column_of(s_.x[2 * particle + 0]);
      const int row = grid_.row_of(s_.x[2 * particle + 1]);
      const std::size_t box = grid_.box_index(column, row);
      boxes[box_end_[box]].rho = s_.rho[particle];
      boxes[box_end_[box]].x = s_.x[(2 * particle) + 0];
      boxes[box_end_[box]].y = s_.x[(2 * particle) + 1];
      boxes[box_end_[box]].vxh = s_.vh[(2 * particle) + 0];
      boxes[box_end_[box]].vyh = s_.vh[(2 * particle) + 1];
      boxes[box_end_[box]].vx = s_.v[(2 * particle) + 0];
      boxes[box_end_[box]].vy = s_.v[(2 * particle) + 1];
      boxes[box_end_[box]].ax = s_.a[(2 * particle) + 0];
      boxes[box_end_[box]].ay = s_.a[(2 * particle) + 1];
      g_.ids[box_end_[box]] = static_cast<std::uint32_t>(particle);
      box_end_[box] += 1;
    }
  }

  // readStateFromGrid, indexed the same way.
  void read_state_from_grid() {
    for (std::size_t k = 0; k < s_.n; ++k) store_particle(g_.particles[k], s_, g_.ids[k]);
  }

  GridGeometry grid_;
  ParticleGrid<Particle<Real>> g_;
  std::vector<std::uint32_t> box_end_;
};

}  // namespace sph

SPH_RUNG_FLOAT_AND_DOUBLE(struct, sph::Struct)
