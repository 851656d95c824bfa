// The Verlet-list skin rule shared by the neighbour-list rungs (variants/verlet.cpp and the structure-of-arrays
// family, variants/lists/), and what they report of their lists.
//
// A list built at time t0 holds every pair closer than R = h (1 + skin). While no particle has moved more
// than skin h / 2 since t0, no pair can have come within h without being listed: by the triangle
// inequality, |r_ij(t)| >= |r_ij(t0)| - d_i - d_j >= R - skin h = h for an unlisted pair. So the lists are
// rebuilt only when the largest displacement since the build passes skin h / 2 (tests/test_lists.cpp
// drives particles toward each other at the largest speed the state check allows and compares every
// step with brute force).
//
// Rounding. Positions are float: the list test r2 < R2 and the displacement d = |x - x0| are each off by
// a few float ulps of 1.0 (6e-8 each). kListRadiusMargin (2e-6, the grid's kBoxEpsilon doubled) is added
// to R so that those can never turn "listed" into "missed"; it costs nothing measurable.
#pragma once

#include <cstddef>
#include <optional>

#include "common/params.hpp"
#include "common/simulation.hpp"

namespace sph {

inline constexpr double kListRadiusMargin = 2e-6;

struct SkinRule {
  double list_radius = 0;      // R = h (1 + skin) + margin: pairs closer than this are listed
  double trigger_squared = 0;  // (skin h / 2)^2: rebuild once a displacement squared exceeds it
  double box_side = 0;         // the list build's boxes: R x --box-scale (R at the default)

  explicit SkinRule(const Params& p)
      : list_radius(static_cast<double>(p.h) * (1.0 + static_cast<double>(p.skin)) + kListRadiusMargin),
        box_side(list_radius * static_cast<double>(p.box_scale)) {
    const double trigger = static_cast<double>(p.skin) * static_cast<double>(p.h) / 2;
    trigger_squared = trigger * trigger;
  }

  /// True when the lists may miss a pair: some particle moved more than skin h / 2 since they were built.
  [[nodiscard]] bool needs_rebuild(double largest_displacement_squared) const {
    return largest_displacement_squared > trigger_squared;
  }
};

/// What a neighbour-list rung reports of its traversal, as Simulation::counters (the benchmark records each
/// per point: entries and bytes per particle, rebuilds per step).
struct ListStats {
  std::size_t listed = 0;  // entries in the lists now (a half list holds each pair once, a full list twice)
  std::size_t slots = 0;   // entries the pair kernels walk: listed, plus sliced ELLPACK's padding (0: not reported)
  std::optional<std::size_t> wide_slots;  // of the slots, those in 32-bit columns (SIMD's wide groups), where reported
  long long rebuilds = 0;                 // list builds since construction (load included)
  long long force_passes = 0;             // compute_forces calls since construction
  std::size_t bytes = 0;                  // the rung's memory for particles, sort buffers and lists
  std::size_t list_bytes = 0;             // of which the lists and their build buffers

  [[nodiscard]] Counters counters() const {
    Counters c{{"listed", static_cast<double>(listed)},
               {"rebuilds_total", static_cast<double>(rebuilds)},
               {"force_passes_total", static_cast<double>(force_passes)},
               {"bytes", static_cast<double>(bytes)},
               {"list_bytes", static_cast<double>(list_bytes)}};
    if (slots > 0) c["slots"] = static_cast<double>(slots);
    if (wide_slots) c["wide_slots"] = static_cast<double>(*wide_slots);
    return c;
  }
};

}  // namespace sph
