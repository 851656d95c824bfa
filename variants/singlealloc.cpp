// SingleAlloc (report section V-A): the grid is allocated once, and binning is a single loop.
//
// Delta against Binned: instead of allocating every box anew each step, the grid is allocated once at
// start-up with room for all n particles in every box, so no box can overflow; and since a box's fill
// level is then just a counter, counting and assigning happen in one loop over the particles, which
// removes Binned's O(n * boxes) nested assignment. The state vector, the copies in and out, leapfrog on
// the state: all as Binned.
// Its cost, as the report says, is memory: boxes x n slots, which grows as n^2 (at h = 1e-2, 9801 boxes
// x 4225 particles x 40 bytes = 1.66 GB reserved). The slots are allocated without being touched, so only
// the pages particles reach become resident. Before allocating, the rung computes the reservation and
// refuses (exit 2, before any work) a size beyond kSingleAllocBudget; the sweep records it as skipped.
//
// Report: large speedups over Naive from removing allocations and the O(n * boxes) loop (Figs. 2-3).
// Expect: well ahead of Naive and Binned from n ~ 1000 on; its sparse, n-strided boxes are cache- and
// TLB-unfriendly, which Struct fixes.
// Measured: docs/ladder.md's tables (results/sweep.csv, make sweep).

#include <sstream>
#include <vector>

#include "common/memory.hpp"
#include "common/state_rung.hpp"
#include "variants/grids/soa_grid.hpp"

namespace sph {

/// Largest reservation SingleAlloc accepts: 4 GiB of address space (a sixth of this 24 GiB machine),
/// or half the physical memory where that is less. Reserved pages are mostly never touched, but the
/// budget keeps a size that would thrash or be killed from starting at all.
inline double single_alloc_budget_bytes() { return std::min(4.0 * (1 << 30), memory_budget_bytes()); }

template <class Real>
class SingleAlloc final : public StateVectorRung<Real> {
  using Base = StateVectorRung<Real>;
  using Base::s_;

 public:
  explicit SingleAlloc(const RungConfig& config) : Base(config), grid_(config.params.grid_box_side()) {
    refuse_if_over_budget(grid_.boxes(), config.n);
  }

  void load(const ParticleState<Real>& state) override {
    Base::load(state);
    refuse_if_over_budget(grid_.boxes(), state.n);  // tests may construct without knowing n
    if (boxes_.size() == grid_.boxes() && !boxes_.empty() && boxes_.front().capacity == state.n) return;
    boxes_.clear();
    boxes_.resize(grid_.boxes());
    for (SoaBox<Real>& box : boxes_) box.allocate(state.n);  // once, for the whole run (and kept across loads)
  }

  void compute_forces(PhaseTimes& times) override {
    PhaseStopwatch watch(times);
    build_grid();
    watch.lap(Phase::bin);
    soa_grid_forces(grid_, boxes_, this->constants(), watch);
    read_state_from_grid(boxes_, s_);
    watch.lap(Phase::bin);
  }

  [[nodiscard]] std::vector<std::pair<std::uint32_t, std::uint32_t>> interacting_pairs() override {
    build_grid();
    return collect_pairs(grid_, SoaBoxes<Real>{boxes_.data()}, this->h2());
  }

  /// Bytes the grid reserves for `boxes` boxes of `n` slots: an id and 9 reals per slot.
  static double reservation_bytes(std::size_t boxes, std::size_t n) {
    return static_cast<double>(boxes) * static_cast<double>(n) * (sizeof(std::uint32_t) + 9 * sizeof(Real));
  }

 private:
  static void refuse_if_over_budget(std::size_t boxes, std::size_t n) {
    const double bytes = reservation_bytes(boxes, n);
    if (bytes <= single_alloc_budget_bytes()) return;
    std::ostringstream msg;
    msg.precision(3);
    msg << "SingleAlloc reserves room for all " << n << " particles in each of its " << boxes
        << " boxes: " << bytes / (1 << 30) << " GiB, over its budget of " << single_alloc_budget_bytes() / (1 << 30)
        << " GiB; use a larger -s, or a later rung (struct onward use O(n) memory)";
    throw BadInput(msg.str());
  }

  // buildGrid: one pass, each particle appended to its box's next free slot.
  void build_grid() {
    for (SoaBox<Real>& box : boxes_) box.count = 0;
    for (std::size_t i = 0; i < s_.n; ++i) {
      SoaBox<Real>& box = boxes_[grid_.box_of(s_.x[2 * i], s_.x[2 * i + 1])];
      box.put(box.count++, s_, i);
    }
  }

  GridGeometry grid_;
  std::vector<SoaBox<Real>> boxes_;
};

}  // namespace sph

SPH_RUNG_FLOAT_AND_DOUBLE(singlealloc, sph::SingleAlloc)
