// IdOrder (after the report): SimdPar with every neighbour list sorted by the neighbours' original indices.
//
// Delta against SimdPar: after the rebuild's candidate pass, each particle's run of neighbours is sorted by
// original index (ByIdentity, variants/idorder.hpp) before the sliced-ELLPACK layout. A lane's
// density and force sums then add the same terms in the same order however the particles are arranged in
// memory, so a rung that holds them in another order (the MPI rung's slabs, variants/mpi.cpp) can give the same
// bits: this rung is its single-process twin. The rounding is SimdPar's, in another summation order, so it is
// validated by the same f64 gate.
//
// Expect: the sort costs a few per cent of a rebuild (runs of about 6-12 entries at the default skin), and the
// walk of a list is no longer in memory order, so the pair passes gather a little less locally.
// Measured: docs/mpi.md (results/mpi.csv, make sweep-mpi), where it is the MPI rung's one-process baseline.

#include "variants/idorder.hpp"

#include "variants/lists/list_rung.hpp"
#include "variants/lists/sell.hpp"
#include "variants/simdpar.hpp"

namespace sph {
using IdOrder = ListRung<SellTraversal<ByIdentity>, Threads>;
}  // namespace sph

SPH_RUNG_FLOAT_TYPE(idorder, sph::IdOrder)
