// The list family's Highway kernels (declared in variants/lists/simd_kernels.hpp): density, forces, the list build's
// vector test and the integrate-and-check pass. Over 400 lines in one file for a reason: Highway's per-target
// compilation, where foreach_target.h re-includes this file once per target, each time with HWY_NAMESPACE naming
// that target, and HWY_EXPORT / HWY_DYNAMIC_DISPATCH pick one at run time; every kernel exported must live in the
// file that is re-included.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "variants/lists/simd_kernels.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
// clang-format off: foreach_target.h must come before highway.h
#include "hwy/highway.h"
// clang-format on

#include <cmath>
#include <limits>

#include "common/integrate.hpp"
#include "variants/lists/simd_kernels.hpp"
#include "variants/lists/simd_records-inl.hpp"  // LoadRecords, EntryBase, ForEachRun, LoadScalars

HWY_BEFORE_NAMESPACE();
namespace sph {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Densities of groups [g0, g1), all in `stream`.
template <class Index>
HWY_INLINE void DensityRun(const SellLists& lists, const Index* HWY_RESTRICT stream, const float* HWY_RESTRICT records,
                           float* HWY_RESTRICT rho, std::size_t g0, std::size_t g1, const SimdConstants& K) {
  const hn::ScalableTag<float> d;
  const hn::RebindToSigned<decltype(d)> di;
  const std::size_t lanes = hn::Lanes(d);
  const auto h2 = hn::Set(d, K.h2);
  const auto scale = hn::Set(d, K.density_scale);
  const auto self = hn::Set(d, K.self_density);
  const auto zero = hn::Zero(d);
  for (std::size_t g = g0; g < g1; ++g) {
    const Index* column = stream + lists.group[g].start;
    const std::size_t width = lists.group[g].width;
    const float* neighbours = records + 4 * EntryBase<Index>(g);
    for (std::size_t lane = 0; lane < kSimdGroup; lane += lanes) {
      const std::size_t i = g * kSimdGroup + lane;
      hn::Vec<decltype(d)> xi, yi, vxi, vyi;  // the lanes' own records: contiguous, and soon read as neighbours'
      hn::LoadInterleaved4(d, records + 4 * i, xi, yi, vxi, vyi);
      const auto length = hn::LoadU(di, lists.length.data() + i);
      auto sum = zero;
      for (std::size_t k = 0; k < width; ++k) {
        const Index* j = column + k * kSimdGroup + lane;
        const auto listed = hn::RebindMask(d, hn::Lt(hn::Set(di, static_cast<std::int32_t>(k)), length));
        hn::Vec<decltype(d)> xj, yj, vxj, vyj;  // the velocities are loaded with the positions, and unused here
        LoadRecords(d, neighbours, j, xj, yj, vxj, vyj);
        const auto dx = hn::Sub(xi, xj);
        const auto dy = hn::Sub(yi, yj);
        const auto z = hn::Sub(h2, hn::MulAdd(dx, dx, hn::Mul(dy, dy)));
        const auto inside = hn::And(listed, hn::Gt(z, zero));
        sum = hn::Add(sum, hn::IfThenElseZero(inside, hn::Mul(hn::Mul(z, z), z)));
      }
      hn::StoreU(hn::MulAdd(scale, sum, self), d, rho + i);
    }
  }
}

void DensityGroups(const SellLists& lists, const float* HWY_RESTRICT records, float* HWY_RESTRICT rho, std::size_t g0,
                   std::size_t g1, const SimdConstants& K) {
  ForEachRun(lists, g0, g1, [&](const auto* stream, std::size_t ga, std::size_t gb) HWY_ATTR {
    DensityRun(lists, stream, records, rho, ga, gb, K);
  });
}

// Accelerations of groups [g0, g1), all in `stream`.
template <bool Viscous, class Index>
HWY_INLINE void ForceRun(const SellLists& lists, const Index* HWY_RESTRICT stream, const float* HWY_RESTRICT records,
                         const float* HWY_RESTRICT rho, float* HWY_RESTRICT ax, float* HWY_RESTRICT ay, std::size_t g0,
                         std::size_t g1, const SimdConstants& K) {
  const hn::ScalableTag<float> d;
  const hn::RebindToSigned<decltype(d)> di;
  const std::size_t lanes = hn::Lanes(d);
  const auto h2 = hn::Set(d, K.h2);
  const auto inv_h = hn::Set(d, K.inv_h);
  const auto h = hn::Set(d, 1.0f / K.inv_h);
  const auto one = hn::Set(d, 1.0f);
  const auto two = hn::Set(d, 2.0f);
  const auto half = hn::Set(d, 0.5f);
  const auto three_halves = hn::Set(d, 1.5f);
  const auto c0 = hn::Set(d, K.force_scale);
  const auto cp = hn::Set(d, K.pressure_scale);
  const auto cv = hn::Set(d, K.viscosity_scale);
  const auto rho2 = hn::Set(d, K.twice_rest_density);
  const auto gravity = hn::Set(d, -K.gravity);
  const auto zero = hn::Zero(d);
  hn::Mask<decltype(d)> lane_bit[4];
  for (int b = 0; b < 4; ++b)
    lane_bit[b] = hn::RebindMask(d, hn::Ne(hn::And(hn::Iota(di, 0), hn::Set(di, 1 << b)), hn::Zero(di)));
  for (std::size_t g = g0; g < g1; ++g) {
    const Index* column = stream + lists.group[g].start;
    const std::size_t width = lists.group[g].width;
    const float* neighbours = records + 4 * EntryBase<Index>(g);
    const float* neighbours_rho = rho + EntryBase<Index>(g);
    for (std::size_t lane = 0; lane < kSimdGroup; lane += lanes) {
      const std::size_t i = g * kSimdGroup + lane;
      hn::Vec<decltype(d)> xi, yi, vxi, vyi;
      hn::LoadInterleaved4(d, records + 4 * i, xi, yi, vxi, vyi);
      const auto rhoi = hn::LoadU(d, rho + i);
      const auto length = hn::LoadU(di, lists.length.data() + i);
      auto fx = zero, fy = zero;
      for (std::size_t k = 0; k < width; ++k) {
        const Index* j_at = column + k * kSimdGroup + lane;
        const auto listed = hn::RebindMask(d, hn::Lt(hn::Set(di, static_cast<std::int32_t>(k)), length));
        hn::Vec<decltype(d)> xj, yj, vxj, vyj;
        LoadRecords(d, neighbours, j_at, xj, yj, vxj, vyj);
        const auto dx = hn::Sub(xi, xj);
        const auto dy = hn::Sub(yi, yj);
        const auto r2 = hn::MulAdd(dx, dx, hn::Mul(dy, dy));
        const auto inside = hn::And(listed, hn::Lt(r2, h2));
        // rho_j by broadcast loads and blends (LoadScalars): cheaper here than a gather (development runs).
        const auto rhoj = LoadScalars(d, neighbours_rho, j_at, lane_bit);
        // 1 / r from the reciprocal square-root estimate and one Newton step (no square root, no division);
        // defined as 0 at r = 0, where the pressure term is zero (kernels.hpp) and q = 0.
        const auto estimate = hn::ApproximateReciprocalSqrt(r2);
        const auto refined =
            hn::Mul(estimate, hn::NegMulAdd(hn::Mul(half, r2), hn::Mul(estimate, estimate), three_halves));
        const auto inv_r = hn::IfThenElseZero(hn::Gt(r2, zero), refined);
        const auto q = hn::Mul(hn::Mul(r2, inv_r), inv_h);
        const auto u = hn::Sub(one, q);
        // 1 / (rho_i rho_j) likewise: the reciprocal estimate and one Newton step.
        const auto product = hn::Mul(rhoi, rhoj);
        const auto guess = hn::ApproximateReciprocal(product);
        const auto inv_product = hn::Mul(guess, hn::NegMulAdd(product, guess, two));
        const auto w0 = hn::Mul(hn::Mul(c0, u), inv_product);
        const auto pressure = hn::Mul(hn::Mul(w0, cp), hn::Sub(hn::Add(rhoi, rhoj), rho2));
        const auto wp = hn::IfThenElseZero(inside, hn::Mul(hn::Mul(pressure, u), hn::Mul(h, inv_r)));  // u / q
        if constexpr (Viscous) {
          const auto wv = hn::IfThenElseZero(inside, hn::Mul(w0, cv));
          const auto dvx = hn::Sub(vxi, vxj);
          const auto dvy = hn::Sub(vyi, vyj);
          fx = hn::Add(fx, hn::MulAdd(wp, dx, hn::Mul(wv, dvx)));
          fy = hn::Add(fy, hn::MulAdd(wp, dy, hn::Mul(wv, dvy)));
        } else {
          fx = hn::MulAdd(wp, dx, fx);
          fy = hn::MulAdd(wp, dy, fy);
        }
      }
      hn::StoreU(fx, d, ax + i);
      hn::StoreU(hn::Add(fy, gravity), d, ay + i);
    }
  }
}

template <bool Viscous>
void ForceGroupsT(const SellLists& lists, const float* HWY_RESTRICT records, const float* HWY_RESTRICT rho,
                  float* HWY_RESTRICT ax, float* HWY_RESTRICT ay, std::size_t g0, std::size_t g1,
                  const SimdConstants& K) {
  ForEachRun(lists, g0, g1, [&](const auto* stream, std::size_t ga, std::size_t gb) HWY_ATTR {
    ForceRun<Viscous>(lists, stream, records, rho, ax, ay, ga, gb, K);
  });
}

void ForceGroups(const SellLists& lists, const float* HWY_RESTRICT records, const float* HWY_RESTRICT rho,
                 float* HWY_RESTRICT ax, float* HWY_RESTRICT ay, std::size_t g0, std::size_t g1,
                 const SimdConstants& K) {
  if (K.viscous)
    ForceGroupsT<true>(lists, records, rho, ax, ay, g0, g1, K);
  else
    ForceGroupsT<false>(lists, records, rho, ax, ay, g0, g1, K);
}

std::size_t SelectNear(const CandidateRanges& c, const float* HWY_RESTRICT x, const float* HWY_RESTRICT y,
                       std::size_t size, std::size_t begin, std::size_t end, float r2_value, float* HWY_RESTRICT cx,
                       float* HWY_RESTRICT cy, std::uint32_t* HWY_RESTRICT slot, std::uint32_t* HWY_RESTRICT out,
                       std::size_t used, std::uint32_t* HWY_RESTRICT local_start, std::int32_t* HWY_RESTRICT length) {
  const hn::ScalableTag<float> d;
  const hn::RebindToUnsigned<decltype(d)> du;
  const std::size_t lanes = hn::Lanes(d);
  // The copy: a whole vector per range (a box holds a few particles; the lanes past the range are overwritten by
  // the next range or the padding), element by element only near the streams' end.
  std::size_t m = 0;
  for (int k = 0; k < c.boxes; ++k) {
    const std::uint32_t first = c.range[k][0], last = c.range[k][1];
    for (std::uint32_t t = first; t < last; t += static_cast<std::uint32_t>(lanes)) {
      const std::size_t at = m + (t - first);
      if (t + lanes <= size) {
        hn::StoreU(hn::LoadU(d, x + t), d, cx + at);
        hn::StoreU(hn::LoadU(d, y + t), d, cy + at);
        hn::StoreU(hn::Iota(du, t), du, slot + at);
      } else {
        for (std::uint32_t u = t; u < last; ++u) cx[at + u - t] = x[u], cy[at + u - t] = y[u], slot[at + u - t] = u;
      }
    }
    m += last - first;
  }
  // Padding to whole vectors, far outside the domain: no test keeps it.
  const auto far = hn::Set(d, 1e6f);
  hn::StoreU(far, d, cx + m);
  hn::StoreU(far, d, cy + m);
  hn::StoreU(hn::Zero(du), du, slot + m);
  const std::size_t count = (m + lanes - 1) / lanes * lanes;
  const auto r2 = hn::Set(d, r2_value);
  for (std::size_t s = begin; s < end; ++s) {
    local_start[s] = static_cast<std::uint32_t>(used);
    const auto xs = hn::Set(d, x[s]), ys = hn::Set(d, y[s]);
    const auto self = hn::Set(du, static_cast<std::uint32_t>(s));
    for (std::size_t k = 0; k < count; k += lanes) {
      const auto dx = hn::Sub(xs, hn::LoadU(d, cx + k));
      const auto dy = hn::Sub(ys, hn::LoadU(d, cy + k));
      const auto candidate = hn::LoadU(du, slot + k);
      // Mul, Mul, Add: no fused multiply-add, so each test rounds as the scalar build's does.
      const auto near =
          hn::And(hn::RebindMask(du, hn::Lt(hn::Add(hn::Mul(dx, dx), hn::Mul(dy, dy)), r2)), hn::Ne(candidate, self));
      // Compress in a register and store the whole vector (the memory form of compress is slow on some CPUs);
      // only the first CountTrue entries count, the rest are overwritten next.
      hn::StoreU(hn::Compress(candidate, near), du, out + used);
      used += hn::CountTrue(du, near);
    }
    length[s] = static_cast<std::int32_t>(used - local_start[s]);
  }
  return used;
}

// One particle as common/integrate.hpp integrates it, for the tail of a range and for checking lanes.
inline void integrate_one(const SoaStreams& s, std::size_t i, bool first, double dt, bool walls) {
  if (first) {
    leapfrog_start_component(s.x[i], s.vxh[i], s.vx[i], s.ax[i], dt);
    leapfrog_start_component(s.y[i], s.vyh[i], s.vy[i], s.ay[i], dt);
  } else {
    leapfrog_step_component(s.x[i], s.vxh[i], s.vx[i], s.ax[i], dt);
    leapfrog_step_component(s.y[i], s.vyh[i], s.vy[i], s.ay[i], dt);
  }
  if (walls) reflect_walls<float>({{&s.x[i], &s.y[i]}, {&s.vx[i], &s.vy[i]}, {&s.vxh[i], &s.vyh[i]}});
}

// One component's leapfrog over lanes of doubles: operands promoted exactly, each right-hand side computed
// in double and demoted (rounded to nearest) once, in the order of leapfrog_*_component.
template <class DD, class DF>
HWY_INLINE void LeapfrogLanes(DD dd, DF df, float* HWY_RESTRICT x, float* HWY_RESTRICT vh, float* HWY_RESTRICT v,
                              const float* HWY_RESTRICT a, bool first, double dt_value) {
  const auto dt = hn::Set(dd, dt_value);
  const auto two = hn::Set(dd, 2.0);
  const auto ad = hn::Mul(hn::PromoteTo(dd, hn::LoadU(df, a)), dt);  // a * dt
  if (first) {
    const auto vd = hn::PromoteTo(dd, hn::LoadU(df, v));
    const auto vh_new = hn::DemoteTo(df, hn::Add(vd, hn::Div(ad, two)));  // vh = v + a dt / 2
    hn::StoreU(hn::DemoteTo(df, hn::Add(vd, ad)), df, v);                 // v = v + a dt
    hn::StoreU(vh_new, df, vh);
    hn::StoreU(hn::DemoteTo(df, hn::Add(hn::PromoteTo(dd, hn::LoadU(df, x)), hn::Mul(hn::PromoteTo(dd, vh_new), dt))),
               df, x);  // x = x + vh dt
  } else {
    const auto vh_new = hn::DemoteTo(df, hn::Add(hn::PromoteTo(dd, hn::LoadU(df, vh)), ad));  // vh = vh + a dt
    const auto vh_d = hn::PromoteTo(dd, vh_new);
    hn::StoreU(vh_new, df, vh);
    hn::StoreU(hn::DemoteTo(df, hn::Add(vh_d, hn::Div(ad, two))), df, v);  // v = vh + a dt / 2
    hn::StoreU(hn::DemoteTo(df, hn::Add(hn::PromoteTo(dd, hn::LoadU(df, x)), hn::Mul(vh_d, dt))), df,
               x);  // x = x + vh dt
  }
}

IntegrateResult Integrate(const SoaStreams& s, std::size_t begin, std::size_t end, bool first, double dt, bool walls,
                          const FilterLimits& f) {
  const hn::ScalableTag<double> dd;
  const hn::Rebind<float, decltype(dd)> df;
  const std::size_t lanes = hn::Lanes(dd);
  const auto zero = hn::Zero(dd);
  const auto one = hn::Set(dd, 1.0);
  const auto lo = hn::Set(df, f.lo), hi = hn::Set(df, f.hi), speed2 = hn::Set(df, f.speed2_limit);
  const auto big = hn::Set(df, std::numeric_limits<float>::max());
  auto largest = hn::Zero(df);
  auto fine = hn::Eq(largest, largest);  // all true
  std::size_t i = begin;
  for (; i + lanes <= end; i += lanes) {
    LeapfrogLanes(dd, df, s.x + i, s.vxh + i, s.vx + i, s.ax + i, first, dt);
    LeapfrogLanes(dd, df, s.y + i, s.vyh + i, s.vy + i, s.ay + i, first, dt);
    if (walls) {
      const auto xd = hn::PromoteTo(dd, hn::LoadU(df, s.x + i)), yd = hn::PromoteTo(dd, hn::LoadU(df, s.y + i));
      const auto inside =
          hn::And(hn::And(hn::Ge(xd, zero), hn::Le(xd, one)), hn::And(hn::Ge(yd, zero), hn::Le(yd, one)));
      if (!hn::AllTrue(dd, inside)) {
        for (std::size_t k = i; k < i + lanes; ++k)
          reflect_walls<float>({{&s.x[k], &s.y[k]}, {&s.vx[k], &s.vy[k]}, {&s.vxh[k], &s.vyh[k]}});
      }
    }
    const auto x = hn::LoadU(df, s.x + i), y = hn::LoadU(df, s.y + i);
    const auto dx = hn::Sub(x, hn::LoadU(df, s.x0 + i)), dy = hn::Sub(y, hn::LoadU(df, s.y0 + i));
    const auto moved = hn::Add(hn::Mul(dx, dx), hn::Mul(dy, dy));
    largest = hn::IfThenElse(hn::Gt(moved, largest), moved, largest);
    const auto vx = hn::LoadU(df, s.vx + i), vy = hn::LoadU(df, s.vy + i);
    // The next force pass's neighbour records, written here while the fields are in registers (one pass over
    // the particles fewer than refreshing them before the density pass).
    if (s.records != nullptr) hn::StoreInterleaved4(x, y, vx, vy, df, s.records + 4 * i);
    auto ok = hn::And(hn::And(hn::Ge(x, lo), hn::Le(x, hi)), hn::And(hn::Ge(y, lo), hn::Le(y, hi)));
    ok = hn::And(ok, hn::Le(hn::Add(hn::Mul(vx, vx), hn::Mul(vy, vy)), speed2));
    ok = hn::And(
        ok, hn::And(hn::Le(hn::Abs(hn::LoadU(df, s.vxh + i)), big), hn::Le(hn::Abs(hn::LoadU(df, s.vyh + i)), big)));
    ok = hn::And(ok,
                 hn::And(hn::Le(hn::Abs(hn::LoadU(df, s.ax + i)), big), hn::Le(hn::Abs(hn::LoadU(df, s.ay + i)), big)));
    ok = hn::And(ok, hn::Le(hn::Abs(hn::LoadU(df, s.rho + i)), big));
    ok = hn::And(ok, hn::Eq(moved, moved));  // a NaN displacement is flagged too
    fine = hn::And(fine, ok);
  }
  IntegrateResult result;
  result.flagged = !hn::AllTrue(df, fine);
  alignas(64) float lane_max[64] = {};
  hn::StoreU(largest, df, lane_max);
  for (std::size_t k = 0; k < lanes; ++k)
    result.largest_displacement2 = std::max(result.largest_displacement2, lane_max[k]);
  for (; i < end; ++i) {  // the tail, one particle at a time
    integrate_one(s, i, first, dt, walls);
    if (s.records != nullptr) fill_records(s.x, s.y, s.vx, s.vy, i, i + 1, s.records);
    account_particle(s, i, f, result);
  }
  return result;
}

const char* TargetName() { return hwy::TargetName(HWY_TARGET); }

}  // namespace HWY_NAMESPACE
}  // namespace sph
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace sph {
HWY_EXPORT(DensityGroups);
HWY_EXPORT(ForceGroups);
HWY_EXPORT(TargetName);
HWY_EXPORT(Integrate);
HWY_EXPORT(SelectNear);

IntegrateResult simd_integrate(const SoaStreams& s, std::size_t begin, std::size_t end, bool first, double dt,
                               bool walls, const FilterLimits& filter) {
  return HWY_DYNAMIC_DISPATCH(Integrate)(s, begin, end, first, dt, walls, filter);
}

void simd_density(const SellLists& lists, const float* records, float* rho, std::size_t g0, std::size_t g1,
                  const SimdConstants& K) {
  HWY_DYNAMIC_DISPATCH(DensityGroups)(lists, records, rho, g0, g1, K);
}

void simd_forces(const SellLists& lists, const float* records, const float* rho, float* ax, float* ay, std::size_t g0,
                 std::size_t g1, const SimdConstants& K) {
  HWY_DYNAMIC_DISPATCH(ForceGroups)(lists, records, rho, ax, ay, g0, g1, K);
}

std::size_t simd_select_near(const CandidateRanges& c, const float* x, const float* y, std::size_t size,
                             std::size_t begin, std::size_t end, float r2, float* cx, float* cy, std::uint32_t* slot,
                             std::uint32_t* out, std::size_t used, std::uint32_t* local_start, std::int32_t* length) {
  return HWY_DYNAMIC_DISPATCH(SelectNear)(c, x, y, size, begin, end, r2, cx, cy, slot, out, used, local_start, length);
}

const char* simd_target_name() { return HWY_DYNAMIC_DISPATCH(TargetName)(); }
}  // namespace sph
#endif
