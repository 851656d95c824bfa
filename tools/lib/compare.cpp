#include "tools/lib/compare.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "common/json.hpp"
#include "common/observables.hpp"
#include "common/scene.hpp"

namespace sph {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The observables sph-compare sets side by side, in the order they are printed.
const std::vector<std::string>& compared_observables() {
  static const std::vector<std::string> names = {"kinetic_energy", "potential_energy", "rho_mean",
                                                 "rho_min",        "rho_max",          "rho_rel_rms"};
  return names;
}

// The columns the simulator writes, all numbers: split from the header its writer uses, so that a column
// added there is checked here too.
const std::vector<std::string>& simulator_observable_columns() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    std::istringstream header(kObservablesHeader);
    for (std::string column; std::getline(header, column, ',');) out.push_back(column);
    return out;
  }();
  return names;
}

// %.*g of a double; the building block of every output format.
std::string format_g(double value, int precision) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", precision, value);
  return buffer;
}

// An empty CSV field for "no data" (a frame the observables file lacks), %.9g otherwise: a NaN that a
// run produced stays visible as nan, the way the simulator's own CSV writes it.
std::string csv_number(double value, bool available) { return available ? format_g(value, 9) : ""; }

std::string trim(const std::string& text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  const auto last = text.find_last_not_of(" \t");
  return text.substr(first, last - first + 1);
}

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) return fields;
    start = comma + 1;
  }
}

// The whole field must be a number. strtod also takes nan and inf, which a run that blew up writes, and
// an out-of-range value becomes inf or a denormal: still a number, so ERANGE is not a refusal here.
bool parse_field(const std::string& text, double& value) {
  if (text.empty()) return false;
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return end != text.c_str() && *end == '\0';
}

// NaN-propagating maximum: std::max and a plain > both let a NaN disappear depending on its position.
struct MaxAccumulator {
  double value = -std::numeric_limits<double>::infinity();
  bool nan = false;
  void add(double x) {
    if (std::isnan(x))
      nan = true;
    else if (x > value)
      value = x;
  }
  [[nodiscard]] double result() const { return nan ? kNaN : value; }
};

// The frames the summary quotes: early (1, 10), middle (50, 100) and the end, those that exist.
std::vector<std::size_t> summary_frames(std::size_t count) {
  std::vector<std::size_t> frames;
  for (const std::size_t f : {std::size_t{1}, std::size_t{10}, std::size_t{50}, std::size_t{100}})
    if (f < count) frames.push_back(f);
  if (count > 0 && (frames.empty() || frames.back() != count - 1)) frames.push_back(count - 1);
  return frames;
}

const ObservableSeries* find_series(const Comparison& c, const std::string& name) {
  for (const ObservableSeries& s : c.observables)
    if (s.name == name) return &s;
  return nullptr;
}

}  // namespace

double spacing_for(double h, double spacing_ratio) { return lattice_spacing(static_cast<float>(h), spacing_ratio); }

double relative_difference(double a, double b) {
  if (!std::isfinite(a) || !std::isfinite(b)) return kNaN;
  const double scale = std::max(std::fabs(a), std::fabs(b));
  return scale == 0 ? 0.0 : (b - a) / scale;
}

// ---- observables ---------------------------------------------------------------------------------------

std::optional<double> ObservablesTable::value(std::size_t frame, const std::string& column) const {
  if (frame >= rows.size() || !present[frame]) return std::nullopt;
  const auto it = std::find(columns.begin(), columns.end(), column);
  if (it == columns.end()) return std::nullopt;
  return rows[frame][static_cast<std::size_t>(it - columns.begin())];
}

