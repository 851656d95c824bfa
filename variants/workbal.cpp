// WorkBal (after the report: section IX's "more advanced load balancing"): LoadBal balanced by work.
//
// Delta against LoadBal: partitionJobs splits the columns by their work in the half-shell traversal, not their
// particle count: within a box of n particles the pair loops test n (n - 1) / 2 pairs, and n times the particles
// of its higher neighbours, so a crowded column costs more than its share of particles says (column_work in
// variants/workbal.hpp: candidate pairs plus one per particle). The dam break crowds the left wall and the floor;
// LoadBal's equal particle counts give the crowded range more pairs. Same traversal, same bits as LoadBal (any
// partition is race-free, report VII-A).
//
// Expect: on 2 threads little (the two halves of the dam differ little in pairs per particle); at more threads,
// where a range is a few columns, the count and the work part ways (bench/balance.cpp measures the imbalance
// each partition would have at 2-64 threads from timed per-column costs).
// Measured: docs/ladder.md's WorkBal tables (results/balance.csv, results/balance_timed.csv, make bench-balance).

#include "variants/workbal.hpp"

#include "variants/padpart.hpp"
#include "variants/parallel_rung.hpp"

namespace sph {
template <class Real>
using WorkBal = ParallelNoState<Real, ContiguousLayout<PaddedParticle<Real>>, WorkBalancedColumnRanges>;
}  // namespace sph

SPH_RUNG_FLOAT_AND_DOUBLE(workbal, sph::WorkBal)
