// PadPart (report section VII-C): every particle padded to a whole cache line, against false sharing.
//
// Delta against Static: particle_t (36 bytes) becomes a 64-byte, 64-byte-aligned record, and the
// particle arrays are aligned to a cache line (PaddedParticle, variants/padpart.hpp). A write by
// one thread to a neighbouring column's particle then moves only that particle's line; no two particles
// share one. The cost: 78% more bytes per particle to move through the caches in every loop.
//
// Report: "relatively minor" gains over Static, never worse (Fig. 7); the base of the later rungs.
// Expect: about equal to Static on 2 cores; the extra memory traffic may show at large n.
// Measured: docs/ladder.md's tables (results/sweep.csv, make sweep).

#include "variants/padpart.hpp"

#include "variants/parallel_rung.hpp"

namespace sph {
template <class Real>
using PadPart = ParallelNoState<Real, ContiguousLayout<PaddedParticle<Real>>, StripedColumns>;
}  // namespace sph

SPH_RUNG_FLOAT_AND_DOUBLE(padpart, sph::PadPart)
