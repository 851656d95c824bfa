// PadBox (report section VII-C): boxes, not particles, padded to cache-line boundaries.
//
// Delta against Static (PadBox is PadPart's alternative, not its successor): particles stay 36-byte
// particle_t records, contiguous within a box, but every box starts on a 64-byte boundary of one aligned
// buffer, found through a table of box head pointers (PaddedBoxLayout in variants/parallel_rung.hpp), so
// adjoining boxes owned by different threads never share a line (leapfrog has no barrier between columns).
// The cost the report names: the pointer table and the offset computation when rebinning, and pointer
// arithmetic that can no longer run across box boundaries.
//
// Report: no gain at 4225 particles, worse from 4 threads (Fig. 7); dropped in favour of PadPart.
// Expect: close to Static; the rebin is a little slower (two passes and a gather).

#include "variants/parallel_rung.hpp"

namespace sph {
template <class Real>
using PadBox = ParallelNoState<Real, PaddedBoxLayout<Particle<Real>>, StripedColumns>;
}  // namespace sph

SPH_RUNG_FLOAT_AND_DOUBLE(padbox, sph::PadBox)
