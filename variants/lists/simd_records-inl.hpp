// The pieces of the list family's Highway kernels that more than one kernel file uses (variants/lists/
// simd_kernels.cpp for the starter's physics, variants/lists/wcsph_kernels.cpp for the second model): loading the
// lanes' neighbours' records, the groups' entry base, runs of groups in one stream, and scalar loads into lanes.
// Highway's per-target header: every kernel file re-includes it once per target (foreach_target.h), so the guard
// toggles with HWY_TARGET_TOGGLE instead of holding once.
#if defined(SPH_SIMD_RECORDS_INL_HPP) == defined(HWY_TARGET_TOGGLE)
#ifdef SPH_SIMD_RECORDS_INL_HPP
#undef SPH_SIMD_RECORDS_INL_HPP
#else
#define SPH_SIMD_RECORDS_INL_HPP
#endif

#include <cstddef>
#include <cstdint>

#include "hwy/highway.h"
#include "variants/lists/simd_kernels.hpp"

HWY_BEFORE_NAMESPACE();
namespace sph {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// The lanes' neighbours' (x, y, vx, vy), from the records that hold them together (records, 16 bytes
// a particle), without gather instructions: one 16-byte load per lane, then a 4 x 4 transpose inside each 128-bit
// block. On this machine a vector gather costs 0.41 ns per float fetched, a 16-byte load 0.31-0.33 ns per whole
// record of four (build/bin/sph_probe, results/limit_probe.json); the force pass fetched five floats per pair by
// gathers, and went from 175 to 91 us per step at 16,900 particles with records and rho_j by scalar loads
// (results/limit_ab/, docs/limit.md).
// Block b of vector q holds the record of lane 4 b + q, so the transpose leaves every field in lane order.
#if HWY_TARGET != HWY_SCALAR
// j: the lanes' entries of one column, slots or offsets from `records` (SellLists' wide or narrow stream).
// Stride: floats from one particle's record to the next (4: the starter's (x, y, vx, vy); the wcsph rungs' records
// are 8 wide, two blocks of four, each loaded with this function).
template <std::ptrdiff_t Stride, class D, class Index>
HWY_INLINE hn::Vec<D> RecordBlocks(D d, const float* HWY_RESTRICT records, const Index* HWY_RESTRICT j, std::size_t q) {
  if constexpr (hn::MaxLanes(d) == 4) {
    return hn::LoadU(d, records + Stride * static_cast<std::ptrdiff_t>(j[q]));
  } else {
    const hn::Half<D> half;
    constexpr std::size_t upper_lanes = hn::MaxLanes(d) / 2;  // the upper half's blocks hold lanes from here
    return hn::Combine(d, RecordBlocks<Stride>(half, records, j + upper_lanes, q),
                       RecordBlocks<Stride>(half, records, j, q));
  }
}
#endif

template <std::ptrdiff_t Stride = 4, class D, class Index>
HWY_INLINE void LoadRecords(D d, const float* HWY_RESTRICT records, const Index* HWY_RESTRICT j, hn::Vec<D>& x,
                            hn::Vec<D>& y, hn::Vec<D>& vx, hn::Vec<D>& vy) {
#if HWY_TARGET == HWY_SCALAR  // one lane: four loads
  const hn::RebindToSigned<D> di;
  hn::Vec<decltype(di)> entry;
  if constexpr (sizeof(Index) == sizeof(std::int32_t))
    entry = hn::LoadU(di, j);
  else
    entry = hn::PromoteTo(di, hn::LoadU(hn::Rebind<Index, decltype(di)>(), j));
  const auto base = hn::Mul(entry, hn::Set(di, static_cast<std::int32_t>(Stride)));
  x = hn::GatherIndex(d, records, base);
  y = hn::GatherIndex(d, records + 1, base);
  vx = hn::GatherIndex(d, records + 2, base);
  vy = hn::GatherIndex(d, records + 3, base);
#else
  const hn::Repartition<double, D> dd;
  const auto a = RecordBlocks<Stride>(d, records, j, 0), b = RecordBlocks<Stride>(d, records, j, 1);
  const auto c = RecordBlocks<Stride>(d, records, j, 2), e = RecordBlocks<Stride>(d, records, j, 3);
  // Per block: (x_a x_b y_a y_b), (x_c x_d y_c y_d), then the 64-bit halves paired across them.
  const auto ab_low = hn::BitCast(dd, hn::InterleaveLower(d, a, b)),
             cd_low = hn::BitCast(dd, hn::InterleaveLower(d, c, e));
  const auto ab_high = hn::BitCast(dd, hn::InterleaveUpper(d, a, b)),
             cd_high = hn::BitCast(dd, hn::InterleaveUpper(d, c, e));
  x = hn::BitCast(d, hn::InterleaveLower(dd, ab_low, cd_low));
  y = hn::BitCast(d, hn::InterleaveUpper(dd, ab_low, cd_low));
  vx = hn::BitCast(d, hn::InterleaveLower(dd, ab_high, cd_high));
  vy = hn::BitCast(d, hn::InterleaveUpper(dd, ab_high, cd_high));
#endif
}

// Where group g's entries count from: a narrow group's from its first slot, a wide group's from 0.
template <class Index>
HWY_INLINE std::size_t EntryBase(std::size_t g) {
  return sizeof(Index) == sizeof(std::int16_t) ? g * kSimdGroup : 0;
}

// Calls run(stream, ga, gb) for each maximal run [ga, gb) of groups in [g0, g1) stored in one stream (narrow or
// wide), so that a kernel's constants are set up once per run, not once per group.
template <class Run>
HWY_INLINE void ForEachRun(const SellLists& lists, std::size_t g0, std::size_t g1, const Run& run) {
  for (std::size_t ga = g0; ga < g1;) {
    std::size_t gb = ga + 1;
    while (gb < g1 && lists.group[gb].wide == lists.group[ga].wide) ++gb;
    if (lists.group[ga].wide)
      run(lists.wide.data(), ga, gb);
    else
      run(lists.narrow.data(), ga, gb);
    ga = gb;
  }
}

// values[j[l]] into lane l, without a gather or a store-and-reload: each value broadcast from memory (a plain load)
// and the lanes picked by a tree of blends on the lane number's bits, highest first (lane_bit[b]: lanes whose bit
// b is set). A buffer filled by scalar stores and reloaded as a vector stalls on store forwarding when the compiler
// keeps it in memory, which it did or did not depending on the code around it.
template <int Bit, std::size_t Lane = 0, class D, class Index>
HWY_INLINE hn::Vec<D> LoadScalars(D d, const float* HWY_RESTRICT values, const Index* HWY_RESTRICT j,
                                  const hn::Mask<D>* lane_bit) {
  if constexpr (Bit < 0) {
    return hn::Set(d, values[j[Lane]]);
  } else {
    return hn::IfThenElse(lane_bit[Bit], LoadScalars<Bit - 1, Lane | (std::size_t{1} << Bit)>(d, values, j, lane_bit),
                          LoadScalars<Bit - 1, Lane>(d, values, j, lane_bit));
  }
}
template <class D, class Index>
HWY_INLINE hn::Vec<D> LoadScalars(D d, const float* HWY_RESTRICT values, const Index* HWY_RESTRICT j,
                                  const hn::Mask<D>* lane_bit) {
  constexpr int top_bit = hn::MaxLanes(d) >= 16  ? 3
                          : hn::MaxLanes(d) >= 8 ? 2
                          : hn::MaxLanes(d) >= 4 ? 1
                          : hn::MaxLanes(d) >= 2 ? 0
                                                 : -1;
  return LoadScalars<top_bit>(d, values, j, lane_bit);
}
}  // namespace HWY_NAMESPACE
}  // namespace sph
HWY_AFTER_NAMESPACE();

#endif  // SPH_SIMD_RECORDS_INL_HPP