ObservablesTable parse_observables_csv(std::istream& in, const std::string& name) {
  ObservablesTable obs;
  obs.path = name;
  std::string line;
  std::size_t line_number = 0;
  auto fail = [&](const std::string& what) -> CompareError {
    return CompareError(name + " line " + std::to_string(line_number) + ": " + what);
  };

  if (!std::getline(in, line)) throw CompareError(name + ": empty file (no header line)");
  ++line_number;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  obs.columns = split_fields(line);
  // A set, not a search of the columns before each one: a corrupt header of many thousand fields must not
  // take quadratic time to refuse.
  std::set<std::string> seen;
  for (std::size_t i = 0; i < obs.columns.size(); ++i) {
    if (obs.columns[i].empty()) throw fail("header column " + std::to_string(i + 1) + " has no name");
    if (!seen.insert(obs.columns[i]).second) throw fail("column '" + obs.columns[i] + "' appears twice in the header");
  }
  for (const std::string& required : required_observable_columns())
    if (std::find(obs.columns.begin(), obs.columns.end(), required) == obs.columns.end())
      throw fail("the header has no '" + required + "' column (is this an observables file?)");
  const std::size_t frame_column =
      static_cast<std::size_t>(std::find(obs.columns.begin(), obs.columns.end(), "frame") - obs.columns.begin());

  std::vector<bool> numeric(obs.columns.size());
  for (std::size_t i = 0; i < obs.columns.size(); ++i)
    numeric[i] = std::find(simulator_observable_columns().begin(), simulator_observable_columns().end(),
                           obs.columns[i]) != simulator_observable_columns().end();

  // A frame number this large would be a corrupt field, not a run: refuse it rather than allocate for it.
  constexpr double kMaxFrame = 1e7;
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (trim(line).empty()) continue;  // a blank line (say, at the end) carries no row
    const std::vector<std::string> fields = split_fields(line);
    if (fields.size() != obs.columns.size())
      throw fail(std::to_string(fields.size()) + " fields, the header has " + std::to_string(obs.columns.size()));
    std::vector<double> row(fields.size());
    for (std::size_t i = 0; i < fields.size(); ++i)
      if (!parse_field(fields[i], row[i])) {
        // A column of the simulator's must be a number; a column we do not know (a later addition, a
        // label) is carried as NaN rather than failing a file whose known columns are all fine.
        if (numeric[i])
          throw fail("field " + std::to_string(i + 1) + " (" + obs.columns[i] + ") is '" + fields[i] +
                     "', not a number");
        row[i] = kNaN;
      }
    const double frame = row[frame_column];
    if (!(frame >= 0 && frame <= kMaxFrame && frame == std::floor(frame)))
      throw fail("frame '" + fields[frame_column] + "' is not a frame number (a whole number >= 0)");
    const auto f = static_cast<std::size_t>(frame);
    if (f >= obs.rows.size()) {
      obs.rows.resize(f + 1);
      obs.present.resize(f + 1, false);
    }
    if (obs.present[f]) throw fail("a second row for frame " + std::to_string(f));
    obs.rows[f] = std::move(row);
    obs.present[f] = true;
  }
  if (in.bad()) throw CompareError(name + ": read error after line " + std::to_string(line_number));
  return obs;
}

ObservablesTable read_observables_csv(const std::string& path) {
  // A directory opens as an ifstream on Linux and would read as an empty file: say what it is instead.
  std::error_code error;
  if (std::filesystem::is_directory(path, error))
    throw CompareError(path + " is a directory, not an observables CSV file");
  std::ifstream in(path);
  if (!in) throw CompareError(path + ": cannot open observables file: " + std::strerror(errno));
  return parse_observables_csv(in, path);
}

// ---- metrics -------------------------------------------------------------------------------------------

