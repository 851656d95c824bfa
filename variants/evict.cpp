// Evict (after the report: section IX's first idea, the "eviction queue"): NoState that re-grids only every
// K steps, with boxes wide enough that few particles leave theirs in between.
//
// Delta against NoState: boxes of side >= h (1 + M) + epsilon instead of h + epsilon (M = --evict-margin, a
// fraction of h; default 0.2), and the reshuffle (the counting sort) runs only every K steps (K =
// --evict-every, default 10). In between, particles keep their slots; one O(n) pass per step checks that
// each is still within M h / 2 of its box's rectangle, and moves one that is not to the end of its box's
// slots and onto an eviction list. The half-shell then runs over the particles still in their boxes, and
// every box also checks every particle on the list, as the report proposes; the list is checked against
// itself once. variants/evict.hpp has the argument that this misses no pair within h and counts each once
// (with the float rounding budget). The re-grid is every K steps whatever the list's length: the report's
// rule, kept; a re-grid triggered by the list's length would be the next variant to try.
//
// Report (section IX): "Instead of re-gridding every time step, we wait several time steps before doing so
// ... If we size our box dimensions to be large enough, the number of evicted particles is expected to be low
// ... A box, when updating, would ... also check all particles in the eviction queue." Proposed, not built.
//
// Expect: little, probably a loss on this workload. What it can save is the binning phase, a small share of
// NoState's step (the bin column of docs/ladder.md's BBox table), less the per-step eviction check. What it
// costs: wider boxes make the half-shell test (1 + M)^2 times the candidates (1.44x at M = 0.2), and the list
// check is O(list x n) per pair pass, as the report's design has every box check every evicted particle: each
// adds n pair tests, while the half-shell tests about 10 per particle (7 over h-boxes on the warm dam, sph_bench's
// grid_candidates_per_particle / 2, times 1.44), so a list of about ten particles doubles a step's pair tests at
// any n. Small M evicts more, large M tests more; no (K, M) is likely to beat NoState, and K = 1 is NoState with
// wider boxes (same pairs, more candidates). Results agree with NoState's to rounding (another summation order).
// Measured: docs/future.md's evict table, over the (K, M) plane (results/evict.csv, make bench-evict).

#include "variants/evict.hpp"

SPH_RUNG_FLOAT_AND_DOUBLE(evict, sph::EvictRung)
