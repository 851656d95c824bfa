#include "registry.hpp"

#include <sstream>
#include <stdexcept>

namespace sph {

const RungInfo& find_rung(const std::string& ident) {
  std::string known;
  for (const RungInfo& info : rung_catalogue()) {
    if (info.ident == ident) return info;
    known += " " + info.ident;
  }
  throw std::out_of_range("unknown rung '" + ident + "'; registered:" + known);
}

std::string format_catalogue() {
  std::ostringstream out;
  out << "# ident\treport name\tkind\tparent\tsection\tprecisions\tgate\tsummary\n";
  for (const RungInfo& r : rung_catalogue()) {
    out << r.ident << '\t' << r.report_name << '\t' << (r.kind == RungKind::serial ? "serial" : "parallel") << '\t'
        << (r.parent.empty() ? "-" : r.parent) << '\t' << r.section << '\t' << (r.has_double ? "float,double" : "float")
        << '\t' << gate_name(r.gate) << '\t' << r.summary << '\n';
  }
  return out.str();
}

}  // namespace sph