FrameComparison compare_frame(const std::vector<float>& a, const std::vector<float>& b, double spacing) {
  if (a.size() != b.size() || a.size() % 2 != 0 || a.empty())
    throw std::logic_error("compare_frame: frames of different or odd length");
  const std::size_t n = a.size() / 2;
  FrameComparison fc;
  // Double accumulators: at n = 1e5 a float sum of squares would lose the small differences the tool is
  // there to find, and the sums of positions would lose the last digits of the centre of mass.
  double sum_d2 = 0, sum_ax = 0, sum_ay = 0, sum_bx = 0, sum_by = 0;
  double max_d2 = 0;
  std::size_t first_nonfinite = 0;
  MaxAccumulator front_a, front_b;
  for (std::size_t i = 0; i < n; ++i) {
    const double ax = a[2 * i], ay = a[2 * i + 1], bx = b[2 * i], by = b[2 * i + 1];
    const double dx = bx - ax, dy = by - ay;
    const double d2 = dx * dx + dy * dy;
    if (!std::isfinite(d2)) {
      if (fc.nonfinite++ == 0) first_nonfinite = i;
    } else {
      sum_d2 += d2;
      // squares compare like distances: one sqrt per frame instead of one per particle
      if (d2 > max_d2) {
        max_d2 = d2;
        fc.max_index = i;
      }
    }
    sum_ax += ax;
    sum_ay += ay;
    sum_bx += bx;
    sum_by += by;
    front_a.add(ax);
    front_b.add(bx);
  }
  const double count = static_cast<double>(n);
  if (fc.nonfinite > 0) {
    // One particle at NaN makes the runs incomparable in that frame: report it as such (null in JSON)
    // rather than an RMS over the particles that happen to be left.
    fc.rms = kNaN;
    fc.max = kNaN;
    fc.max_index = first_nonfinite;
  } else {
    fc.rms = std::sqrt(sum_d2 / count) / spacing;
    fc.max = std::sqrt(max_d2) / spacing;
  }
  fc.com_a_x = sum_ax / count;
  fc.com_a_y = sum_ay / count;
  fc.com_b_x = sum_bx / count;
  fc.com_b_y = sum_by / count;
  fc.com_diff = std::hypot(fc.com_b_x - fc.com_a_x, fc.com_b_y - fc.com_a_y) / spacing;
  fc.x_max_a = front_a.result();
  fc.x_max_b = front_b.result();
  fc.x_max_diff = (fc.x_max_b - fc.x_max_a) / spacing;
  fc.pe_pos_a = fc.com_a_y;
  fc.pe_pos_b = fc.com_b_y;
  fc.pe_pos_rel = relative_difference(fc.pe_pos_a, fc.pe_pos_b);
  return fc;
}

namespace {

// Everything both forms of compare_runs check and fill in before the first frame: the settings, the
// particle counts, the common prefix and the observables, which need only the frame count. A refusal
// therefore comes before any frame is read.
Comparison start_comparison(std::uint32_t n_a, std::uint32_t n_b, std::size_t frames_a, std::size_t frames_b,
                            const CompareSettings& settings, const ObservablesTable* observables_a,
                            const ObservablesTable* observables_b) {
  if (!(settings.h > 0) || !(spacing_for(settings.h, settings.spacing_ratio) > 0) || !(settings.dt_frame > 0) ||
      !(settings.horizon_threshold >= 0))
    throw CompareError("compare_runs: settings out of range (h > 0, dt_frame > 0, horizon_threshold >= 0)");
  if (n_a != n_b)
    throw CompareError("A has n=" + std::to_string(n_a) + " particles, B has n=" + std::to_string(n_b) +
                       ": not the same scene/h");
  if (n_a == 0) throw CompareError("the files have no particles (n = 0): nothing to compare");
  Comparison c;
  c.settings = settings;
  c.n = n_a;
  c.spacing = spacing_for(settings.h, settings.spacing_ratio);
  c.frames_a = frames_a;
  c.frames_b = frames_b;
  const std::size_t common = std::min(c.frames_a, c.frames_b);
  if (common == 0)
    throw CompareError("no frame to compare: A has " + std::to_string(c.frames_a) + " frames, B has " +
                       std::to_string(c.frames_b));
  c.frames.reserve(common);

  if (observables_a && observables_b) {
    for (const ObservablesTable* obs : {observables_a, observables_b}) {
      // An observables file with another particle count belongs to another run (a stale companion file):
      // comparing its energies would be comparing the wrong things.
      for (std::size_t f = 0; f < obs->frames(); ++f) {
        const std::optional<double> n = obs->value(f, "n");
        if (n && *n != static_cast<double>(c.n))
          throw CompareError(obs->path + ": frame " + std::to_string(f) + " has n = " + format_g(*n, 9) +
                             " but the SPHView files have n = " + std::to_string(c.n) + ": not the same run");
      }
    }
    c.observables_a = observables_a->path;
    c.observables_b = observables_b->path;
    for (const std::string& name : compared_observables()) {
      ObservableSeries series;
      series.name = name;
      for (std::size_t f = 0; f < common; ++f) {
        const std::optional<double> oa = observables_a->value(f, name);
        const std::optional<double> ob = observables_b->value(f, name);
        const double va = oa.value_or(kNaN), vb = ob.value_or(kNaN);
        series.present_a.push_back(oa.has_value());
        series.present_b.push_back(ob.has_value());
        series.a.push_back(va);
        series.b.push_back(vb);
        series.rel.push_back(relative_difference(va, vb));
      }
      c.observables.push_back(std::move(series));
    }
  }
  return c;
}

// The next frame of both runs: its metrics, and the horizon if this is where it falls.
void add_frame(Comparison& c, const std::vector<float>& a, const std::vector<float>& b) {
  c.frames.push_back(compare_frame(a, b, c.spacing));
  const double rms = c.frames.back().rms;
  // "not <= threshold" rather than "> threshold": a NaN RMS (a run blew up) is past the horizon too.
  if (!c.horizon && !(rms <= c.settings.horizon_threshold)) c.horizon = c.frames.size() - 1;
}

}  // namespace

