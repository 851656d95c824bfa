// The wcsph list rungs' fluid pass in Highway (declared in variants/lists/wcsph_kernels.hpp), compiled for every
// x86-64 target and dispatched at run time, as variants/lists/simd_kernels.cpp is.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "variants/lists/wcsph_kernels.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
// clang-format off: foreach_target.h must come before highway.h
#include "hwy/highway.h"
// clang-format on

#include <algorithm>
#include <cmath>
#include <limits>

#include "variants/lists/simd_records-inl.hpp"  // LoadRecords, EntryBase, ForEachRun
#include "variants/lists/wcsph_kernels.hpp"

HWY_BEFORE_NAMESPACE();
namespace sph {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Groups [g0, g1), all in `stream` (narrow or wide).
template <class Index>
HWY_INLINE void FluidRun(const SellLists& lists, const Index* HWY_RESTRICT stream, const WcsphFluidStreams& s,
                         std::size_t g0, std::size_t g1, const WcsphSimdConstants& K) {
  const hn::ScalableTag<float> d;
  const hn::RebindToSigned<decltype(d)> di;
  const std::size_t lanes = hn::Lanes(d);
  constexpr auto kStride = static_cast<std::ptrdiff_t>(kWcsphRecordFloats);
  const auto support2 = hn::Set(d, K.support2);
  const auto inv_h = hn::Set(d, K.inv_h);
  const auto mass_f = hn::Set(d, K.mass_f);
  const auto viscosity = hn::Set(d, K.viscosity);
  const auto eta2 = hn::Set(d, K.eta2);
  const auto diffusion = hn::Set(d, K.diffusion);
  const auto hydrostatic = hn::Set(d, K.hydrostatic);
  const auto gravity = hn::Set(d, K.gravity);
  const auto one = hn::Set(d, 1.0f), two = hn::Set(d, 2.0f), half = hn::Set(d, 0.5f);
  const auto three_halves = hn::Set(d, 1.5f);
  const auto zero = hn::Zero(d);
  for (std::size_t g = g0; g < g1; ++g) {
    const Index* column = stream + lists.group[g].start;
    const std::size_t width = lists.group[g].width;
    const auto base = kStride * static_cast<std::ptrdiff_t>(EntryBase<Index>(g));
    const float* kinematic = s.kinematic + base;
    const float* state = s.state + base;
    for (std::size_t lane = 0; lane < kSimdGroup; lane += lanes) {
      const std::size_t i = g * kSimdGroup + lane;
      const auto xi = hn::LoadU(d, s.x + i), yi = hn::LoadU(d, s.y + i);
      const auto vxi = hn::LoadU(d, s.vx + i), vyi = hn::LoadU(d, s.vy + i);
      const auto rhoi = hn::LoadU(d, s.rho + i), pi = hn::LoadU(d, s.pressure_term + i);
      const auto length = hn::LoadU(di, lists.length.data() + i);
      auto fx = zero, fy = zero, drho = zero;
      for (std::size_t k = 0; k < width; ++k) {
        const Index* j = column + k * kSimdGroup + lane;
        const auto listed = hn::RebindMask(d, hn::Lt(hn::Set(di, static_cast<std::int32_t>(k)), length));
        hn::Vec<decltype(d)> xj, yj, vxj, vyj, rhoj, pj, inv_rhoj, unused;
        LoadRecords<kStride>(d, kinematic, j, xj, yj, vxj, vyj);
        LoadRecords<kStride>(d, state, j, rhoj, pj, inv_rhoj, unused);
        const auto dx = hn::Sub(xi, xj), dy = hn::Sub(yi, yj);
        const auto r2 = hn::MulAdd(dx, dx, hn::Mul(dy, dy));
        const auto inside = hn::And(listed, hn::Lt(r2, support2));
        // r = r2 / sqrt(r2): the estimate of 1 / sqrt(r2) and one Newton step; 0 at r2 = 0 (the particle's own slot,
        // which pads the list, is masked anyway).
        const auto estimate = hn::ApproximateReciprocalSqrt(r2);
        const auto refined =
            hn::Mul(estimate, hn::NegMulAdd(hn::Mul(half, r2), hn::Mul(estimate, estimate), three_halves));
        const auto r = hn::Mul(r2, hn::IfThenElseZero(hn::Gt(r2, zero), refined));
        const auto u = hn::NegMulAdd(half, hn::Mul(r, inv_h), one);  // 1 - q / 2
        const auto mf = hn::IfThenElseZero(inside, hn::Mul(mass_f, hn::Mul(hn::Mul(u, u), u)));
        const auto dvx = hn::Sub(vxi, vxj), dvy = hn::Sub(vyi, vyj);
        const auto vr = hn::MulAdd(dvx, dx, hn::Mul(dvy, dy));
        // Monaghan's viscosity on approaching pairs: -2 alpha c0 h vr / ((r2 + eta2) (rho_i + rho_j)).
        const auto denominator = hn::Mul(hn::Add(r2, eta2), hn::Add(rhoi, rhoj));
        const auto guess = hn::ApproximateReciprocal(denominator);
        const auto inv_denominator = hn::Mul(guess, hn::NegMulAdd(denominator, guess, two));
        const auto viscous = hn::IfThenElseZero(hn::Lt(vr, zero), hn::Mul(hn::Mul(viscosity, vr), inv_denominator));
        const auto coefficient = hn::Mul(mf, hn::Sub(hn::Add(pi, pj), viscous));
        fx = hn::MulAdd(coefficient, dx, fx);
        fy = hn::MulAdd(coefficient, dy, fy);
        // Continuity and diffusion: m f [2 delta h c0 ((rho_j - rho_i) - rho0 g dy / c0^2) / rho_j - v_ij . r_ij].
        const auto diffused =
            hn::Mul(hn::Mul(diffusion, hn::NegMulAdd(hydrostatic, dy, hn::Sub(rhoj, rhoi))), inv_rhoj);
        drho = hn::MulAdd(mf, hn::Sub(diffused, vr), drho);
      }
      hn::StoreU(fx, d, s.ax + i);
      hn::StoreU(hn::Sub(fy, gravity), d, s.ay + i);
      hn::StoreU(drho, d, s.drho + i);
    }
  }
}

void State(const float* HWY_RESTRICT x, const float* HWY_RESTRICT y, const float* HWY_RESTRICT vx,
           const float* HWY_RESTRICT vy, const float* HWY_RESTRICT rho, std::size_t begin, std::size_t end,
           float rho0_value, float B_value, float* HWY_RESTRICT pressure_term, float* HWY_RESTRICT kinematic,
           float* HWY_RESTRICT state) {
  const hn::ScalableTag<float> d;
  const auto rho0 = hn::Set(d, rho0_value), B = hn::Set(d, B_value);
  const auto inv_rho0 = hn::Set(d, static_cast<float>(1 / static_cast<double>(rho0_value)));
  const auto one = hn::Set(d, 1.0f), zero = hn::Zero(d);
  const auto c7 = hn::Set(d, 7.0f), c21 = hn::Set(d, 21.0f), c35 = hn::Set(d, 35.0f);
  for (std::size_t i = begin; i < end; i += hn::Lanes(d)) {
    const auto r = hn::LoadU(d, rho + i);
    // tait_pressure_float, unfused (Mul then Add, as the scalar code under -ffp-contract=off)
    const auto dr = hn::Mul(hn::Sub(r, rho0), inv_rho0);
    auto series = hn::Add(c7, dr);
    series = hn::Add(c21, hn::Mul(dr, series));
    series = hn::Add(c35, hn::Mul(dr, series));
    series = hn::Add(c35, hn::Mul(dr, series));
    series = hn::Add(c21, hn::Mul(dr, series));
    series = hn::Add(c7, hn::Mul(dr, series));
    const auto pressure = hn::IfThenElseZero(hn::Gt(dr, zero), hn::Mul(B, hn::Mul(dr, series)));
    const auto inv_rho = hn::Div(one, r);
    const auto term = hn::Mul(hn::Mul(pressure, inv_rho), inv_rho);
    hn::StoreU(term, d, pressure_term + i);
    hn::StoreInterleaved4(hn::LoadU(d, x + i), hn::LoadU(d, y + i), hn::LoadU(d, vx + i), hn::LoadU(d, vy + i), d,
                          kinematic + kWcsphRecordFloats * i);
    hn::StoreInterleaved4(r, term, inv_rho, zero, d, state + kWcsphRecordFloats * i);
  }
}

WcsphStepMaxima DensityStep(float* HWY_RESTRICT rho_half, float* HWY_RESTRICT rho, const float* HWY_RESTRICT drho,
                            const float* HWY_RESTRICT vx, const float* HWY_RESTRICT vy, const float* HWY_RESTRICT ax,
                            const float* HWY_RESTRICT ay, std::size_t begin, std::size_t end, double dt_value,
                            bool first) {
  const hn::ScalableTag<double> dd;
  const hn::Rebind<float, decltype(dd)> df;
  const std::size_t lanes = hn::Lanes(dd);
  const auto dt = hn::Set(dd, dt_value), two = hn::Set(dd, 2.0);
  const auto big = hn::Set(df, std::numeric_limits<float>::max());
  auto speed2 = hn::Zero(dd), acceleration2 = hn::Zero(dd);
  auto finite = hn::Eq(hn::Zero(df), hn::Zero(df));  // all true
  std::size_t i = begin;
  for (; i + lanes <= end; i += lanes) {
    const auto rate = hn::Mul(hn::PromoteTo(dd, hn::LoadU(df, drho + i)), dt);  // rate * dt
    const auto full = hn::PromoteTo(dd, hn::LoadU(df, rho + i));
    hn::Vec<decltype(df)> new_half, new_full;
    if (first) {  // half = full + rate dt / 2; full = full + rate dt
      new_half = hn::DemoteTo(df, hn::Add(full, hn::Div(rate, two)));
      new_full = hn::DemoteTo(df, hn::Add(full, rate));
    } else {  // half = half + rate dt; full = half + rate dt / 2
      new_half = hn::DemoteTo(df, hn::Add(hn::PromoteTo(dd, hn::LoadU(df, rho_half + i)), rate));
      new_full = hn::DemoteTo(df, hn::Add(hn::PromoteTo(dd, new_half), hn::Div(rate, two)));
    }
    hn::StoreU(new_half, df, rho_half + i);
    hn::StoreU(new_full, df, rho + i);
    finite = hn::And(finite, hn::Le(hn::Abs(new_full), big));
    const auto vxd = hn::PromoteTo(dd, hn::LoadU(df, vx + i)), vyd = hn::PromoteTo(dd, hn::LoadU(df, vy + i));
    const auto axd = hn::PromoteTo(dd, hn::LoadU(df, ax + i)), ayd = hn::PromoteTo(dd, hn::LoadU(df, ay + i));
    speed2 = hn::Max(speed2, hn::Add(hn::Mul(vxd, vxd), hn::Mul(vyd, vyd)));
    acceleration2 = hn::Max(acceleration2, hn::Add(hn::Mul(axd, axd), hn::Mul(ayd, ayd)));
  }
  WcsphStepMaxima m;
  m.speed2 = hn::GetLane(hn::MaxOfLanes(dd, speed2));
  m.acceleration2 = hn::GetLane(hn::MaxOfLanes(dd, acceleration2));
  m.flagged = !hn::AllTrue(df, finite);
  for (; i < end; ++i) {  // the tail, one particle at a time
    leapfrog_density(rho_half[i], rho[i], drho[i], dt_value, first);
    m.flagged = m.flagged || !(std::fabs(rho[i]) <= std::numeric_limits<float>::max());
    m.speed2 = std::max(m.speed2, double(vx[i]) * vx[i] + double(vy[i]) * vy[i]);
    m.acceleration2 = std::max(m.acceleration2, double(ax[i]) * ax[i] + double(ay[i]) * ay[i]);
  }
  return m;
}

void FluidGroups(const SellLists& lists, const WcsphFluidStreams& s, std::size_t g0, std::size_t g1,
                 const WcsphSimdConstants& K) {
  ForEachRun(lists, g0, g1, [&](const auto* stream, std::size_t ga, std::size_t gb) HWY_ATTR {
    FluidRun(lists, stream, s, ga, gb, K);
  });
}

}  // namespace HWY_NAMESPACE
}  // namespace sph
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace sph {
HWY_EXPORT(FluidGroups);
HWY_EXPORT(State);
HWY_EXPORT(DensityStep);

WcsphStepMaxima simd_wcsph_density_step(float* rho_half, float* rho, const float* drho, const float* vx,
                                        const float* vy, const float* ax, const float* ay, std::size_t begin,
                                        std::size_t end, double dt, bool first) {
  return HWY_DYNAMIC_DISPATCH(DensityStep)(rho_half, rho, drho, vx, vy, ax, ay, begin, end, dt, first);
}

void simd_wcsph_state(const float* x, const float* y, const float* vx, const float* vy, const float* rho,
                      std::size_t begin, std::size_t end, float rho0, float B, float* pressure_term, float* kinematic,
                      float* state) {
  HWY_DYNAMIC_DISPATCH(State)(x, y, vx, vy, rho, begin, end, rho0, B, pressure_term, kinematic, state);
}

void simd_wcsph_fluid(const SellLists& lists, const WcsphFluidStreams& s, std::size_t g0, std::size_t g1,
                      const WcsphSimdConstants& K) {
  HWY_DYNAMIC_DISPATCH(FluidGroups)(lists, s, g0, g1, K);
}
}  // namespace sph
#endif
