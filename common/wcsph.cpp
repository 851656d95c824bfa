#include "wcsph.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <utility>

#include "scene.hpp"

namespace sph {

double wcsph_water_height(Scene scene) {
  switch (scene) {
    case Scene::dam:
    case Scene::dam_mm:
      return 0.5;
    case Scene::still:
      return kStillDepth;
    case Scene::buchner:
      return kBuchnerDepth;
    case Scene::blob:
    case Scene::drop:
      return 0;
  }
  return 0;
}

double wcsph_sound_speed(const Params& p) {
  if (p.scene == Scene::blob) return kSoundSpeedFactor * kBlobStrainRate * 0.25;  // the drop's largest speed A R
  return kSoundSpeedFactor * std::sqrt(static_cast<double>(p.g) * wcsph_water_height(p.scene));
}

double wcsph_default_dt(const Params& p) {
  const double c0 = wcsph_sound_speed(p);
  return c0 > 0 ? kWcsphDefaultCourant * static_cast<double>(p.h) / c0 : 1e-4;
}

double wcsph_courant_number(const Params& p) {
  return wcsph_sound_speed(p) * static_cast<double>(p.dt) / static_cast<double>(p.h);
}

WcsphConstants wcsph_constants(const Params& p) {
  WcsphConstants c;
  const Physics physics = p.physics();
  c.h = p.h;
  c.dp = wcsph_spacing(p);
  c.rho0 = p.rho0;
  c.mass = c.rho0 * c.dp * c.dp;
  c.c0 = wcsph_sound_speed(p);
  c.B = c.c0 * c.c0 * c.rho0 / kTaitExponent;
  c.g = physics.gravity ? static_cast<double>(p.g) : 0.0;
  c.alpha = p.alpha;
  c.delta = p.delta;
  c.water_height = physics.gravity ? wcsph_water_height(p.scene) : 0.0;
  c.wall_layers = physics.walls ? wcsph_wall_layers(p) : 0;
  return c;
}

std::vector<double> wcsph_wall_positions(const Params& p) {
  std::vector<double> xy;
  if (!p.physics().walls) return xy;
  const double dp = wcsph_spacing(p);
  const int layers = wcsph_wall_layers(p);
  // The floor runs under the side walls to the corners; the side walls rise to the top of the box (the tank has
  // no lid: the starter's reflection at y = 1 stays as the safety net, counted). Along a wall the particles sit at
  // (i + 1/2) dp from the corner x = 0 (or y = 0), as the fluid does.
  const int along_x = static_cast<int>(std::floor(1 / dp + 0.5));
  for (int layer = 0; layer < layers; ++layer) {
    const double out = (layer + 0.5) * dp;
    for (int i = -layers; i < along_x + layers; ++i) {  // the floor, corners included
      const double x =
          i < 0 ? -(static_cast<double>(-i) - 0.5) * dp : (i < along_x ? (i + 0.5) * dp : 1 + (i - along_x + 0.5) * dp);
      xy.push_back(x), xy.push_back(-out);
    }
    for (int j = 0; j < along_x; ++j) {  // the side walls above the floor
      const double y = (j + 0.5) * dp;
      xy.push_back(-out), xy.push_back(y);
      xy.push_back(1 + out), xy.push_back(y);
    }
  }
  return xy;
}

namespace {

template <class F>
void for_each_fluid_site(const Params& p, F&& f) {
  const double dp = wcsph_spacing(p);
  const int sites = static_cast<int>(std::ceil(1 / dp));
  for (int i = 0; i < sites; ++i) {
    const double x = (i + 0.5) * dp;
    if (x >= 1) break;
    for (int j = 0; j < sites; ++j) {
      const double y = (j + 0.5) * dp;
      if (y >= 1) break;
      if (scene_contains(p.scene, x, y)) f(x, y);
    }
  }
}

}  // namespace

template <class Real>
ParticleState<Real> wcsph_initial_state(const Params& p) {
  const WcsphConstants c = wcsph_constants(p);
  std::vector<double> xy;
  for_each_fluid_site(p, [&](double x, double y) { xy.push_back(x), xy.push_back(y); });
  ParticleState<Real> s(xy.size() / 2);
  s.mass = static_cast<Real>(c.mass);
  if (p.perturb > 0) {  // the same displacement the starter's lattice gets, in this model's spacing
    std::mt19937_64 rng(p.seed);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (double& v : xy) v = std::clamp(v + p.perturb * c.dp * unit(rng), 0.0, 1.0);
  }
  for (std::size_t i = 0; i < s.n; ++i) {
    const double x = xy[2 * i], y = xy[2 * i + 1];
    s.x[2 * i] = static_cast<Real>(x);
    s.x[2 * i + 1] = static_cast<Real>(y);
    // Hydrostatic: the Tait density of rho0 g (H - y), so the column starts at rest in its own equilibrium.
    const double depth = std::max(0.0, c.water_height - y);
    s.rho[i] = static_cast<Real>(tait_density(c.rho0 * c.g * depth, c));
    if (p.scene == Scene::blob) {
      s.v[2 * i] = static_cast<Real>(kBlobStrainRate * (x - 0.5));
      s.v[2 * i + 1] = static_cast<Real>(-kBlobStrainRate * (y - 0.5));
    }
  }
  s.vh = s.v;
  return s;
}

namespace {

/// A uniform grid of square cells of side >= 2h over the box and its walls; particles beyond it are counted in its
/// edge cells (a monotone clamp, so two particles within 2h are always in the same or neighbouring cells).
class CellGrid {
 public:
  CellGrid(const WcsphConstants& c) {
    lo_ = -(c.wall_layers + 1) * c.dp;
    const double span = 1 - 2 * lo_;
    cells_ = std::max(1, static_cast<int>(std::floor(span / (2 * c.h * (1 + 1e-9)))));
    inv_side_ = cells_ / span;
  }