Comparison compare_runs(const SphViewFile& a, const SphViewFile& b, const CompareSettings& settings,
                        const ObservablesTable* observables_a, const ObservablesTable* observables_b) {
  Comparison c = start_comparison(a.n, b.n, a.frames.size(), b.frames.size(), settings, observables_a, observables_b);
  const std::size_t common = std::min(c.frames_a, c.frames_b);
  for (std::size_t f = 0; f < common; ++f) add_frame(c, a.frames[f], b.frames[f]);
  return c;
}

Comparison compare_runs(SphViewReader& a, SphViewReader& b, const CompareSettings& settings,
                        const ObservablesTable* observables_a, const ObservablesTable* observables_b) {
  if (a.frames_read() != 0 || b.frames_read() != 0)
    throw std::logic_error("compare_runs: a reader has already been read from");
  Comparison c = start_comparison(a.n(), b.n(), a.frames(), b.frames(), settings, observables_a, observables_b);
  const std::size_t common = std::min(c.frames_a, c.frames_b);
  std::vector<float> frame_a, frame_b;  // the only frames held: one of each run
  for (std::size_t f = 0; f < common; ++f) {
    if (!a.next_frame(frame_a) || !b.next_frame(frame_b))
      throw std::logic_error("compare_runs: a reader ended before the frame count it reported");
    add_frame(c, frame_a, frame_b);
  }
  return c;
}

Extreme max_over_frames(const Comparison& c, double FrameComparison::*field, bool absolute) {
  Extreme e;
  for (std::size_t f = 0; f < c.frames.size(); ++f) {
    const double v = absolute ? std::fabs(c.frames[f].*field) : c.frames[f].*field;
    if (std::isnan(v)) return {kNaN, f};
    if (f == 0 || v > e.value) e = {v, f};
  }
  return e;
}

// ---- output --------------------------------------------------------------------------------------------

