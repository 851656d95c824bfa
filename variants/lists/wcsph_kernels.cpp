// The wcsph list rungs' fluid pass in Highway (declared in variants/lists/wcsph_kernels.hpp), compiled for every
// x86-64 target and dispatched at run time, as variants/lists/simd_kernels.cpp is.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "variants/lists/wcsph_kernels.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
// clang-format off: foreach_target.h must come before highway.h
#include "hwy/highway.h"
// clang-format on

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
    const float* neighbours = s.records + kStride * static_cast<std::ptrdiff_t>(EntryBase<Index>(g));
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
        LoadRecords<kStride>(d, neighbours, j, xj, yj, vxj, vyj);
        LoadRecords<kStride>(d, neighbours + 4, j, rhoj, pj, inv_rhoj, unused);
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

void simd_wcsph_fluid(const SellLists& lists, const WcsphFluidStreams& s, std::size_t g0, std::size_t g1,
                      const WcsphSimdConstants& K) {
  HWY_DYNAMIC_DISPATCH(FluidGroups)(lists, s, g0, g1, K);
}
}  // namespace sph
#endif
