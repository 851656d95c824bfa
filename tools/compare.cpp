// sph-compare: how far apart two SPHView01 runs of the same scene are, frame by frame (tools/lib/compare.hpp
// has the metrics). Everything that can be refused is checked before anything is written: the options,
// both files, the observables files, the CSV output path. Exit status 2 for any such refusal, as the
// simulator does for bad input.
#include "tools/lib/compare.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <new>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "common/params.hpp"
#include "common/sphview.hpp"
#include "tools/lib/run_parameters.hpp"

namespace {

constexpr const char* kProgram = "sph-compare";

std::string usage() {
  return R"(Usage: sph-compare [options] A.out B.out

Compares two SPHView01 files of the same scene (the same n), frame by frame, and reports how far apart
the runs are. Position differences are in units of the lattice spacing hh = (float)(h / 1.3), the
initial distance between neighbouring particles (h / R with --spacing-ratio R). If the files have different frame counts, the common
prefix is compared (with a warning).

Options:
  -s H, --h H              interaction radius the runs used (default: A.out.json's h, the run's sidecar,
                           else 0.05, the simulator's -s; 0 < H <= 1)
  --spacing-ratio R        h over the lattice spacing the runs used (default: the sidecar's, else 1.3)
  --dt-frame T             simulated seconds between frames, for the times printed (default: the
                           sidecar's dt x steps per frame, else 0.01 = 100 steps x 1e-4; T > 0)
                           A flag that disagrees with a sidecar wins, with a one-line warning; so do
                           two sidecars that disagree, and no sidecar with n not the default dam's.
  --horizon-threshold X    RMS difference, in spacings, past which the runs have diverged
                           (default 0.1; X >= 0)
  --observables-a FILE     A's observables CSV (written by the simulator's --observables FILE);
                           default A.out.obs.csv when that file exists
  --observables-b FILE     the same for B
  --frames                 also print one table line per frame
  --json                   print one JSON object instead of the text (non-finite numbers are null)
  --csv FILE               write the per-frame table as CSV to FILE (empty cells: no observables row)
  --strict                 refuse a file that ends in a partial frame (by default its whole frames are
                           compared, with a one-line warning: what a run killed while writing leaves)
  -h, --help               print this text and exit

Metrics, per frame:
  RMS      sqrt(mean over particles of |pA - pB|^2): the typical distance between a particle in A and
           the same particle in B.
  max      the largest |pA - pB| and its particle index: the worst particle, which shows a local
           divergence (a splash, a wall contact) that the RMS averages away.
  horizon  the first frame whose RMS exceeds the threshold: from there on the two runs are no longer
           the same trajectory, only the same flow ("never" if that does not happen).
  COM      centre of mass of each run (equal masses: the mean position); |COM_B - COM_A| says whether
           the bulk of the fluid still agrees when individual particles do not.
  x_max    the front, the largest x over particles; x_max_B - x_max_A (signed) says whether one run's
           surge runs ahead of the other's.
  mean y   the potential energy per unit mass and g computed from positions, PE / (n m g), of each run.
  KE, PE, rho  from the observables files when both runs have one: kinetic energy, potential energy
           and density statistics (mean, min, max, relative RMS) of each run.
  Relative differences are (B - A) / max(|A|, |B|), 0 when both are 0.

The files are read frame by frame, one frame of each in memory at a time, so runs of any length compare
in the memory of two frames and the per-frame metrics.

Exit status: 0 when compared; 2 for bad input, said in one line on stderr (a missing, unreadable or
non-SPHView01 file, a directory, a truncated header, a partial frame with no whole frame before it (or
any partial frame under --strict), a header whose particle count is 0, negative
as a signed int or too large for the file, different particle counts, no common frame, a missing or
malformed observables file, a bad option value); 1 when the output cannot be written.
)";
}

struct Options {
  sph::CompareSettings settings;
  sph::GivenRunParameters given;  // -s, --spacing-ratio, --dt-frame as given: they win over the runs' sidecars
  std::string path_a, path_b;
  std::optional<std::string> observables_a, observables_b;
  std::optional<std::string> csv;
  bool frames = false;
  bool json = false;
  bool strict = false;
  bool help = false;
};

Options parse_options(int argc, char** argv) {
  Options options;
  std::vector<std::string> positional;
  bool options_ended = false;
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (options_ended || arg.size() < 2 || arg[0] != '-') {
      positional.push_back(arg);
      continue;
    }
    if (arg == "--") {
      options_ended = true;
      continue;
    }
    // --name=value and -sVALUE are the same as --name value and -s VALUE, as in the simulator.
    std::string flag = arg;
    std::optional<std::string> attached;
    if (arg.rfind("--", 0) == 0) {
      if (const auto eq = arg.find('='); eq != std::string::npos) {
        flag = arg.substr(0, eq);
        attached = arg.substr(eq + 1);
      }
    } else if (arg.rfind("-s", 0) == 0 && arg.size() > 2) {
      flag = "-s";
      attached = arg.substr(2);
    }
    auto value = [&]() -> std::string {
      if (attached) return *attached;
      if (i + 1 >= argc) throw sph::BadInput(flag + " needs a value");
      return argv[++i];
    };
    auto no_value = [&] {
      if (attached) throw sph::BadInput(flag + " takes no value, got '" + *attached + "'");
    };
    auto path = [&]() {
      const std::string v = value();
      if (v.empty()) sph::refuse(flag, v, "a file path");
      return v;
    };

    if (flag == "-h" || flag == "--help") {
      no_value();
      options.help = true;
    } else if (flag == "-s" || flag == "--h") {
      const std::string v = value();
      const double h = sph::parse_real(flag, v);
      // The simulator stores h as a float and refuses h outside (0, 1]; the spacing must stay positive.
      if (!(h > 0 && h <= 1) || !(sph::spacing_for(h) > 0)) sph::refuse(flag, v, "0 < h <= 1");
      options.given.h = h;
    } else if (flag == "--spacing-ratio") {
      options.given.spacing_ratio = sph::parse_spacing_ratio(flag, value());
    } else if (flag == "--dt-frame") {
      const std::string v = value();
      const double dt = sph::parse_real(flag, v);
      if (!(dt > 0)) sph::refuse(flag, v, "seconds per frame > 0");
      options.given.dt_frame = dt;
    } else if (flag == "--horizon-threshold") {
      const std::string v = value();
      const double x = sph::parse_real(flag, v);
      if (!(x >= 0)) sph::refuse(flag, v, "a number of spacings >= 0");
      options.settings.horizon_threshold = x;
    } else if (flag == "--observables-a") {
      options.observables_a = path();
    } else if (flag == "--observables-b") {
      options.observables_b = path();
    } else if (flag == "--csv") {
      options.csv = path();
    } else if (flag == "--frames") {
      no_value();
      options.frames = true;
    } else if (flag == "--json") {
      no_value();
      options.json = true;
    } else if (flag == "--strict") {
      no_value();
      options.strict = true;
    } else {
      throw sph::BadInput("unknown option '" + arg + "'");
    }
  }
  if (options.help) return options;
  if (positional.size() != 2)
    throw sph::BadInput("expected two files, A.out and B.out; got " + std::to_string(positional.size()));
  options.path_a = positional[0];
  options.path_b = positional[1];
  return options;
}

// The observables file for a run: the one named on the command line (which must then exist), else
// RUN.obs.csv beside it when present, else none.
std::optional<sph::ObservablesTable> load_observables(const std::optional<std::string>& given, const std::string& run) {
  if (given) return sph::read_observables_csv(*given);
  const std::string beside = run + ".obs.csv";
  std::error_code ignored;
  if (std::filesystem::is_regular_file(beside, ignored)) return sph::read_observables_csv(beside);
  return std::nullopt;
}

void warn(const std::string& message) { std::cerr << kProgram << ": warning: " << message << "\n"; }

int run(int argc, char** argv) {
  Options options;
  try {
    options = parse_options(argc, argv);
  } catch (const sph::BadInput& e) {
    std::cerr << kProgram << ": error: " << e.what() << "\nRun '" << kProgram << " --help' for the options.\n";
    return 2;
  }
  if (options.help) {
    std::cout << usage();
    return 0;
  }

  sph::Comparison comparison;
  std::ofstream csv;
  try {
    // Both files stream, one frame of each in memory at a time: the memory is the per-frame metrics,
    // however long the runs are (read whole, two runs of 1e5 particles x 400 frames are 640 MB of coordinates). The
    // readers check both headers and sizes before the observables are read and any frame is compared.
    const auto partial = options.strict ? sph::PartialFrame::refuse : sph::PartialFrame::drop;
    sph::SphViewReader a(options.path_a, partial);
    sph::SphViewReader b(options.path_b, partial);
    for (const sph::SphViewReader* reader : {&a, &b})
      if (!reader->partial_frame_note().empty()) warn(reader->partial_frame_note());
    // h, the spacing ratio and the time between frames: the flags, else the runs' sidecars, else the defaults.
    std::vector<std::string> warnings;
    const sph::RunParameters run =
        sph::resolve_run_parameters({options.path_a, options.path_b}, a.n(), options.given, warnings);
    options.settings.h = run.h;
    options.settings.spacing_ratio = run.spacing_ratio;
    options.settings.dt_frame = run.dt_frame;
    const std::optional<sph::ObservablesTable> obs_a = load_observables(options.observables_a, options.path_a);
    const std::optional<sph::ObservablesTable> obs_b = load_observables(options.observables_b, options.path_b);
    comparison = sph::compare_runs(a, b, options.settings, obs_a ? &*obs_a : nullptr, obs_b ? &*obs_b : nullptr);
    for (const std::string& line : warnings) warn(line);  // once the files compare: a refusal stays one line
    comparison.path_a = options.path_a;
    comparison.path_b = options.path_b;

    if (comparison.frames_a != comparison.frames_b)
      warn("A has " + std::to_string(comparison.frames_a) + " frames, B has " + std::to_string(comparison.frames_b) +
           ": comparing the first " + std::to_string(comparison.frames_compared()));
    if (obs_a.has_value() != obs_b.has_value())
      warn(std::string("only ") + (obs_a ? "A" : "B") + " has an observables file (" +
           (obs_a ? obs_a->path : obs_b->path) + "): energies and densities are not compared");
    for (const sph::ObservablesTable* obs : {obs_a ? &*obs_a : nullptr, obs_b ? &*obs_b : nullptr}) {
      if (!obs || !obs_a || !obs_b) continue;
      std::size_t missing = 0;
      for (std::size_t f = 0; f < comparison.frames_compared(); ++f)
        if (f >= obs->frames() || !obs->present[f]) ++missing;
      if (missing > 0)
        warn(obs->path + " has no row for " + std::to_string(missing) + " of the " +
             std::to_string(comparison.frames_compared()) + " frames compared (null / empty there)");
      // The times in the observables file say which --dt-frame the run used; a mismatch makes every
      // printed time wrong, so say so. Frames 1 and 2, not 0 and 1: the simulator's frame 1 comes one
      // start step after 100 (t = 0.0101 by default), so only the spacing from frame 1 on is dt-frame.
      const std::optional<double> t1 = obs->value(1, "t"), t2 = obs->value(2, "t");
      if (t1 && t2) {
        const double expected = options.settings.dt_frame, seen = *t2 - *t1;
        if (!(std::fabs(seen - expected) <= 1e-6 * expected)) {
          std::ostringstream message;
          message << obs->path << " has frames " << seen << " s apart but --dt-frame is " << expected
                  << ": the times printed follow --dt-frame";
          warn(message.str());
        }
      }
    }

    if (options.csv) {
      csv.open(*options.csv);
      if (!csv) sph::refuse("--csv", *options.csv, "a file that can be written");
    }
  } catch (const sph::SphViewError& e) {
    std::cerr << kProgram << ": error: " << e.what() << "\n";
    return 2;
  } catch (const sph::CompareError& e) {
    std::cerr << kProgram << ": error: " << e.what() << " (A = " << options.path_a << ", B = " << options.path_b
              << ")\n";
    return 2;
  } catch (const sph::BadInput& e) {
    std::cerr << kProgram << ": error: " << e.what() << "\n";
    return 2;
  } catch (const std::bad_alloc&) {
    // The readers allocate nothing from a header before checking it against the file's size, so this is
    // a machine short of memory for the frames (two of them) or the observables, not a hostile header.
    std::cerr << kProgram << ": error: out of memory comparing " << options.path_a << " and " << options.path_b << "\n";
    return 1;
  } catch (const std::runtime_error& e) {  // a sidecar that is not one
    std::cerr << kProgram << ": error: " << e.what() << "\n";
    return 2;
  }

  if (csv.is_open()) {
    sph::write_comparison_csv(csv, comparison);
    csv.close();
    if (!csv) {
      std::cerr << kProgram << ": error: writing " << *options.csv << " failed\n";
      return 1;
    }
  }
  if (options.json)
    std::cout << sph::comparison_json(comparison) << "\n";
  else
    std::cout << sph::comparison_text(comparison, options.frames);
  std::cout.flush();
  return std::cout ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  // run() answers every refusal itself; this is the last line against anything else (a stream failure,
  // a logic error), so that the tool still says one line and exits rather than aborting.
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << kProgram << ": error: " << e.what() << "\n";
  } catch (...) {
    std::cerr << kProgram << ": error: an unknown exception\n";
  }
  return 1;
}