std::string comparison_text(const Comparison& c, bool per_frame_table) {
  std::ostringstream out;
  const std::size_t count = c.frames_compared();
  out << "sph-compare: A = " << c.path_a << ", B = " << c.path_b << "\n";
  out << "frames compared:  " << count;
  if (c.frames_a != c.frames_b)
    out << " (the common prefix: A has " << c.frames_a << " frames, B has " << c.frames_b << ")";
  out << ", t = 0 to " << format_g(c.time_of(count - 1), 6) << " s every " << format_g(c.settings.dt_frame, 6)
      << " s\n";
  out << "particles:        n = " << c.n << ", spacing hh = " << format_g(c.spacing, 9)
      << " m (h = " << format_g(c.settings.h, 9) << "); differences below are in spacings\n";
  out << "horizon:          ";
  if (c.horizon)
    out << "frame " << *c.horizon << ", t = " << format_g(c.time_of(*c.horizon), 6) << " s (first frame with RMS > "
        << format_g(c.settings.horizon_threshold, 6) << " spacing)\n";
  else
    out << "never (RMS <= " << format_g(c.settings.horizon_threshold, 6) << " spacing in every frame)\n";

  char line[160];
  out << "|pA - pB|:\n";
  std::snprintf(line, sizeof line, "  %6s %10s %12s %12s %9s\n", "frame", "t [s]", "RMS", "max", "particle");
  out << line;
  for (const std::size_t f : summary_frames(count)) {
    const FrameComparison& fc = c.frames[f];
    std::snprintf(line, sizeof line, "  %6zu %10.4g %12.4g %12.4g %9zu\n", f, c.time_of(f), fc.rms, fc.max,
                  fc.max_index);
    out << line;
  }
  const Extreme com = max_over_frames(c, &FrameComparison::com_diff, true);
  const Extreme front = max_over_frames(c, &FrameComparison::x_max_diff, true);
  out << "max |COM_B - COM_A|:      " << format_g(com.value, 6) << " spacings (frame " << com.frame << ")\n";
  out << "max |x_max_B - x_max_A|:  " << format_g(front.value, 6) << " spacings (frame " << front.frame << ")\n";

  const std::size_t last = count - 1;
  const FrameComparison& end = c.frames[last];
  out << "at frame " << last << ":\n";
  out << "  mean height (PE / (m g n)) A " << format_g(end.pe_pos_a, 9) << " m, B " << format_g(end.pe_pos_b, 9)
      << " m, relative difference " << format_g(end.pe_pos_rel, 4) << "\n";
  if (c.observables.empty()) {
    out << "  energies: no observables (give --observables-a and --observables-b, or put <A>.obs.csv next to <A>)\n";
  } else {
    for (const auto& [name, label] : {std::pair<const char*, const char*>{"kinetic_energy", "kinetic energy"},
                                      {"potential_energy", "potential energy"},
                                      {"rho_rel_rms", "rho_rel_rms"}}) {
      const ObservableSeries* s = find_series(c, name);
      out << "  " << label << ": A " << format_g(s->a[last], 9) << ", B " << format_g(s->b[last], 9)
          << ", relative difference " << format_g(s->rel[last], 4) << "\n";
    }
  }

  if (per_frame_table) {
    const bool obs = !c.observables.empty();
    out << "per frame (differences in spacings";
    out << (obs ? "; KE, PE, rho_mean: relative differences B vs A):\n" : "):\n");
    std::snprintf(line, sizeof line, "  %6s %10s %12s %12s %9s %12s %12s", "frame", "t [s]", "RMS", "max", "particle",
                  "|dCOM|", "dx_max");
    out << line;
    if (obs) {
      std::snprintf(line, sizeof line, " %12s %12s %12s", "KE rel", "PE rel", "rho_mean rel");
      out << line;
    }
    out << "\n";
    const ObservableSeries* ke = find_series(c, "kinetic_energy");
    const ObservableSeries* pe = find_series(c, "potential_energy");
    const ObservableSeries* rho = find_series(c, "rho_mean");
    for (std::size_t f = 0; f < count; ++f) {
      const FrameComparison& fc = c.frames[f];
      std::snprintf(line, sizeof line, "  %6zu %10.4g %12.4g %12.4g %9zu %12.4g %12.4g", f, c.time_of(f), fc.rms,
                    fc.max, fc.max_index, fc.com_diff, fc.x_max_diff);
      out << line;
      if (obs) {
        std::snprintf(line, sizeof line, " %12.4g %12.4g %12.4g", ke->rel[f], pe->rel[f], rho->rel[f]);
        out << line;
      }
      out << "\n";
    }
  }
  return out.str();
}

