// PtrMath (report section V-B, Code Block 5): pointer arithmetic where nested indexing was.
//
// Delta against Struct: building the grid writes each particle through a pointer taken from a per-box
// end pointer and incremented (particle_t* dst = boxEnd[box]++), and reads the state through pointers
// that advance field by field (*(vh++)) (variants/ptrmath_build.hpp, which later rungs reuse), instead of re-evaluating
// boxes[boxEnd[box]] and x[2 * particle + d] for every field; the copy back walks the grid with an incremented pointer
// too. Single indexing elsewhere (the pair loops) is left to the compiler, as the report found it already optimises
// that ("we only implement pointer arithmetic on an as-needed basis").
//
// Report: "a consistent performance improvement over the Struct version" (Figs. 3-4).
// Expect: a small gain in the bin phase only; a modern compiler may already have hoisted Struct's
// repeated index arithmetic, in which case the two are equal within noise.
// Measured: docs/ladder.md's tables (results/sweep.csv, make sweep).

#include <vector>

#include "common/state_rung.hpp"
#include "variants/ptrmath_build.hpp"

namespace sph {

template <class Real>
class PtrMath final : public StateVectorRung<Real> {
  using Base = StateVectorRung<Real>;
  using Base::s_;

 public:
  explicit PtrMath(const RungConfig& config) : Base(config), grid_(config.params.grid_box_side()) {}

  void compute_forces(PhaseTimes& times) override {
    PhaseStopwatch watch(times);
    build_grid_ptrmath(grid_, s_, g_, box_end_);
    watch.lap(Phase::bin);
    struct_grid_forces(grid_, g_, this->constants(), watch);
    read_state_ptrmath(g_, s_);
    watch.lap(Phase::bin);
  }

  [[nodiscard]] std::vector<std::pair<std::uint32_t, std::uint32_t>> interacting_pairs() override {
    build_grid_ptrmath(grid_, s_, g_, box_end_);
    return collect_pairs(grid_, ContiguousBoxes<Particle<Real>>(g_), this->h2());
  }

 private:
  GridGeometry grid_;
  ParticleGrid<Particle<Real>> g_;
  std::vector<Particle<Real>*> box_end_;
};

}  // namespace sph

SPH_RUNG_FLOAT_AND_DOUBLE(ptrmath, sph::PtrMath)
