// sph-compare: the metrics on hand-built frames whose answers are known, the observables reader, and the
// executable's refusals (exit 2 and a reason, before any output) and output formats.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>

#include "common/sidecar.hpp"
#include "common/sphview.hpp"
#include "support.hpp"
#include "tools/lib/compare.hpp"

namespace sph::test {
namespace {

const double kSpacing = spacing_for(0.05);  // the tool's default -s

// side x side particles on the lattice, the whole block drifting right by frame / 100 of a spacing per
// frame so that the frames differ from each other (a comparison that ignored the frame index would show).
SphViewFile lattice_run(std::uint32_t side, std::size_t frames) {
  SphViewFile run;
  run.n = side * side;
  const float hh = static_cast<float>(kSpacing);
  for (std::size_t f = 0; f < frames; ++f) {
    std::vector<float> xy;
    for (std::uint32_t j = 0; j < side; ++j)
      for (std::uint32_t i = 0; i < side; ++i) {
        xy.push_back(0.1f + static_cast<float>(i) * hh + static_cast<float>(f) * 0.01f * hh);
        xy.push_back(0.1f + static_cast<float>(j) * hh);
      }
    run.frames.push_back(std::move(xy));
  }
  return run;
}

std::string write_run(const TempDir& dir, const std::string& name, const SphViewFile& run) {
  const std::string path = dir.file(name);
  SphViewWriter writer(path);
  writer.write_header(run.n);
  for (const auto& frame : run.frames) writer.write_frame(frame);
  writer.close();
  return path;
}

std::string write_text(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

CommandResult compare(const std::string& args) { return run_command(bin("sph-compare") + " " + args); }

std::string quoted(const std::string& path) { return "'" + path + "'"; }

// Structural JSON check without a JSON library: brackets balance outside strings, and no bare NaN or
// Infinity token appears (paths inside strings may contain any letters, so strings are skipped).
::testing::AssertionResult json_is_clean(const std::string& json) {
  int depth = 0;
  bool in_string = false;
  std::string bare;  // everything outside strings, lower-cased
  for (std::size_t i = 0; i < json.size(); ++i) {
    const char c = json[i];
    if (in_string) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        in_string = false;
      continue;
    }
    if (c == '"') {
      in_string = true;
    } else if (c == '{' || c == '[') {
      ++depth;
    } else if (c == '}' || c == ']') {
      if (--depth < 0) return ::testing::AssertionFailure() << "closing bracket at " << i << " without an opening";
    }
    bare += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  if (in_string) return ::testing::AssertionFailure() << "unterminated string";
  if (depth != 0) return ::testing::AssertionFailure() << "brackets do not balance (depth " << depth << ")";
  for (const char* token : {"nan", "inf"})
    if (bare.find(token) != std::string::npos) return ::testing::AssertionFailure() << "bare '" << token << "'";
  return ::testing::AssertionSuccess();
}

// The first line of the output that starts with '{': the JSON object (warnings go to stderr, which
// run_command merges in).
std::string json_line(const std::string& output) {
  std::istringstream in(output);
  std::string line;
  while (std::getline(in, line))
    if (!line.empty() && line[0] == '{') return line;
  return "";
}

TEST(Compare, IdenticalRunsAreZeroEverywhereWithNoHorizon) {
  const SphViewFile run = lattice_run(5, 12);
  const Comparison c = compare_runs(run, run, CompareSettings{});
  ASSERT_EQ(c.frames_compared(), 12u);
  for (const FrameComparison& fc : c.frames) {
    EXPECT_EQ(fc.rms, 0.0);
    EXPECT_EQ(fc.max, 0.0);
    EXPECT_EQ(fc.com_diff, 0.0);
    EXPECT_EQ(fc.x_max_diff, 0.0);
    EXPECT_EQ(fc.pe_pos_rel, 0.0);
  }
  EXPECT_FALSE(c.horizon.has_value());

  TempDir dir;
  const std::string a = write_run(dir, "a.out", run);
  const std::string b = write_run(dir, "b.out", run);
  const CommandResult text = compare(quoted(a) + " " + quoted(b));
  ASSERT_EQ(text.exit_status, 0) << text.output;
  EXPECT_NE(text.output.find("horizon:          never"), std::string::npos) << text.output;
  const CommandResult json = compare("--json " + quoted(a) + " " + quoted(b));
  ASSERT_EQ(json.exit_status, 0) << json.output;
  EXPECT_NE(json.output.find("\"horizon_frame\":null"), std::string::npos) << json.output;
  EXPECT_NE(json.output.find("\"final_rms\":0,"), std::string::npos) << json.output;
}

TEST(Compare, OneParticleMovedHalfASpacingShowsInItsFrameOnly) {
  const std::uint32_t side = 6;  // n = 36: RMS = 0.5 / 6 = 0.083 < the default threshold of 0.1
  const std::size_t moved = 7;
  const SphViewFile a = lattice_run(side, 6);
  SphViewFile b = a;
  b.frames[3][2 * moved] += static_cast<float>(0.5 * kSpacing);
  const double tolerance = 1e-5;  // the float rounding of x + hh/2, in spacings

  const Comparison c = compare_runs(a, b, CompareSettings{});
  for (std::size_t f = 0; f < c.frames_compared(); ++f) {
    const FrameComparison& fc = c.frames[f];
    if (f == 3) {
      EXPECT_NEAR(fc.max, 0.5, tolerance);
      EXPECT_EQ(fc.max_index, moved);
      EXPECT_NEAR(fc.rms, 0.5 / std::sqrt(36.0), tolerance);
      EXPECT_NEAR(fc.com_diff, 0.5 / 36.0, tolerance);
      EXPECT_EQ(fc.x_max_diff, 0.0) << "particle 7 is not on the front column";
    } else {
      EXPECT_EQ(fc.max, 0.0) << "frame " << f;
      EXPECT_EQ(fc.rms, 0.0) << "frame " << f;
    }
  }
  EXPECT_FALSE(c.horizon.has_value()) << "RMS 0.083 is below the default 0.1 spacing";

  CompareSettings lowered;
  lowered.horizon_threshold = 0.05;
  const Comparison low = compare_runs(a, b, lowered);
  ASSERT_TRUE(low.horizon.has_value());
  EXPECT_EQ(*low.horizon, 3u);

  TempDir dir;
  const std::string pa = write_run(dir, "a.out", a);
  const std::string pb = write_run(dir, "b.out", b);
  const CommandResult text = compare(quoted(pa) + " " + quoted(pb));
  ASSERT_EQ(text.exit_status, 0) << text.output;
  EXPECT_NE(text.output.find("never"), std::string::npos) << text.output;
  const CommandResult json =
      compare("--json --horizon-threshold 0.05 --dt-frame 0.02 " + quoted(pa) + " " + quoted(pb));
  ASSERT_EQ(json.exit_status, 0) << json.output;
  EXPECT_NE(json.output.find("\"horizon_frame\":3,\"horizon_t\":0.06,"), std::string::npos) << json.output;
  EXPECT_NE(json.output.find("\"max_index\":[0,0,0,7,0,0]"), std::string::npos) << json.output;
}

TEST(Compare, CentreOfMassAndFrontOnHandBuiltFrames) {
  // Three particles in units of the spacing s. A: (0, 0), (2, 0), (1, 2); B: (1, 0), (4, 0), (1, 4).
  // COM_A = (1, 2/3), COM_B = (2, 4/3): |difference| = sqrt(1 + 4/9) s. Fronts: 2 s and 4 s. Every
  // coordinate is a power-of-two multiple of s, exact in float, so the two distances of 2 s tie exactly.
  const double s = kSpacing;
  auto frame = [s](std::initializer_list<double> units) {
    std::vector<float> xy;
    for (const double u : units) xy.push_back(static_cast<float>(u * s));
    return xy;
  };
  const std::vector<float> a = frame({0, 0, 2, 0, 1, 2});
  const std::vector<float> b = frame({1, 0, 4, 0, 1, 4});
  const FrameComparison fc = compare_frame(a, b, s);
  const double tolerance = 1e-12;
  EXPECT_NEAR(fc.com_a_x / s, 1.0, tolerance);
  EXPECT_NEAR(fc.com_a_y / s, 2.0 / 3.0, tolerance);
  EXPECT_NEAR(fc.com_b_x / s, 2.0, tolerance);
  EXPECT_NEAR(fc.com_b_y / s, 4.0 / 3.0, tolerance);
  EXPECT_NEAR(fc.com_diff, std::sqrt(1.0 + 4.0 / 9.0), tolerance);
  EXPECT_NEAR(fc.x_max_a / s, 2.0, tolerance);
  EXPECT_NEAR(fc.x_max_b / s, 4.0, tolerance);
  EXPECT_NEAR(fc.x_max_diff, 2.0, tolerance);
  // Distances 1, 2 and 2: the max is the first particle that reaches 2; the RMS is sqrt(9 / 3).
  EXPECT_NEAR(fc.max, 2.0, tolerance);
  EXPECT_EQ(fc.max_index, 1u);
  EXPECT_NEAR(fc.rms, std::sqrt(3.0), tolerance);
  // PE per unit mass and g is the mean height; its relative difference is (4/3 - 2/3) / (4/3).
  EXPECT_NEAR(fc.pe_pos_a / s, 2.0 / 3.0, tolerance);
  EXPECT_NEAR(fc.pe_pos_b / s, 4.0 / 3.0, tolerance);
  EXPECT_NEAR(fc.pe_pos_rel, 0.5, tolerance);
  // Swapping the runs flips the sign of the front difference, not its size.
  EXPECT_NEAR(compare_frame(b, a, s).x_max_diff, -2.0, tolerance);
}

TEST(Compare, RelativeDifferenceIsSymmetricAndZeroForTwoZeros) {
  EXPECT_EQ(relative_difference(0, 0), 0.0);  // a run at rest: agreement, not 0/0
  EXPECT_DOUBLE_EQ(relative_difference(2, 1), -0.5);
  EXPECT_DOUBLE_EQ(relative_difference(1, 2), 0.5);
  EXPECT_TRUE(std::isnan(relative_difference(std::numeric_limits<double>::quiet_NaN(), 1)));
}

TEST(Compare, RefusesDifferentParticleCounts) {
  TempDir dir;
  const std::string a = write_run(dir, "a.out", lattice_run(13, 3));  // 169
  SphViewFile other = lattice_run(13, 3);
  other.n = 170;
  for (auto& frame : other.frames) frame.insert(frame.end(), {0.5f, 0.5f});
  const std::string b = write_run(dir, "b.out", other);
  const CommandResult r = compare(quoted(a) + " " + quoted(b));
  EXPECT_EQ(r.exit_status, 2) << r.output;
  EXPECT_NE(r.output.find("A has n=169 particles, B has n=170: not the same scene/h"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("frames compared"), std::string::npos) << "nothing may be printed before refusing";
  EXPECT_THROW(compare_runs(lattice_run(13, 3), other, CompareSettings{}), CompareError);
}

TEST(Compare, RefusesTruncatedForeignAndMissingFiles) {
  TempDir dir;
  const std::string good = write_run(dir, "good.out", lattice_run(4, 3));
  const std::string truncated = write_run(dir, "truncated.out", lattice_run(4, 3));
  std::filesystem::resize_file(truncated, file_size(truncated) - 7);
  const std::string garbage = write_text(dir.file("garbage.out"), "this is not a frame file at all\n");
  const std::string missing = dir.file("missing.out");
  const std::pair<std::string, std::string> cases[] = {
      {truncated, "truncated: 2 whole frames then"},
      {garbage, "not an SPHView01 file"},
      {missing, "cannot open"},
  };
  // --strict: by default the truncated file's whole frames are compared (ReadersCompare.APartialLastFrame...)
  for (const auto& [bad, reason] : cases) {
    for (const std::string& args :
         {"--strict " + quoted(good) + " " + quoted(bad), "--strict " + quoted(bad) + " " + quoted(good)}) {
      const CommandResult r = compare(args);
      EXPECT_EQ(r.exit_status, 2) << args << "\n" << r.output;
      EXPECT_NE(r.output.find(reason), std::string::npos) << args << "\n" << r.output;
      EXPECT_NE(r.output.find(bad), std::string::npos) << "the message names the file: " << r.output;
    }
  }
}

TEST(Compare, RefusesBadOptionValuesBeforeReadingAnything) {
  TempDir dir;
  const std::string a = write_run(dir, "a.out", lattice_run(4, 2));
  const std::string files = " " + quoted(a) + " " + quoted(a);
  const std::pair<std::string, std::string> cases[] = {
      {"-s abc" + files, "-s got 'abc'"},
      {"-s -1" + files, "-s got '-1'; accepted: 0 < h <= 1"},
      {"--h 0" + files, "--h got '0'"},
      {"--h=1e400" + files, "--h got '1e400'"},
      {"-s" + files, "-s got"},  // the file name taken as the value, and refused as a number
      {"--dt-frame 0" + files, "--dt-frame got '0'"},
      {"--horizon-threshold -0.5" + files, "--horizon-threshold got '-0.5'"},
      {"--frobnicate" + files, "unknown option '--frobnicate'"},
      {quoted(a), "expected two files"},
      {"--csv " + quoted(dir.file("no/such/dir/x.csv")) + files, "--csv got"},
      {"--observables-a " + quoted(dir.file("none.csv")) + files, "cannot open observables file"},
  };
  for (const auto& [args, reason] : cases) {
    const CommandResult r = compare(args);
    EXPECT_EQ(r.exit_status, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(reason), std::string::npos) << args << "\n" << r.output;
    EXPECT_EQ(r.output.find("frames compared"), std::string::npos) << args << "\n" << r.output;
  }
}

const char* kObservablesCsvHeader =
    "frame,t,n,com_x,com_y,kinetic_energy,potential_energy,x_max,rho_mean,rho_min,rho_max,rho_rel_rms\n";

TEST(Compare, ObservablesReaderFindsColumnsByNameInAnyOrder) {
  // Shuffled, without the columns sph-compare does not need (t, n, com_x, com_y, x_max), with CRLF line
  // ends, a trailing blank line and two columns the simulator does not write, one of them not numeric.
  std::istringstream numeric(
      "rho_rel_rms,kinetic_energy,frame,extra,potential_energy,rho_max,label,rho_min,rho_mean\r\n"
      "0.01,0,0,7,5.5,1010,first,990,1000\r\n"
      "0.02,1.25e-3,1,8,5.25,1020,second,980,1001\r\n"
      "\n");
  const ObservablesTable obs = parse_observables_csv(numeric, "obs.csv");
  ASSERT_EQ(obs.frames(), 2u);
  EXPECT_EQ(obs.value(1, "kinetic_energy"), 1.25e-3);
  EXPECT_EQ(obs.value(0, "potential_energy"), 5.5);
  EXPECT_EQ(obs.value(1, "rho_min"), 980.0);
  EXPECT_EQ(obs.value(1, "extra"), 8.0);
  EXPECT_TRUE(std::isnan(*obs.value(1, "label")));
  EXPECT_FALSE(obs.value(2, "kinetic_energy").has_value());
  EXPECT_FALSE(obs.value(0, "no_such_column").has_value());

  // The simulator's own layout, and the values a run that blew up writes.
  std::istringstream simulator(std::string(kObservablesCsvHeader) + "0,0,4,0.1,0.2,nan,-inf,0.3,1000,999,1001,0\n");
  const ObservablesTable blown = parse_observables_csv(simulator, "sim.csv");
  EXPECT_TRUE(std::isnan(*blown.value(0, "kinetic_energy")));
  EXPECT_EQ(*blown.value(0, "potential_energy"), -std::numeric_limits<double>::infinity());
}

TEST(Compare, ObservablesReaderRefusesMalformedRowsNamingTheLine) {
  const std::string header = kObservablesCsvHeader;
  const std::string good = "0,0,4,0.1,0.2,0,1,0.3,1000,999,1001,0\n";
  const std::pair<std::string, std::string> cases[] = {
      {header + good + "1,0.01,4,0.1,0.2,0,1,0.3,1000,999,1001\n", "obs.csv line 3: 11 fields, the header has 12"},
      {header + good + "1,0.01,4,0.1,0.2,abc,1,0.3,1000,999,1001,0\n",
       "obs.csv line 3: field 6 (kinetic_energy) is 'abc', not a number"},
      {header + good + "1,0.01,4,0.1,0.2,,1,0.3,1000,999,1001,0\n", "obs.csv line 3: field 6 (kinetic_energy) is ''"},
      {header + good + "1,0.01,4,0.1,0.2,1e,1,0.3,1000,999,1001,0\n", "line 3: field 6"},
      {header + good + good, "obs.csv line 3: a second row for frame 0"},
      {header + good + "1,0.01,4,0.1,0.2,0,1,0.3,1000,999,1001,x\n", "field 12 (rho_rel_rms) is 'x'"},
      {header + "0,zero,4,0.1,0.2,0,1,0.3,1000,999,1001,0\n", "obs.csv line 2: field 2 (t) is 'zero'"},
      {header + "1.5,0,4,0.1,0.2,0,1,0.3,1000,999,1001,0\n", "obs.csv line 2: frame '1.5' is not a frame number"},
      {header + "-1,0,4,0.1,0.2,0,1,0.3,1000,999,1001,0\n", "line 2: frame '-1'"},
      {"frame,t,n\n0,0,4\n", "obs.csv line 1: the header has no 'kinetic_energy' column"},
      {"frame,frame,kinetic_energy\n", "column 'frame' appears twice"},
      {"", "obs.csv: empty file"},
  };
  for (const auto& [text, reason] : cases) {
    std::istringstream in(text);
    try {
      parse_observables_csv(in, "obs.csv");
      ADD_FAILURE() << "accepted:\n" << text;
    } catch (const CompareError& e) {
      EXPECT_NE(std::string(e.what()).find(reason), std::string::npos) << e.what();
    }
  }

  // Through the executable: a malformed companion file found beside A is refused, naming file and line.
  TempDir dir;
  const std::string a = write_run(dir, "a.out", lattice_run(2, 2));
  write_text(a + ".obs.csv", header + good + "1,0.01,4,oops,0.2,0,1,0.3,1000,999,1001,0\n");
  const CommandResult r = compare(quoted(a) + " " + quoted(a));
  EXPECT_EQ(r.exit_status, 2) << r.output;
  EXPECT_NE(r.output.find(a + ".obs.csv line 3: field 4 (com_x) is 'oops'"), std::string::npos) << r.output;
}

std::string observables_csv(const std::vector<double>& kinetic, double potential, std::uint32_t n) {
  std::ostringstream out;
  out << kObservablesCsvHeader;
  for (std::size_t f = 0; f < kinetic.size(); ++f)
    out << f << "," << 0.01 * static_cast<double>(f) << "," << n << ",0.3,0.2," << kinetic[f] << "," << potential
        << ",0.5,1000,990,1010,0.01\n";
  return out.str();
}

TEST(Compare, ObservablesOfBothRunsAreComparedFrameByFrame) {
  TempDir dir;
  const SphViewFile run = lattice_run(3, 3);
  const std::string a = write_run(dir, "a.out", run);
  const std::string b = write_run(dir, "b.out", run);
  const std::string given_b = dir.file("b-observables.csv");
  write_text(a + ".obs.csv", observables_csv({0, 2, 4}, 10, 9));  // found beside A
  write_text(given_b, observables_csv({0, 2, 5}, 12, 9));         // named with --observables-b

  const CommandResult json = compare("--json --observables-b " + quoted(given_b) + " " + quoted(a) + " " + quoted(b));
  ASSERT_EQ(json.exit_status, 0) << json.output;
  const std::string object = json_line(json.output);
  EXPECT_TRUE(json_is_clean(object)) << object;
  EXPECT_NE(object.find("\"final_kinetic_energy_a\":4,\"final_kinetic_energy_b\":5,\"final_kinetic_energy_rel\":0.2"),
            std::string::npos)
      << object;
  EXPECT_NE(object.find("\"kinetic_energy_rel\":[0,0,0.2]"), std::string::npos) << object;
  EXPECT_NE(object.find("\"potential_energy_rel\":[0.166666667,0.166666667,0.166666667]"), std::string::npos) << object;
  EXPECT_NE(object.find("\"observables_b\":\"" + given_b + "\""), std::string::npos) << object;

  // Hand-built files have no sidecar: -s says their h (else a warning says the defaults may be wrong).
  const CommandResult text = compare("-s 0.05 --observables-b " + quoted(given_b) + " " + quoted(a) + " " + quoted(b));
  ASSERT_EQ(text.exit_status, 0) << text.output;
  EXPECT_EQ(text.output.find("warning"), std::string::npos) << text.output;
  EXPECT_NE(text.output.find("kinetic energy: A 4, B 5, relative difference 0.2"), std::string::npos) << text.output;

  // The observables' times are 0.01 s apart: another --dt-frame is worth a warning, not a refusal.
  const CommandResult slow =
      compare("--dt-frame 0.02 --observables-b " + quoted(given_b) + " " + quoted(a) + " " + quoted(b));
  ASSERT_EQ(slow.exit_status, 0) << slow.output;
  EXPECT_NE(slow.output.find("frames 0.01 s apart but --dt-frame is 0.02"), std::string::npos) << slow.output;

  // Only one run with observables: compared without them, and said so.
  const CommandResult one = compare(quoted(a) + " " + quoted(b));
  ASSERT_EQ(one.exit_status, 0) << one.output;
  EXPECT_NE(one.output.find("warning: only A has an observables file"), std::string::npos) << one.output;
  EXPECT_NE(one.output.find("energies: no observables"), std::string::npos) << one.output;

  // An observables file of another particle count is another run's.
  write_text(b + ".obs.csv", observables_csv({0, 2, 5}, 12, 10));
  const CommandResult stale = compare(quoted(a) + " " + quoted(b));
  EXPECT_EQ(stale.exit_status, 2) << stale.output;
  EXPECT_NE(stale.output.find("has n = 10 but the SPHView files have n = 9"), std::string::npos) << stale.output;
}

TEST(Compare, JsonIsValidWithNullForNonFiniteValues) {
  TempDir dir;
  const SphViewFile a = lattice_run(4, 4);
  SphViewFile b = a;
  b.frames[2][5] = std::numeric_limits<float>::quiet_NaN();  // particle 2's y: the run blew up
  b.frames[3][0] = std::numeric_limits<float>::infinity();
  const std::string pa = write_run(dir, "a.out", a);
  const std::string pb = write_run(dir, "b.out", b);
  const std::string json_path = dir.file("out.json");
  const CommandResult r = compare("--json -s 0.05 " + quoted(pa) + " " + quoted(pb) + " > " + quoted(json_path));
  ASSERT_EQ(r.exit_status, 0) << r.output;
  std::ifstream in(json_path);
  const std::string object((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_TRUE(json_is_clean(object)) << object;
  for (const char* key : {"\"frames_compared\":4", "\"n\":16", "\"spacing\":", "\"horizon_frame\":2",
                          "\"rms\":[0,0,null,null]", "\"nonfinite\":[0,0,1,1]", "\"max_index\":[0,0,2,0]",
                          "\"com_diff\":[0,0,null,null]", "\"x_max_b\":[", "\"per_frame\":{"})
    EXPECT_NE(object.find(key), std::string::npos) << key << " in " << object;
  // A real parser as well, where there is one: Python's json refuses NaN only when told to.
  if (std::filesystem::exists("/usr/bin/python3")) {
    const CommandResult parsed = run_command(
        "/usr/bin/python3 -c \"import json, sys; "
        "d = json.load(open(sys.argv[1]), parse_constant=lambda c: sys.exit('bare constant ' + c)); "
        "assert d['frames_compared'] == 4 and len(d['per_frame']['rms']) == 4 and d['per_frame']['rms'][2] is None\" " +
        quoted(json_path));
    EXPECT_EQ(parsed.exit_status, 0) << parsed.output;
  }
}

TEST(Compare, DifferentFrameCountsCompareTheCommonPrefix) {
  TempDir dir;
  const std::string a = write_run(dir, "a.out", lattice_run(3, 5));
  const std::string b = write_run(dir, "b.out", lattice_run(3, 3));
  const CommandResult json = compare("--json " + quoted(a) + " " + quoted(b));
  ASSERT_EQ(json.exit_status, 0) << json.output;
  EXPECT_NE(json.output.find("warning: A has 5 frames, B has 3: comparing the first 3"), std::string::npos)
      << json.output;
  const std::string object = json_line(json.output);
  EXPECT_TRUE(json_is_clean(object)) << object;
  EXPECT_NE(object.find("\"frames_a\":5,\"frames_b\":3,\"frames_compared\":3"), std::string::npos) << object;
  EXPECT_NE(object.find("\"rms\":[0,0,0]"), std::string::npos) << object;
  const CommandResult text = compare(quoted(b) + " " + quoted(a));
  ASSERT_EQ(text.exit_status, 0) << text.output;
  EXPECT_NE(text.output.find("frames compared:  3 (the common prefix: A has 3 frames, B has 5)"), std::string::npos)
      << text.output;

  const std::string empty = write_run(dir, "empty.out", lattice_run(3, 0));
  const CommandResult none = compare(quoted(a) + " " + quoted(empty));
  EXPECT_EQ(none.exit_status, 2) << none.output;
  EXPECT_NE(none.output.find("no frame to compare: A has 5 frames, B has 0"), std::string::npos) << none.output;
}

TEST(Compare, TextSummaryFramesTableAndCsv) {
  TempDir dir;
  const SphViewFile a = lattice_run(3, 120);
  SphViewFile b = a;
  for (std::size_t f = 0; f < b.frames.size(); ++f) b.frames[f][0] += static_cast<float>(1e-3 * f * kSpacing);
  const std::string pa = write_run(dir, "a.out", a);
  const std::string pb = write_run(dir, "b.out", b);
  const std::string csv = dir.file("table.csv");
  const CommandResult r = compare("--frames --csv " + quoted(csv) + " " + quoted(pa) + " " + quoted(pb));
  ASSERT_EQ(r.exit_status, 0) << r.output;
  // The summary quotes frames 1, 10, 50, 100 and the last, 119.
  for (const char* row : {"\n       1       0.01", "\n      10        0.1", "\n      50        0.5",
                          "\n     100          1", "\n     119       1.19"})
    EXPECT_NE(r.output.find(row), std::string::npos) << row << " in\n" << r.output;
  EXPECT_NE(r.output.find("max |COM_B - COM_A|:      0.0132222 spacings (frame 119)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("per frame"), std::string::npos) << r.output;

  std::ifstream in(csv);
  std::string line;
  std::size_t rows = 0;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line.rfind("frame,t,rms,max,max_index,nonfinite,com_a_x", 0), 0u) << line;
  std::string last;
  while (std::getline(in, line)) {
    ++rows;
    last = line;
  }
  EXPECT_EQ(rows, 120u);
  EXPECT_EQ(last.rfind("119,1.19,0.0396666", 0), 0u) << last;  // 0.119 / sqrt(9)
}

// The simulator's own files: Naive in float against Naive in double at h = 0.1, 30 frames, with the
// observables files found beside the runs. The centre of mass and front sph-compare computes from the
// positions must be the simulator's (it computes them from the same float positions, in double).
TEST(Compare, SimulatorRunsWithTheirObservablesFiles) {
  TempDir dir;
  const std::string a = dir.file("f32.out"), b = dir.file("f64.out");
  for (const auto& [rung, out] : {std::pair{"sph-naive", a}, std::pair{"sph-naive-f64", b}}) {
    const CommandResult run =
        run_command(bin(rung) + " -s 0.1 -F 30 -o " + quoted(out) + " --observables " + quoted(out + ".obs.csv"));
    ASSERT_EQ(run.exit_status, 0) << run.output;
  }
  const CommandResult json = compare("--json -s 0.1 " + quoted(a) + " " + quoted(b));
  ASSERT_EQ(json.exit_status, 0) << json.output;
  EXPECT_EQ(json.output.find("warning"), std::string::npos) << json.output;
  EXPECT_TRUE(json_is_clean(json.output)) << json.output;
  for (const char* key : {"\"n\":49,", "\"frames_compared\":30,", "\"observables_a\":\"", "\"kinetic_energy_rel\":["})
    EXPECT_NE(json.output.find(key), std::string::npos) << key << " in " << json.output;
  EXPECT_EQ(json.output.find("\"final_kinetic_energy_rel\":null"), std::string::npos) << json.output;

  const SphViewFile run = read_sphview(a);
  const ObservablesTable obs = read_observables_csv(a + ".obs.csv");
  ASSERT_EQ(obs.frames(), run.frames.size());
  for (std::size_t f = 0; f < run.frames.size(); ++f) {
    const FrameComparison fc = compare_frame(run.frames[f], run.frames[f], spacing_for(0.1));
    EXPECT_NEAR(fc.com_a_x, *obs.value(f, "com_x"), 1e-8) << "frame " << f;
    EXPECT_NEAR(fc.com_a_y, *obs.value(f, "com_y"), 1e-8) << "frame " << f;
    EXPECT_NEAR(fc.x_max_a, *obs.value(f, "x_max"), 1e-8) << "frame " << f;
    EXPECT_EQ(fc.rms, 0.0);
  }
}

// ---- the run's sidecar (common/sidecar.hpp): h, dt and the scene travel with the frames -------------------------

std::string file_text(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::size_t lines_with(const std::string& text, const std::string& what) {
  std::size_t count = 0;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) count += line.find(what) != std::string::npos;
  return count;
}

TEST(Sidecar, TheSimulatorWritesTheRunsParametersBesideItsFrames) {
  TempDir dir;
  const std::string out = dir.file("run.out");
  ASSERT_EQ(run_command(bin("sph-nostate-f64") + " -s 0.04 -t 5e-5 -f 40 -F 3 --scene dam-mm -o " + out).exit_status,
            0);
  const std::optional<RunSidecar> s = read_sidecar(out);
  ASSERT_TRUE(s.has_value()) << "no " << sidecar_path(out);
  EXPECT_EQ(s->rung, "nostate");
  EXPECT_EQ(s->precision, "double");
  EXPECT_EQ(s->physics, "starter");
  EXPECT_EQ(s->scene, "dam-mm");
  EXPECT_EQ(static_cast<float>(s->h), 0.04f);
  EXPECT_EQ(static_cast<float>(s->dt), 5e-5f);
  EXPECT_EQ(s->spacing_ratio, 1.3);
  EXPECT_EQ(s->steps_per_frame, 40);
  EXPECT_EQ(s->frames, 3);
  EXPECT_EQ(s->n, read_sphview(out).n);
  EXPECT_FALSE(s->commit.empty());
  EXPECT_NE(file_text(sidecar_path(out)).find("\"h\": 0.04,"), std::string::npos) << "h as the float was given";
  // A device is no place for one: -o /dev/full (exit 4 for its first frame), here through a link so that a sidecar
  // written by mistake would land in the test's directory, leaves none.
  const std::string device = dir.file("device");
  std::filesystem::create_symlink("/dev/full", device);
  EXPECT_EQ(run_command(bin("sph-naive") + " -F 2 -o " + device).exit_status, 4);
  EXPECT_FALSE(std::filesystem::exists(sidecar_path(device)));
  // --no-output writes no frames, and so no sidecar.
  const std::string none = dir.file("none.out");
  ASSERT_EQ(run_command(bin("sph-naive") + " -F 2 --no-output -o " + none).exit_status, 0);
  EXPECT_FALSE(std::filesystem::exists(sidecar_path(none)));
}

TEST(Sidecar, CompareTakesHAndTheFrameTimeFromItAndAGivenFlagWinsWithAWarning) {
  TempDir dir;
  const std::string a = dir.file("a.out"), b = dir.file("b.out");
  for (const auto& [rung, out] : {std::pair{"sph-naive", a}, std::pair{"sph-nostate", b}})
    ASSERT_EQ(run_command(bin(rung) + " -s 0.02 -t 5e-5 -f 40 -F 4 -o " + out).exit_status, 0);
  const CommandResult plain = compare(quoted(a) + " " + quoted(b));
  ASSERT_EQ(plain.exit_status, 0) << plain.output;
  EXPECT_NE(plain.output.find("(h = 0.02)"), std::string::npos) << plain.output;
  EXPECT_NE(plain.output.find("every 0.002 s"), std::string::npos) << plain.output;  // 40 x 5e-5
  EXPECT_EQ(plain.output.find("warning"), std::string::npos) << plain.output;

  const CommandResult given = compare("-s 0.05 " + quoted(a) + " " + quoted(b));
  ASSERT_EQ(given.exit_status, 0) << given.output;
  EXPECT_NE(given.output.find("(h = 0.05)"), std::string::npos) << given.output;
  EXPECT_EQ(lines_with(given.output, "warning: -s 0.05 was given, but " + sidecar_path(a) + " says 0.02"), 1u)
      << given.output;

  // Two sidecars that disagree: A's is used, one line says so.
  ASSERT_EQ(run_command(bin("sph-nostate") + " -s 0.02 -t 5e-5 -f 20 -F 4 -o " + b).exit_status, 0);
  const CommandResult differ = compare(quoted(a) + " " + quoted(b));
  EXPECT_EQ(differ.exit_status, 0) << differ.output;
  EXPECT_EQ(lines_with(differ.output, "are not the same run settings (steps per frame 40 and 20)"), 1u)
      << differ.output;

  // A sidecar of another run (its n is not the file's): one line says so.
  const std::string other = dir.file("other.out");
  ASSERT_EQ(run_command(bin("sph-naive") + " -s 0.05 -F 2 -o " + other).exit_status, 0);
  std::filesystem::copy_file(sidecar_path(other), sidecar_path(b), std::filesystem::copy_options::overwrite_existing);
  const CommandResult foreign = compare(quoted(a) + " " + quoted(b));
  EXPECT_EQ(lines_with(foreign.output, sidecar_path(b) + " says n = 169 but the file holds"), 1u) << foreign.output;

  // No sidecar and n not the default dam's: the defaults are likely wrong, and one line says so.
  std::filesystem::remove(sidecar_path(a));
  std::filesystem::remove(sidecar_path(b));
  const CommandResult bare = compare(quoted(a) + " " + quoted(b));
  EXPECT_EQ(bare.exit_status, 0) << bare.output;
  EXPECT_NE(bare.output.find("(h = 0.05)"), std::string::npos) << bare.output;
  EXPECT_EQ(lines_with(bare.output, "warning: no sidecar (" + sidecar_path(a) + ") and n = "), 1u) << bare.output;
  // ... but not when h is given.
  EXPECT_EQ(compare("-s 0.02 " + quoted(a) + " " + quoted(b)).output.find("warning"), std::string::npos);

  // A file where the sidecar should be that is not one: one line, exit 2.
  for (const char* bad : {"{oops", "[1, 2]", "{\"format\": \"other\"}", "{\"format\": \"sph-run 1\", \"h\": 0.02}"}) {
    std::ofstream(sidecar_path(a)) << bad;
    const CommandResult refused = compare(quoted(a) + " " + quoted(b));
    EXPECT_EQ(refused.exit_status, 2) << bad << ": " << refused.output;
    EXPECT_EQ(lines_with(refused.output, "error: " + sidecar_path(a)), 1u) << refused.output;
  }
}

TEST(Sidecar, ConvertTakesTheFrameTimesFromItAndAGivenFlagWinsWithAWarning) {
  TempDir dir;
  const std::string run = dir.file("r.out");
  ASSERT_EQ(run_command(bin("sph-naive") + " -s 0.05 -t 5e-5 -f 40 -F 3 -o " + run).exit_status, 0);
  auto times = [&](const std::string& args) {
    const CommandResult r = run_command(bin("sph-convert") + " " + quoted(run) + " --vtk " + dir.file("v") + args);
    EXPECT_EQ(r.exit_status, 0) << r.output;
    return std::pair{file_text(dir.file("v") + "/r.pvd"), r.output};
  };
  const auto [pvd, said] = times("");
  EXPECT_NE(pvd.find("timestep=\"0.002\""), std::string::npos) << pvd;  // frame 1 at 40 x 5e-5
  EXPECT_EQ(said.find("warning"), std::string::npos) << said;
  const auto [given_pvd, given_said] = times(" --dt 1e-4");
  EXPECT_NE(given_pvd.find("timestep=\"0.004\""), std::string::npos) << given_pvd;
  EXPECT_EQ(lines_with(given_said, "warning: --dt 1e-04 was given, but " + sidecar_path(run) + " says 5e-05"), 1u)
      << given_said;
}

TEST(Compare, HelpSaysWhatEachMetricMeans) {
  const CommandResult r = compare("--help");
  EXPECT_EQ(r.exit_status, 0) << r.output;
  for (const char* word : {"Usage: sph-compare [options] A.out B.out", "RMS", "max", "horizon", "COM", "x_max",
                           "--observables-a", "--csv", "Exit status"})
    EXPECT_NE(r.output.find(word), std::string::npos) << word;
  EXPECT_EQ(compare("-h").exit_status, 0);
}

}  // namespace
}  // namespace sph::test