  template <class Real>
  void build(const Real* fluid_xy, std::size_t n, const Real* wall_xy, std::size_t walls) {
    const std::size_t total = n + walls;
    cell_.resize(total);
    start_.assign(static_cast<std::size_t>(cells_) * cells_ + 1, 0);
    auto xy = [&](std::size_t k, int d) {
      return static_cast<double>(k < n ? fluid_xy[2 * k + d] : wall_xy[2 * (k - n) + d]);
    };
    for (std::size_t k = 0; k < total; ++k) {
      cell_[k] = index(column(xy(k, 0)), column(xy(k, 1)));
      ++start_[cell_[k] + 1];
    }
    for (std::size_t b = 1; b < start_.size(); ++b) start_[b] += start_[b - 1];
    items_.resize(total);
    std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t k = 0; k < total; ++k) items_[fill[cell_[k]]++] = static_cast<std::uint32_t>(k);
  }

  /// Calls f(k) for every particle k (fluid 0..n-1, then walls n..) in the 3 x 3 cells around particle `of`, in a
  /// fixed order: cells row by row, each cell's particles in index order.
  template <class F>
  void for_neighbourhood(std::size_t of, F&& f) const {
    const int cx = static_cast<int>(cell_[of] % cells_), cy = static_cast<int>(cell_[of] / cells_);
    for (int y = std::max(0, cy - 1); y <= std::min(cells_ - 1, cy + 1); ++y)
      for (int x = std::max(0, cx - 1); x <= std::min(cells_ - 1, cx + 1); ++x) {
        const std::uint32_t b = index(x, y);
        for (std::uint32_t s = start_[b]; s < start_[b + 1]; ++s) f(items_[s]);
      }
  }

 private:
  [[nodiscard]] int column(double v) const {
    const double c = std::floor((v - lo_) * inv_side_);
    if (!(c > 0)) return 0;  // NaN too: the state check reports it after the step
    return c < cells_ - 1 ? static_cast<int>(c) : cells_ - 1;
  }
  [[nodiscard]] std::uint32_t index(int x, int y) const { return static_cast<std::uint32_t>(y * cells_ + x); }