std::string comparison_json(const Comparison& c) {
  std::ostringstream out;
  const std::size_t count = c.frames_compared();
  auto array = [&](const std::string& key, auto&& value_of) {
    out << "," << json_string(key) << ":[";
    for (std::size_t f = 0; f < count; ++f) out << (f ? "," : "") << value_of(f);
    out << "]";
  };
  auto field = [&](double FrameComparison::*member) {
    return [&c, member](std::size_t f) { return json_number(c.frames[f].*member); };
  };
  const Extreme com = max_over_frames(c, &FrameComparison::com_diff, true);
  const Extreme front = max_over_frames(c, &FrameComparison::x_max_diff, true);
  const FrameComparison& end = c.frames[count - 1];

  out << "{\"a\":" << json_string(c.path_a) << ",\"b\":" << json_string(c.path_b) << ",\"n\":" << c.n
      << ",\"h\":" << json_number(c.settings.h) << ",\"spacing\":" << json_number(c.spacing)
      << ",\"dt_frame\":" << json_number(c.settings.dt_frame)
      << ",\"horizon_threshold\":" << json_number(c.settings.horizon_threshold) << ",\"frames_a\":" << c.frames_a
      << ",\"frames_b\":" << c.frames_b << ",\"frames_compared\":" << count;
  if (c.horizon)
    out << ",\"horizon_frame\":" << *c.horizon << ",\"horizon_t\":" << json_number(c.time_of(*c.horizon));
  else
    out << ",\"horizon_frame\":null,\"horizon_t\":null";
  out << ",\"final_rms\":" << json_number(end.rms) << ",\"final_max\":" << json_number(end.max)
      << ",\"max_com_diff\":" << json_number(com.value) << ",\"max_com_diff_frame\":" << com.frame
      << ",\"max_x_max_diff\":" << json_number(front.value) << ",\"max_x_max_diff_frame\":" << front.frame;
  if (c.observables.empty()) {
    out << ",\"observables_a\":null,\"observables_b\":null";
  } else {
    out << ",\"observables_a\":" << json_string(c.observables_a)
        << ",\"observables_b\":" << json_string(c.observables_b);
    for (const ObservableSeries& s : c.observables)
      out << ",\"final_" << s.name << "_a\":" << json_number(s.a[count - 1]) << ",\"final_" << s.name
          << "_b\":" << json_number(s.b[count - 1]) << ",\"final_" << s.name
          << "_rel\":" << json_number(s.rel[count - 1]);
  }

  out << ",\"per_frame\":{\"frame\":[";
  for (std::size_t f = 0; f < count; ++f) out << (f ? "," : "") << f;
  out << "]";
  array("t", [&](std::size_t f) { return json_number(c.time_of(f)); });
  array("rms", field(&FrameComparison::rms));
  array("max", field(&FrameComparison::max));
  array("max_index", [&](std::size_t f) { return std::to_string(c.frames[f].max_index); });
  array("nonfinite", [&](std::size_t f) { return std::to_string(c.frames[f].nonfinite); });
  array("com_a_x", field(&FrameComparison::com_a_x));
  array("com_a_y", field(&FrameComparison::com_a_y));
  array("com_b_x", field(&FrameComparison::com_b_x));
  array("com_b_y", field(&FrameComparison::com_b_y));
  array("com_diff", field(&FrameComparison::com_diff));
  array("x_max_a", field(&FrameComparison::x_max_a));
  array("x_max_b", field(&FrameComparison::x_max_b));
  array("x_max_diff", field(&FrameComparison::x_max_diff));
  array("pe_pos_a", field(&FrameComparison::pe_pos_a));
  array("pe_pos_b", field(&FrameComparison::pe_pos_b));
  array("pe_pos_rel", field(&FrameComparison::pe_pos_rel));
  for (const ObservableSeries& s : c.observables) {
    array(s.name + "_a", [&](std::size_t f) { return json_number(s.a[f]); });
    array(s.name + "_b", [&](std::size_t f) { return json_number(s.b[f]); });
    array(s.name + "_rel", [&](std::size_t f) { return json_number(s.rel[f]); });
  }
  out << "}}";
  return out.str();
}

void write_comparison_csv(std::ostream& out, const Comparison& c) {
  out << "frame,t,rms,max,max_index,nonfinite,com_a_x,com_a_y,com_b_x,com_b_y,com_diff,x_max_a,x_max_b,x_max_diff,"
         "pe_pos_a,pe_pos_b,pe_pos_rel";
  for (const ObservableSeries& s : c.observables) out << "," << s.name << "_a," << s.name << "_b," << s.name << "_rel";
  out << "\n";
  for (std::size_t f = 0; f < c.frames_compared(); ++f) {
    const FrameComparison& fc = c.frames[f];
    out << f << "," << format_g(c.time_of(f), 9);
    for (const double v : {fc.rms, fc.max}) out << "," << format_g(v, 9);
    out << "," << fc.max_index << "," << fc.nonfinite;
    for (const double v : {fc.com_a_x, fc.com_a_y, fc.com_b_x, fc.com_b_y, fc.com_diff, fc.x_max_a, fc.x_max_b,
                           fc.x_max_diff, fc.pe_pos_a, fc.pe_pos_b, fc.pe_pos_rel})
      out << "," << format_g(v, 9);
    for (const ObservableSeries& s : c.observables) {
      // The observables files may lack a frame (a run written with fewer rows): leave those cells empty.
      // A value that is there but NaN is written as nan, like any other value.
      const bool has_a = s.present_a[f], has_b = s.present_b[f];
      out << "," << csv_number(s.a[f], has_a) << "," << csv_number(s.b[f], has_b) << ","
          << csv_number(s.rel[f], has_a && has_b);
    }
    out << "\n";
  }
}

}  // namespace sph
