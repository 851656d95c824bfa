// The registry of rungs. The one list is variants/registry.cmake; CMake generates from it the catalogue
// below (linked into every executable, for --list) and the factory table (linked into the tests and the
// benchmark, which run every rung). Adding a rung is one line there plus its file.
#pragma once

#include <string>
#include <vector>

#include "simulation.hpp"
#include "validate.hpp"

namespace sph {

enum class RungKind { serial, parallel };

struct RungInfo {
  std::string ident;        // executable build/bin/sph-<ident>
  std::string report_name;  // the report's name, e.g. "SingleAlloc"
  RungKind kind;
  std::string parent;   // the rung this one changes ("" for Naive)
  std::string section;  // where the report describes it, or "ours"
  bool has_double;      // also built as sph-<ident>-f64
  Gate gate;            // how it is validated before timing (validate.hpp)
  std::string summary;  // its delta, one line
};

/// Every registered rung, in ladder order.
const std::vector<RungInfo>& rung_catalogue();

/// Looks a rung up by ident; throws std::out_of_range naming the known idents.
const RungInfo& find_rung(const std::string& ident);

/// A rung with its factories (only in binaries that link every rung: tests, benchmark).
struct RungEntry {
  const RungInfo* info;
  RungFactory<float> make_float;
  RungFactory<double> make_double;  // nullptr when the rung is float-only
};
const std::vector<RungEntry>& all_rungs();
/// The rungs of one physics model (gate_model of their gate), in ladder order: the suites written for the starter's
/// physics run rungs_of(Model::starter), so a rung of the other model is not judged by the wrong reference.
std::vector<RungEntry> rungs_of(Model model);
/// all_rungs() entry by ident; throws std::out_of_range naming the known idents.
const RungEntry& find_rung_entry(const std::string& ident);

/// Text for --list.
std::string format_catalogue();

}  // namespace sph