  double lo_ = 0, inv_side_ = 1;
  int cells_ = 1;
  std::vector<std::uint32_t> cell_, start_, items_;
};

}  // namespace

namespace {

template <bool kScales, class Real>
void force_pass(const ParticleState<Real>& s, const std::vector<Real>& walls, const WcsphConstants& c,
                WcsphRates<Real>& out, PhaseStopwatch* watch) {
  auto lap = [watch](Phase phase) {
    if (watch) watch->lap(phase);
  };
  const std::size_t n = s.n, nw = walls.size() / 2;
  const WendlandC2<Real> kernel(c.h);
  const Real m = static_cast<Real>(c.mass);
  const Real g = static_cast<Real>(c.g);
  const Real rho0 = static_cast<Real>(c.rho0);
  const Real visc = static_cast<Real>(c.alpha * c.c0 * c.h);
  const Real eta2 = static_cast<Real>(kViscosityEta2 * c.h * c.h);
  const Real diffusion = static_cast<Real>(2 * c.delta * c.h * c.c0);
  const Real hydrostatic = static_cast<Real>(c.rho0 * c.g / (c.c0 * c.c0));
  const Real* x = s.x.data();
  const Real* v = s.v.data();
  const Real* rho = s.rho.data();
  const Real* wx = walls.data();

  CellGrid grid(c);
  grid.build(x, n, wx, nw);
  lap(Phase::bin);
  out.a.assign(2 * n, Real(0));
  out.drho.assign(n, Real(0));
  out.wall_p.assign(nw, Real(0));
  out.wall_rho.assign(nw, rho0);
  std::vector<Real> p(n);  // the equation of state, once per particle
  for (std::size_t i = 0; i < n; ++i) p[i] = static_cast<Real>(tait_pressure(rho[i], c));
  lap(Phase::density);

  // The walls: Adami et al.'s extrapolation, p_w = [sum_f p_f W + g sum_f rho_f (y_f - y_w) W] / sum_f W over the
  // fluid within 2h (the walls are at rest, so the wall's own acceleration drops out), clipped at zero like the
  // fluid's (the hydrostatic term can be negative where the fluid above the wall thins out).
#pragma omp parallel for schedule(static)
  for (std::size_t w = 0; w < nw; ++w) {
    Real sum_w = 0, sum_pw = 0, sum_head = 0;
    grid.for_neighbourhood(n + w, [&](std::uint32_t k) {
      if (k >= n) return;
      const Real dx = wx[2 * w] - x[2 * k], dy = wx[2 * w + 1] - x[2 * k + 1];
      const Real r2 = dx * dx + dy * dy;
      if (r2 >= kernel.support2) return;
      const Real wk = kernel.w(std::sqrt(r2));
      sum_w += wk;
      sum_pw += p[k] * wk;
      sum_head += rho[k] * (-dy) * wk;  // rho_f (y_f - y_w) W
    });
    if (sum_w > 0) {
      const Real pw = std::max(Real(0), (sum_pw + g * sum_head) / sum_w);
      out.wall_p[w] = pw;
      out.wall_rho[w] = static_cast<Real>(tait_density(pw, c));
    }
  }
  lap(Phase::walls);

  // The fluid: momentum, continuity and diffusion in one pass over each particle's neighbours.
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const Real xi = x[2 * i], yi = x[2 * i + 1], vxi = v[2 * i], vyi = v[2 * i + 1], rhoi = rho[i];
    const Real Pi = p[i] / (rhoi * rhoi);
    Real ax = 0, ay = 0, drho = 0;
    double a_scale = 0, drho_scale = 0;
    grid.for_neighbourhood(i, [&](std::uint32_t k) {
      if (k == i) return;
      const bool wall = k >= n;
      const std::size_t j = wall ? k - n : k;
      const Real dx = xi - (wall ? wx[2 * j] : x[2 * j]);
      const Real dy = yi - (wall ? wx[2 * j + 1] : x[2 * j + 1]);
      const Real r2 = dx * dx + dy * dy;
      if (r2 >= kernel.support2) return;
      const Real f = kernel.f(std::sqrt(r2));
      const Real rhoj = wall ? out.wall_rho[j] : rho[j];
      const Real pj = wall ? out.wall_p[j] : p[j];
      const Real dvx = vxi - (wall ? Real(0) : v[2 * j]);
      const Real dvy = vyi - (wall ? Real(0) : v[2 * j + 1]);
      const Real vr = dvx * dx + dvy * dy;
      Real coefficient = Pi + pj / (rhoj * rhoj);
      if (vr < 0 && !wall) coefficient -= visc * vr / ((r2 + eta2) * ((rhoi + rhoj) / 2));
      // grad_i W = -f r_ij: -m (...) grad_i W = m (...) f r_ij.
      ax += m * coefficient * f * dx;
      ay += m * coefficient * f * dy;
      drho -= m * f * vr;
      const Real diffused = wall ? Real(0) : diffusion * ((rhoj - rhoi) - hydrostatic * dy) * f * (m / rhoj);
      drho += diffused;
      if constexpr (kScales) {
        a_scale += std::fabs(double(m * coefficient * f)) * std::sqrt(double(r2));
        drho_scale += std::fabs(double(m * f * vr)) + std::fabs(double(diffused));
      }
    });
    if constexpr (kScales) {
      out.a_scale[i] = a_scale + double(g);
      out.drho_scale[i] = drho_scale;
    }
    out.a[2 * i] = ax;
    out.a[2 * i + 1] = ay - g;
    out.drho[i] = drho;
  }
  lap(Phase::force);
}

}  // namespace

