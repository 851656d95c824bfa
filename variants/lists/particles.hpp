// The list family's storage (variants/lists/): every field in its own float stream (structure of arrays), the
// original index of every slot, and the positions at the last list build. The streams are padded to a multiple of
// kSimdGroup with inert particles far outside the box (never listed), so that vector loads of a last, partial
// group stay inside them.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "common/check.hpp"
#include "common/snapshot.hpp"
#include "common/state.hpp"
#include "variants/lists/simd_kernels.hpp"

namespace sph {

/// The particles as nine float streams (plus ids and build positions), padded to whole groups. A rung that holds
/// copies of other processes' particles (the MPI rung's ghosts, variants/mpi.cpp) keeps them in a tail after the
/// padding: positions, velocities, densities and ids only, never listed or integrated themselves.
struct SoaParticles {
  std::size_t n = 0;       // the particles this process owns: slots [0, n)
  std::size_t ghosts = 0;  // the ghost tail: slots [padded(), padded() + ghosts)
  std::vector<float> x, y, vx, vy, vxh, vyh, ax, ay, rho;
  std::vector<std::uint32_t> ids;
  std::vector<float> x0, y0;  // positions at the last list build

  /// n rounded up to whole groups: where the ghost tail starts.
  [[nodiscard]] std::size_t padded() const { return (n + kSimdGroup - 1) / kSimdGroup * kSimdGroup; }
  /// Every slot the streams x, y, vx, vy, rho and ids hold: owned, padding and ghosts.
  [[nodiscard]] std::size_t local() const { return padded() + ghosts; }
  /// The streams one step hands the next (positions, velocities, half-step velocities), for passes that treat
  /// them alike (the sort's permutation).
  [[nodiscard]] std::array<std::vector<float>*, 6> carried() { return {&x, &y, &vx, &vy, &vxh, &vyh}; }
  /// The force pass's outputs: every force pass rewrites them (all n) before anything reads them.
  [[nodiscard]] std::array<std::vector<float>*, 3> force_outputs() { return {&rho, &ax, &ay}; }
  /// Every stream a particle's state lives in, for passes that move whole particles (the MPI rung's migration).
  [[nodiscard]] std::array<std::vector<float>*, 9> fields() { return {&x, &y, &vx, &vy, &vxh, &vyh, &ax, &ay, &rho}; }

  /// `count` particles, every value reset, no ghosts.
  void resize(std::size_t count, float rho0) {
    n = count;
    ghosts = 0;
    const std::size_t pad = padded();
    for (std::vector<float>* f : {&x, &y}) f->assign(pad, 4.0f);  // inert: far outside, never listed
    for (std::vector<float>* f : {&vx, &vy, &vxh, &vyh, &ax, &ay}) f->assign(pad, 0.0f);
    rho.assign(pad, rho0);
    ids.resize(count);
    x0.resize(count);
    y0.resize(count);
  }
  /// `count` particles keeping the values of the first ones (the rest to be written by the caller), the padding
  /// inert again, no ghosts.
  void resize_keeping(std::size_t count, float rho0) {
    n = count;
    ghosts = 0;
    const std::size_t pad = padded();
    for (std::vector<float>* f : {&x, &y}) f->resize(pad), std::fill(f->begin() + count, f->end(), 4.0f);
    for (std::vector<float>* f : {&vx, &vy, &vxh, &vyh, &ax, &ay})
      f->resize(pad), std::fill(f->begin() + count, f->end(), 0.0f);
    rho.resize(pad), std::fill(rho.begin() + count, rho.end(), rho0);
    ids.resize(pad), std::fill(ids.begin() + count, ids.end(), kNoParticle);
    x0.resize(count);
    y0.resize(count);
  }
  /// Room for `count` ghosts after the padding (their x, y, vx, vy, rho and ids; the caller writes them).
  void resize_ghosts(std::size_t count) {
    ghosts = count;
    for (std::vector<float>* f : {&x, &y, &vx, &vy, &rho}) f->resize(local());
    ids.resize(local());
    std::fill(ids.begin() + static_cast<std::ptrdiff_t>(n), ids.begin() + static_cast<std::ptrdiff_t>(padded()),
              kNoParticle);
  }

