// Rows (after the report): SimdPar with its boxes numbered row by row instead of along a Z-order curve.
//
// Delta against SimdPar: one line, the box order (BoxOrder::rows, variants/lists/boxes.hpp). The rebuild sorts the
// particles box row by box row, left to right within a row, so the 3 x 3 boxes around a particle are three runs of
// consecutive slots one box row apart, and a pass over the sorted particles reads its neighbours' records from a
// window of about three box rows around it: in the dam in motion at 1.08e6 particles a box row (1.3 h) holds about
// 3,500 particles, so some 10,000 records, 170 KB (an estimate), which one core's L2 holds however many rows the
// domain has. Along the Z-order curve the window is
// small on average but every quadrant boundary the curve crosses puts neighbours far apart in memory, and at a
// million particles the records (17 MB) no longer fit a core's cache, so those reads go to memory. A group reaches
// about two box rows either way, so its entries fit 16 bits unless a box row holds over 16,000 particles. Kernels,
// lists per particle, threads and arithmetic are SimdPar's; the sums run in each list's order, which is the new slot
// order, so the bits differ from SimdPar's (the same f64 gate) and are again the same at any thread count.
//
// Expect: SimdPar's rate where the records fit the cache anyway (16,900 to 67,600 particles), and much faster
// pair passes at 270,400 and beyond. Cost: the window grows with the domain's width, so a domain a few times wider
// in particles would outgrow L2 again; a space-filling curve's locality has no such width.
// Measured: docs/limit.md's tables (results/limit.csv, make sweep SWEEP=large) and results/rows_ab/ (paired with
// SimdPar).

#include "variants/lists/list_rung.hpp"
#include "variants/lists/sell.hpp"
#include "variants/simdpar.hpp"

namespace sph {
using Rows = ListRung<SellTraversal<MemoryOrder>, Threads, BoxOrder::rows>;
}  // namespace sph

SPH_RUNG_FLOAT_TYPE(rows, sph::Rows)
