// Binned (report section IV, Code Block 2): the first O(n)-search rung, with all of its first-try costs.
//
// Delta against Naive: the density and acceleration loops no longer test all pairs. Every step builds
// a grid of boxes of side >= h + epsilon (common/grid.hpp), numbered column-major (Eq. 2), and each box
// meets only itself and its higher-index neighbours (Fig. 1, variants/grids/box_pairs.hpp). What the report's
// first version paid for, and so do we, every step:
//   - the grid is allocated anew with dynamic memory: every box is a small state of its own, with one
//     array per field sized to its particle count (about 6 allocations per box, 361 boxes at h = 0.05);
//   - particles are counted per box in one loop, then assigned in a nested loop, every box scanning
//     every particle: O(n * boxes), the cost SingleAlloc removes;
//   - the whole state is copied into the grid and back out (readStateFromGrid); leapfrog, walls and the
//     check still run on the unbinned state vector; the grid is freed at the end (clearGrid).
// Summation order differs from Naive's, so results agree to rounding, not bit for bit.
//
// Report: about 5x slower than Naive at the default 169 particles; omitted from its figures.
// Expect: slower than Naive at small n (allocation and the n * boxes assignment dominate), and the
// assignment keeps it O(n^2) overall, since boxes ~ 1/h^2 ~ n.
// Measured: docs/ladder.md's tables (results/sweep.csv, make sweep).

#include <vector>

#include "common/state_rung.hpp"
#include "variants/grids/soa_grid.hpp"

namespace sph {

template <class Real>
class Binned final : public StateVectorRung<Real> {
  using Base = StateVectorRung<Real>;
  using Base::s_;

 public:
  explicit Binned(const RungConfig& config) : Base(config), grid_(config.params.grid_box_side()) {}

  void compute_forces(PhaseTimes& times) override {
    PhaseStopwatch watch(times);
    std::vector<SoaBox<Real>> boxes = build_grid();
    watch.lap(Phase::bin);
    soa_grid_forces(grid_, boxes, this->constants(), watch);
    read_state_from_grid(boxes, s_);
    boxes.clear();  // clearGrid: every box's arrays and the grid itself are freed
    watch.lap(Phase::bin);
  }

  [[nodiscard]] std::vector<std::pair<std::uint32_t, std::uint32_t>> interacting_pairs() override {
    std::vector<SoaBox<Real>> boxes = build_grid();
    return collect_pairs(grid_, SoaBoxes<Real>{boxes.data()}, this->h2());
  }

 private:
  // buildGrid: count per box, allocate each box for its count, then assign with a nested loop.
  std::vector<SoaBox<Real>> build_grid() const {
    std::vector<SoaBox<Real>> boxes(grid_.boxes());
    std::vector<std::size_t> box_of(s_.n);
    for (std::size_t i = 0; i < s_.n; ++i) {
      box_of[i] = grid_.box_of(s_.x[2 * i], s_.x[2 * i + 1]);
      ++boxes[box_of[i]].count;
    }
    for (std::size_t b = 0; b < boxes.size(); ++b) {
      SoaBox<Real>& box = boxes[b];
      box.allocate(box.count);
      std::size_t k = 0;
      for (std::size_t i = 0; i < s_.n; ++i)
        if (box_of[i] == b) box.put(k++, s_, i);
    }
    return boxes;
  }

  GridGeometry grid_;
};

}  // namespace sph

SPH_RUNG_FLOAT_AND_DOUBLE(binned, sph::Binned)
