// sph-reference (and sph-reference-f64): Naive's arithmetic bit for bit at O(n) cost, the accuracy
// reference at sizes where Naive's O(n^2) loops cannot be afforded.
//
// It is not a rung of the ladder (not in variants/registry.cmake, not timed): it is the state-vector
// rung of the starter with compute_forces replaced by common/reference.cpp, which evaluates every pair
// from the side Naive evaluates it and sums each particle's terms in Naive's order, using index-sorted
// neighbour lists. tests/test_reference.cpp asserts its output files equal sph-naive's and
// sph-naive-f64's byte for byte; `make accuracy` uses sph-reference-f64 where it would run sph-naive-f64.
#include "common/driver.hpp"
#include "common/reference.hpp"
#include "common/state_rung.hpp"

namespace sph {

template <class Real>
class ReferenceRung final : public StateVectorRung<Real> {
  using Base = StateVectorRung<Real>;

 public:
  explicit ReferenceRung(const RungConfig& config) : Base(config) {}

  void compute_forces(PhaseTimes& times) override {
    PhaseStopwatch watch(times);
    reference_forces(this->s_, this->params_);
    watch.lap(Phase::force);  // neighbour lists, densities and accelerations together
  }

  [[nodiscard]] std::vector<std::pair<std::uint32_t, std::uint32_t>> interacting_pairs() override {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
    const NeighbourLists lists = find_neighbours(this->s_, this->params_.h);
    for (std::uint32_t i = 0; i < this->s_.n; ++i)
      for (std::uint32_t k = lists.offsets[i]; k < lists.offsets[i + 1]; ++k)
        if (lists.neighbours[k] > i) pairs.emplace_back(i, lists.neighbours[k]);
    return pairs;
  }
};

std::unique_ptr<Simulation<SPH_REFERENCE_REAL>> make_reference(const RungConfig& config) {
  return std::make_unique<ReferenceRung<SPH_REFERENCE_REAL>>(config);
}

const RungInfo kReferenceInfo{"reference",
                              "Reference",
                              RungKind::serial,
                              "naive",
                              "-",
                              true,
                              Gate::naive,
                              "Naive's arithmetic bit for bit with O(n) neighbour lists (the accuracy reference)"};

}  // namespace sph

int main(int argc, char** argv) {
  return sph::run_driver<SPH_REFERENCE_REAL>(argc, argv, sph::kReferenceInfo, &sph::make_reference);
}
