// BinnedLF (report section VI): leapfrog runs over the binned particles.
//
// Delta against PtrMath: after the forces, leapfrog and the walls update the particles where they are,
// in the grid, and only then is the whole grid copied back to the state vector, which the check and the
// frames still read. The integration arithmetic is the same per particle (variants/grids/particle.hpp); only its
// memory order changes, from the state's array passes to one pass over the box-sorted particle_t array.
// The report took this step to prepare parallelism: a thread can integrate the boxes it just computed.
//
// Report: expected no gain, measured a small one over PtrMath at large n, possibly better unrolling (Figs. 3-4).
// Expect: equal to PtrMath within noise: the integration is a small share of a step.
// Measured: docs/ladder.md's tables (results/sweep.csv, make sweep).

#include <vector>

#include "common/state_rung.hpp"
#include "variants/ptrmath_build.hpp"

namespace sph {

template <class Real>
class BinnedLF final : public StateVectorRung<Real> {
  using Base = StateVectorRung<Real>;
  using Base::s_;

 public:
  explicit BinnedLF(const RungConfig& config) : Base(config), grid_(config.params.grid_box_side()) {}

  void load(const ParticleState<Real>& state) override {
    Base::load(state);
    grid_ahead_ = false;
  }

  void compute_forces(PhaseTimes& times) override {
    PhaseStopwatch watch(times);
    build_grid_ptrmath(grid_, s_, g_, box_end_);
    watch.lap(Phase::bin);
    struct_grid_forces(grid_, g_, this->constants(), watch);
    grid_ahead_ = true;  // rho and a live in the grid until integrate copies back
  }

  void store(ParticleState<Real>& out) const override {
    out = s_;
    if (grid_ahead_) read_state_ptrmath(g_, out);
  }

  void integrate(bool first, double dt, PhaseTimes& times) override {
    PhaseStopwatch watch(times);
    with_walls(this->params_.physics().walls, [&](auto walls) {
      for (Particle<Real>& p : g_.particles) integrate_particle(p, first, dt, walls);
    });
    watch.lap(Phase::integrate);
    read_state_ptrmath(g_, s_);  // the check and the frames still read the state vector
    grid_ahead_ = false;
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
  bool grid_ahead_ = false;
};

}  // namespace sph

SPH_RUNG_FLOAT_AND_DOUBLE(binnedlf, sph::BinnedLF)