  /// The id of a padding slot: no particle's.
  static constexpr std::uint32_t kNoParticle = 0xffffffffu;
};

/// Copies particle i of a state (original order) into slot s, with its id.
inline void load_particle(SoaParticles& p, std::size_t s, const ParticleState<float>& state, std::size_t i) {
  p.ids[s] = static_cast<std::uint32_t>(i);
  p.x[s] = state.x[2 * i], p.y[s] = state.x[2 * i + 1];
  p.vx[s] = state.v[2 * i], p.vy[s] = state.v[2 * i + 1];
  p.vxh[s] = state.vh[2 * i], p.vyh[s] = state.vh[2 * i + 1];
  p.ax[s] = state.a[2 * i], p.ay[s] = state.a[2 * i + 1];
  p.rho[s] = state.rho[i];
}

/// The owned particles [0, p.n) into a state in original order (every field but the density rate).
inline void store_particles(const SoaParticles& p, ParticleState<float>& out) {
  out.resize(p.n);
  for (std::size_t s = 0; s < p.n; ++s) {
    const std::uint32_t i = p.ids[s];
    out.x[2 * i] = p.x[s], out.x[2 * i + 1] = p.y[s];
    out.v[2 * i] = p.vx[s], out.v[2 * i + 1] = p.vy[s];
    out.vh[2 * i] = p.vxh[s], out.vh[2 * i + 1] = p.vyh[s];
    out.a[2 * i] = p.ax[s], out.a[2 * i + 1] = p.ay[s];
    out.rho[i] = p.rho[s];
  }
}

/// The owned particles as they lie in memory, with their positions at the last list build, for a checkpoint: what a
/// list rung needs to rebuild the very lists it has (ResumedBuild) and go on in the same order.
inline void save_particles(SnapshotWriter& out, const SoaParticles& p) {
  out.put(static_cast<std::uint64_t>(p.n));
  for (const std::vector<float>* f : {&p.x, &p.y, &p.vx, &p.vy, &p.vxh, &p.vyh, &p.ax, &p.ay, &p.rho, &p.x0, &p.y0})
    out.put_span(f->data(), p.n);
  out.put_span(p.ids.data(), p.n);
}

/// Reads save_particles' into p (resized to n, the padding inert), in the same slots.
inline void resume_particles(SnapshotReader& in, SoaParticles& p, float rho0) {
  std::uint64_t n = 0;
  in.get(n);
  p.resize(n, rho0);
  std::vector<float> values;
  auto owned = [&](std::vector<float>& f) {
    get_sized(in, values, n, "a particle field");
    std::copy(values.begin(), values.end(), f.begin());
  };
  for (std::vector<float>* f : {&p.x, &p.y, &p.vx, &p.vy, &p.vxh, &p.vyh, &p.ax, &p.ay, &p.rho, &p.x0, &p.y0})
    owned(*f);
  get_sized(in, p.ids, n, "the particles' ids");
}

/// Runs a list rung's rebuild with every particle back at its last build's position, then puts the positions back:
/// the particles already lie in that build's box order, so its stable sort leaves them where they are and the lists
/// come out as they were built (a restart).
template <class Rebuild>
void rebuild_as_last_built(SoaParticles& p, Rebuild&& rebuild) {
  std::vector<float> x(p.x.begin(), p.x.begin() + p.n), y(p.y.begin(), p.y.begin() + p.n);
  std::copy(p.x0.begin(), p.x0.end(), p.x.begin());
  std::copy(p.y0.begin(), p.y0.end(), p.y.begin());
  rebuild();
  std::copy(x.begin(), x.end(), p.x.begin());
  std::copy(y.begin(), y.end(), p.y.begin());
}

/// The owned particles' positions in original order (a frame of the output file).
inline void store_positions(const SoaParticles& p, std::vector<float>& xy) {
  xy.resize(2 * p.n);
  for (std::size_t s = 0; s < p.n; ++s) xy[2 * p.ids[s]] = p.x[s], xy[2 * p.ids[s] + 1] = p.y[s];
}

/// The state check's failure with the smallest original index among the particles [0, p.n) (those the filter flags,
/// when one is given), as a rung that checks in original order reports it, whatever order the slots are in.
inline std::optional<CheckFailure> first_failure(const SoaParticles& p, const CheckLimits& limits,
                                                 const FilterLimits* filter = nullptr) {
  std::optional<CheckFailure> first;
  for (std::size_t i = 0; i < p.n; ++i) {
    if (first && p.ids[i] > first->particle) continue;
    if (filter && filter->surely_fine(p.x[i], p.y[i], p.vx[i], p.vy[i], p.vxh[i], p.vyh[i], p.ax[i], p.ay[i], p.rho[i]))
      continue;
    if (auto failure = check_particle(p.ids[i], p.x[i], p.y[i], p.vx[i], p.vy[i], p.vxh[i], p.vyh[i], p.ax[i], p.ay[i],
                                      p.rho[i], limits))
      first = std::move(failure);
  }
  return first;
}

}  // namespace sph