template <class Real>
void wcsph_forces(const ParticleState<Real>& s, const std::vector<Real>& walls, const WcsphConstants& c,
                  WcsphRates<Real>& out, PhaseStopwatch* watch) {
  force_pass<false>(s, walls, c, out, watch);
}

void wcsph_forces_with_scales(const ParticleState<double>& s, const std::vector<double>& walls, const WcsphConstants& c,
                              WcsphRates<double>& out) {
  out.a_scale.assign(s.n, 0.0);
  out.drho_scale.assign(s.n, 0.0);
  force_pass<true>(s, walls, c, out, nullptr);
}

template <class Real>
std::vector<std::pair<std::uint32_t, std::uint32_t>> wcsph_pairs(const ParticleState<Real>& s,
                                                                 const WcsphConstants& c) {
  CellGrid grid(c);
  const Real* x = s.x.data();
  grid.build(x, s.n, x, 0);
  const Real support2 = static_cast<Real>(4 * c.h * c.h);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (std::size_t i = 0; i < s.n; ++i)
    grid.for_neighbourhood(i, [&](std::uint32_t j) {
      if (j <= i) return;
      const Real dx = x[2 * i] - x[2 * j], dy = x[2 * i + 1] - x[2 * j + 1];
      if (dx * dx + dy * dy < support2) pairs.emplace_back(static_cast<std::uint32_t>(i), j);
    });
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

template ParticleState<float> wcsph_initial_state<float>(const Params&);
template ParticleState<double> wcsph_initial_state<double>(const Params&);
template void wcsph_forces<float>(const ParticleState<float>&, const std::vector<float>&, const WcsphConstants&,
                                  WcsphRates<float>&, PhaseStopwatch*);
template void wcsph_forces<double>(const ParticleState<double>&, const std::vector<double>&, const WcsphConstants&,
                                   WcsphRates<double>&, PhaseStopwatch*);
template std::vector<std::pair<std::uint32_t, std::uint32_t>> wcsph_pairs<float>(const ParticleState<float>&,
                                                                                 const WcsphConstants&);
template std::vector<std::pair<std::uint32_t, std::uint32_t>> wcsph_pairs<double>(const ParticleState<double>&,
                                                                                  const WcsphConstants&);

}  // namespace sph
