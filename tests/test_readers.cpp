// The readers of run files and what is built on them: SphViewReader refuses every damaged or hostile file
// with one line that names the file and what it holds, and never crashes or allocates from a header it
// has not checked; sph-compare streams and gives the whole-file answer, and refuses bad input with exit 2
// and one line; sph-convert writes ParaView files that parse back to the run's positions and velocity
// estimates. A seeded mutation fuzz test feeds thousands of damaged files to all of it.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <sstream>

#include "common/sphview.hpp"
#include "support.hpp"
#include "tools/lib/compare.hpp"

namespace sph::test {
namespace {

// ---- files -----------------------------------------------------------------------------------------------

using Bytes = std::string;  // a file's bytes

Bytes read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A new file each time, not a truncated old one: ext4 flushes a file rewritten over its truncation when it
// is closed (auto_da_alloc), milliseconds a write, which thousands of fuzz mutants would pay.
std::string write_file(const std::string& path, const Bytes& bytes) {
  std::error_code ignored;
  std::filesystem::remove(path, ignored);
  std::ofstream(path, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path;
}

void put_u32(Bytes& bytes, std::size_t at, std::uint32_t value) {
  for (int i = 0; i < 4; ++i) bytes[at + static_cast<std::size_t>(i)] = static_cast<char>(value >> (24 - 8 * i));
}

// An SPHView01 file as the simulator writes it: n particles, each frame a small, frame-dependent motion.
std::vector<std::vector<float>> small_frames(std::uint32_t n, std::size_t frames) {
  std::vector<std::vector<float>> out(frames, std::vector<float>(2 * std::size_t{n}));
  for (std::size_t f = 0; f < frames; ++f)
    for (std::size_t i = 0; i < n; ++i) {
      out[f][2 * i] = 0.1f + 0.01f * static_cast<float>(i) + 0.001f * static_cast<float>(f * f);
      out[f][2 * i + 1] = 0.5f - 0.002f * static_cast<float>(f * i);
    }
  return out;
}

std::string write_run(const std::string& path, std::uint32_t n, const std::vector<std::vector<float>>& frames) {
  SphViewWriter writer(path);
  writer.write_header(n);
  for (const auto& frame : frames) writer.write_frame(frame);
  writer.close();
  return path;
}

// The 18-byte header with the given count, then `body` bytes of zeros.
Bytes header_with(std::uint32_t n, std::size_t body) {
  Bytes bytes(kSphViewHeaderBytes + body, '\0');
  std::memcpy(bytes.data(), kSphViewMagic, 10);
  put_u32(bytes, 10, n);
  put_u32(bytes, 14, std::bit_cast<std::uint32_t>(1.0f));
  return bytes;
}

std::string shell_quoted(const std::string& path) { return "'" + path + "'"; }

// stdout and stderr apart: a refusal must say one line on stderr and print nothing on stdout.
struct SplitResult {
  int exit_status = -1;
  std::string out, err;
};

SplitResult run_split(const std::string& command, const TempDir& dir) {
  const std::string out = dir.file("cmd.stdout"), err = dir.file("cmd.stderr");
  // The subshell's own redirections win over the 2>&1 that run_command appends.
  const CommandResult r = run_command("( " + command + " >" + shell_quoted(out) + " 2>" + shell_quoted(err) + " )");
  return {r.exit_status, read_file(out), read_file(err)};
}

::testing::AssertionResult is_one_line(const std::string& text) {
  if (text.empty()) return ::testing::AssertionFailure() << "empty";
  if (text.back() != '\n' || text.find('\n') != text.size() - 1)
    return ::testing::AssertionFailure() << "not exactly one line:\n" << text;
  return ::testing::AssertionSuccess();
}

// The message of the SphViewError that reading `path` throws, through the reader and through
// read_sphview (the same path, so the same message); "" when it is read without one.
std::string refusal(const std::string& path) {
  std::string streamed, whole;
  try {
    SphViewReader reader(path);
    std::vector<float> xy;
    while (reader.next_frame(xy)) {
    }
  } catch (const SphViewError& e) {
    streamed = e.what();
  }
  try {
    read_sphview(path);
  } catch (const SphViewError& e) {
    whole = e.what();
  }
  EXPECT_EQ(streamed, whole) << path;
  return streamed;
}

// ---- the reader --------------------------------------------------------------------------------------

TEST(Readers, StreamsTheFramesWithCountsFromTheFileSize) {
  TempDir dir;
  const auto frames = small_frames(7, 5);
  const std::string path = write_run(dir.file("run.out"), 7, frames);
  SphViewReader reader(path);
  EXPECT_EQ(reader.n(), 7u);
  EXPECT_EQ(reader.scale(), 1.0f);
  EXPECT_EQ(reader.frames(), 5u);
  std::vector<float> xy;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    EXPECT_EQ(reader.frames_read(), f);
    ASSERT_TRUE(reader.next_frame(xy));
    EXPECT_EQ(xy, frames[f]) << "frame " << f;
  }
  EXPECT_FALSE(reader.next_frame(xy));
  EXPECT_EQ(reader.frames_read(), 5u);
  EXPECT_EQ(read_sphview(path).frames, frames);
}

TEST(Readers, AFrameLargerThanTheReadChunkIsDecodedWhole) {
  TempDir dir;
  const auto frames = small_frames(10'000, 2);  // more particles than one read chunk of 4096
  const std::string path = write_run(dir.file("big.out"), 10'000, frames);
  EXPECT_EQ(read_sphview(path).frames, frames);
}

TEST(Readers, AHeaderWithNoFrameIsARunThatStoppedEarly) {
  TempDir dir;
  const std::string path = write_file(dir.file("empty.out"), header_with(9, 0));
  SphViewReader reader(path);
  EXPECT_EQ(reader.n(), 9u);
  EXPECT_EQ(reader.frames(), 0u);
  std::vector<float> xy;
  EXPECT_FALSE(reader.next_frame(xy));
}

// Every bad input and the words its one-line message must have: what is wrong and what the file holds.
struct BadFile {
  const char* name;
  std::function<std::string(const TempDir&)> make;  // creates the input, returns its path
  std::vector<std::string> says;
};

std::vector<BadFile> bad_files() {
  const auto good = [](const TempDir& dir) { return write_run(dir.file("good5.out"), 5, small_frames(5, 2)); };
  return {
      {"directory", [](const TempDir& dir) { return dir.file(""); }, {"is a directory, not an SPHView01 file"}},
      {"missing",
       [](const TempDir& dir) { return dir.file("missing.out"); },
       {"cannot open: No such file or directory"}},
      {"fifo",
       [](const TempDir& dir) {
         const std::string path = dir.file("pipe.out");
         EXPECT_EQ(mkfifo(path.c_str(), 0600), 0);
         return path;  // opening it would block until a writer came: it must be refused, not opened
       },
       {"is not a regular file"}},
      {"empty",
       [](const TempDir& dir) { return write_file(dir.file("zero.out"), ""); },
       {"truncated header (0 of 18 bytes)"}},
      {"bad magic",
       [](const TempDir& dir) { return write_file(dir.file("text.out"), "SPHView00 5 1\n0.1 0.2 0\n"); },
       {"not an SPHView01 file (it starts with \"SPHView00 \"", "24 bytes"}},
      {"binary magic",
       [](const TempDir& dir) { return write_file(dir.file("png.out"), Bytes("\x89PNG\r\n\x1a\n\0\0 and more", 20)); },
       {"not an SPHView01 file (it starts with \"\\x89PNG\\x0d\\n\\x1a\\n\\x00\\x00\""}},
      {"truncated header",
       [](const TempDir& dir) { return write_file(dir.file("short.out"), header_with(5, 0).substr(0, 14)); },
       {"truncated header (14 of 18 bytes)"}},
      {"count 0",
       [](const TempDir& dir) { return write_file(dir.file("n0.out"), header_with(0, 24)); },
       {"header says n = 0 particles", "24 bytes after its 18-byte header"}},
      {"count 2^31",
       [](const TempDir& dir) { return write_file(dir.file("n31.out"), header_with(2147483648u, 118)); },
       {"header says n = 2147483648 particles (25769803776 bytes a frame), which is negative (-2147483648)",
        "118 bytes after its 18-byte header"}},
      {"count 2^32-1",
       [](const TempDir& dir) { return write_file(dir.file("n32.out"), header_with(4294967295u, 118)); },
       {"header says n = 4294967295 particles (51539607540 bytes a frame)", "negative (-1)",
        "the file has 118 bytes after its 18-byte header"}},
      {"count past the file",
       [](const TempDir& dir) { return write_file(dir.file("big-n.out"), header_with(2147483647u, 118)); },
       {"header says n = 2147483647 particles (25769803764 bytes a frame) but the file has 118 bytes after its "
        "18-byte header: not even one whole frame"}},
      {"partial first frame",
       [good](const TempDir& dir) {
         const std::string path = good(dir);
         std::filesystem::resize_file(path, 18 + 59);
         return path;
       },
       {"header says n = 5 particles (60 bytes a frame) but the file has 59 bytes"}},
      {"partial last frame",
       [good](const TempDir& dir) {
         const std::string path = good(dir);
         std::filesystem::resize_file(path, file_size(path) - 5);
         return path;
       },
       {"truncated: 1 whole frames then 55 of 60 bytes of a partial frame (n = 5)"}},
  };
}

TEST(Readers, EveryBadFileIsRefusedWithOneLineNamingTheFile) {
  for (const BadFile& bad : bad_files()) {
    TempDir dir;
    const std::string path = bad.make(dir);
    const std::string message = refusal(path);
    ASSERT_FALSE(message.empty()) << bad.name << ": accepted";
    EXPECT_EQ(message.find('\n'), std::string::npos) << bad.name << ": " << message;
    EXPECT_EQ(message.rfind(path, 0), 0u) << bad.name << ": the message starts with the file: " << message;
    for (const std::string& words : bad.says)
      EXPECT_NE(message.find(words), std::string::npos) << bad.name << ": '" << words << "' not in: " << message;
  }
}

TEST(Readers, AnUnreadableFileGivesTheSystemsReason) {
  if (geteuid() == 0) GTEST_SKIP() << "root reads any file: no permission to be refused";
  TempDir dir;
  const std::string path = write_run(dir.file("locked.out"), 3, small_frames(3, 1));
  ASSERT_EQ(chmod(path.c_str(), 0), 0);
  EXPECT_NE(refusal(path).find(path + ": cannot open: Permission denied"), std::string::npos) << refusal(path);
}

// The checks can fail: cut a real file at every length, and only the lengths that end on a frame boundary
// read; every other one is refused (a reader that accepted everything would fail here).
TEST(Readers, EveryCutOfAFileIsRefusedUnlessItEndsOnAFrame) {
  TempDir dir;
  const Bytes whole = read_file(write_run(dir.file("whole.out"), 3, small_frames(3, 3)));
  const std::string cut = dir.file("cut.out");
  std::size_t accepted = 0;
  for (std::size_t length = 0; length <= whole.size(); ++length) {
    write_file(cut, whole.substr(0, length));
    const bool on_a_frame = length >= 18 && (length - 18) % 36 == 0;
    const std::string message = refusal(cut);
    EXPECT_EQ(message.empty(), on_a_frame) << "length " << length << ": " << message;
    if (message.empty()) {
      ++accepted;
      EXPECT_EQ(read_sphview(cut).frames.size(), (length - 18) / 36);
    }
  }
  EXPECT_EQ(accepted, 4u) << "the header alone and 1, 2, 3 frames";
}

// What a run killed while writing a frame leaves: under PartialFrame::drop every cut that holds a whole frame
// reads its whole frames, bit for bit the uncut file's, and says what it left out; a cut before the first
// whole frame, and every other bad file, is refused as under PartialFrame::refuse.
TEST(Readers, APartialLastFrameIsLeftOutOnlyWhenAsked) {
  TempDir dir;
  const std::string whole_path = write_run(dir.file("whole.out"), 3, small_frames(3, 3));
  const SphViewFile whole = read_sphview(whole_path);
  const Bytes bytes = read_file(whole_path);
  const std::string cut = dir.file("cut.out");
  for (std::size_t length = 0; length <= bytes.size(); ++length) {
    write_file(cut, bytes.substr(0, length));
    const std::size_t body = length < 18 ? 0 : length - 18;
    const bool readable = length >= 18 && (body % 36 == 0 || body > 36);
    try {
      SphViewReader reader(cut, PartialFrame::drop);
      EXPECT_TRUE(readable) << "length " << length << " was read";
      EXPECT_EQ(reader.frames(), body / 36) << length;
      EXPECT_EQ(reader.ignored_bytes(), body % 36) << length;
      EXPECT_EQ(reader.partial_frame_note().empty(), body % 36 == 0) << length;
      if (body % 36 != 0) {
        EXPECT_NE(reader.partial_frame_note().find(cut + ": ends in a partial frame"), std::string::npos);
        EXPECT_NE(reader.partial_frame_note().find("read its " + std::to_string(body / 36) +
                                                   " whole frames and "
                                                   "ignored the " +
                                                   std::to_string(body % 36) + " of 36 bytes"),
                  std::string::npos)
            << reader.partial_frame_note();
        EXPECT_FALSE(refusal(cut).empty()) << "refused by default: " << length;
      }
      const SphViewFile kept = read_sphview(cut, PartialFrame::drop);
      EXPECT_EQ(kept.frames, std::vector<std::vector<float>>(whole.frames.begin(),
                                                             whole.frames.begin() + static_cast<long>(body / 36)));
    } catch (const SphViewError& e) {
      EXPECT_FALSE(readable) << "length " << length << ": " << e.what();
    }
  }
  for (const BadFile& bad : bad_files()) {
    if (std::string(bad.name) == "partial last frame") continue;
    TempDir each;
    const std::string path = bad.make(each);
    EXPECT_THROW(SphViewReader(path, PartialFrame::drop), SphViewError) << bad.name;
  }
}

TEST(Readers, AFileThatShrinksWhileOpenIsRefusedAtTheFrame) {
  TempDir dir;
  // Frames larger than stdio's buffer, so that frame 1 comes from the file, not from what the buffer holds.
  const std::uint32_t n = 2000;
  const std::string path = write_run(dir.file("shrinks.out"), n, small_frames(n, 3));
  SphViewReader reader(path);
  ASSERT_EQ(reader.frames(), 3u);
  std::vector<float> xy;
  ASSERT_TRUE(reader.next_frame(xy));
  std::filesystem::resize_file(path, 18 + 12 * n + 10);
  try {
    reader.next_frame(xy);
    FAIL() << "a frame past the end of the file was returned";
  } catch (const SphViewError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": cannot read frame 1 of the 3 its size promised: it ended early"),
              std::string::npos)
        << e.what();
  }
}

// A hostile count costs no memory: sph-compare refuses it under an address-space limit far below the 24
// GiB that 2n floats of n = 2^31 - 1 would take. (Not under AddressSanitizer: its shadow memory needs the
// address space the limit takes away.)
TEST(Readers, AHostileCountIsRefusedInBoundedMemory) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "ulimit -v and AddressSanitizer do not mix";
#else
  TempDir dir;
  const std::string good = write_run(dir.file("good.out"), 5, small_frames(5, 2));
  for (const std::uint32_t n : {2147483647u, 357913941u}) {  // 357913941 x 12 bytes: just under 4 GiB a frame
    const std::string hostile = write_file(dir.file("hostile.out"), header_with(n, 2 * 60));
    const SplitResult r = run_split(
        "ulimit -v 262144; " + bin("sph-compare") + " " + shell_quoted(good) + " " + shell_quoted(hostile), dir);
    EXPECT_EQ(r.exit_status, 2) << n << ": " << r.err;
    EXPECT_NE(r.err.find("header says n = " + std::to_string(n)), std::string::npos) << r.err;
  }
#endif
}

// ---- sph-compare ---------------------------------------------------------------------------------------

SplitResult compare(const std::string& args, const TempDir& dir) {
  return run_split(bin("sph-compare") + " " + args, dir);
}

::testing::AssertionResult refused_in_one_line(const SplitResult& r, const std::string& says) {
  if (r.exit_status != 2) return ::testing::AssertionFailure() << "exit " << r.exit_status << ": " << r.err;
  if (!r.out.empty()) return ::testing::AssertionFailure() << "stdout is not empty: " << r.out;
  if (const auto line = is_one_line(r.err); !line) return line;
  if (r.err.rfind("sph-compare: ", 0) != 0) return ::testing::AssertionFailure() << "not sph-compare's: " << r.err;
  if (r.err.find(says) == std::string::npos)
    return ::testing::AssertionFailure() << "'" << says << "' not in " << r.err;
  return ::testing::AssertionSuccess();
}

TEST(ReadersCompare, EveryBadFileOnEitherSideExitsTwoWithOneLine) {
  for (const BadFile& bad : bad_files()) {
    TempDir dir;
    const std::string good = write_run(dir.file("a.out"), 5, small_frames(5, 2));
    const std::string path = bad.make(dir);
    // --strict: by default a partial last frame is read up to it (ReadersCompare.APartialLastFrame...)
    for (const std::string& args : {"--strict " + shell_quoted(good) + " " + shell_quoted(path),
                                    "--strict " + shell_quoted(path) + " " + shell_quoted(good)}) {
      const SplitResult r = compare(args, dir);
      EXPECT_TRUE(refused_in_one_line(r, bad.says.front())) << bad.name << ": " << args;
      EXPECT_NE(r.err.find(path), std::string::npos) << bad.name << ": the message names the file: " << r.err;
    }
  }
}

TEST(ReadersCompare, APartialLastFrameIsComparedUpToItWithAWarningAndRefusedUnderStrict) {
  TempDir dir;
  const std::string whole = write_run(dir.file("whole.out"), 5, small_frames(5, 3));
  const std::string cut = write_file(dir.file("cut.out"), read_file(whole).substr(0, 18 + 2 * 60 + 25));
  const SplitResult r = compare(shell_quoted(whole) + " " + shell_quoted(cut), dir);
  EXPECT_EQ(r.exit_status, 0) << r.err;
  EXPECT_NE(r.err.find("sph-compare: warning: " + cut + ": ends in a partial frame"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("read its 2 whole frames and ignored the 25 of 60 bytes of frame 2"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("comparing the first 2"), std::string::npos) << r.err;
  EXPECT_FALSE(r.out.empty());
  EXPECT_TRUE(refused_in_one_line(compare("--strict " + shell_quoted(whole) + " " + shell_quoted(cut), dir),
                                  "truncated: 2 whole frames then 25 of 60 bytes"));
}

TEST(ReadersCompare, BadObservablesAndMismatchedCountsExitTwoWithOneLine) {
  TempDir dir;
  const std::string a = write_run(dir.file("a.out"), 5, small_frames(5, 3));
  const std::string six = write_run(dir.file("six.out"), 6, small_frames(6, 3));
  const std::string bad_csv = write_file(dir.file("bad.csv"), "frame,kinetic_energy\n0,1\n");
  const std::string runs = " " + shell_quoted(a) + " " + shell_quoted(a);
  const std::pair<std::string, std::string> cases[] = {
      {shell_quoted(a) + " " + shell_quoted(six), "A has n=5 particles, B has n=6: not the same scene/h"},
      {"--observables-a " + shell_quoted(dir.file("")) + runs, "is a directory, not an observables CSV file"},
      {"--observables-b " + shell_quoted(dir.file("none.csv")) + runs, "cannot open observables file"},
      {"--observables-a " + shell_quoted(bad_csv) + runs,
       "bad.csv line 1: the header has no 'potential_energy' column"},
  };
  for (const auto& [args, says] : cases) EXPECT_TRUE(refused_in_one_line(compare(args, dir), says)) << args;
}

// Two real runs that part ways (one perturbed), of different lengths: the streamed comparison is the
// whole-file one, field for field, and so is what the tool prints.
TEST(ReadersCompare, StreamingEqualsTheWholeFileComparisonOnSimulatorRuns) {
  TempDir dir;
  const std::string a = dir.file("a.out"), b = dir.file("b.out");
  for (const auto& [out, args] : {std::pair{a, "-F 20"}, std::pair{b, "-F 16 --perturb 1e-3"}}) {
    const CommandResult run = run_command(bin("sph-nostate") + " -s 0.1 " + args + " -o " + shell_quoted(out));
    ASSERT_EQ(run.exit_status, 0) << run.output;
  }
  CompareSettings settings;
  settings.h = 0.1;
  settings.horizon_threshold = 1e-4;
  Comparison whole = compare_runs(read_sphview(a), read_sphview(b), settings);
  SphViewReader ra(a), rb(b);
  Comparison streamed = compare_runs(ra, rb, settings);
  ASSERT_EQ(streamed.frames_compared(), 16u);
  ASSERT_EQ(whole.frames_compared(), 16u);
  EXPECT_EQ(streamed.frames_a, 20u);
  EXPECT_EQ(streamed.frames_b, 16u);
  EXPECT_EQ(streamed.horizon, whole.horizon);
  ASSERT_TRUE(streamed.horizon.has_value()) << "the perturbed run must part ways, or this compares zeros";
  EXPECT_GT(streamed.frames.back().rms, 0.0);
  for (std::size_t f = 0; f < 16; ++f) {
    const FrameComparison &s = streamed.frames[f], &w = whole.frames[f];
    for (const double FrameComparison::*field :
         {&FrameComparison::rms, &FrameComparison::max, &FrameComparison::com_diff, &FrameComparison::x_max_diff,
          &FrameComparison::com_a_x, &FrameComparison::com_b_y, &FrameComparison::pe_pos_rel})
      EXPECT_EQ(s.*field, w.*field) << "frame " << f;
    EXPECT_EQ(s.max_index, w.max_index) << "frame " << f;
  }
  whole.path_a = streamed.path_a = a;
  whole.path_b = streamed.path_b = b;
  EXPECT_EQ(comparison_json(streamed), comparison_json(whole));
  const SplitResult tool =
      compare("--json -s 0.1 --horizon-threshold 1e-4 " + shell_quoted(a) + " " + shell_quoted(b), dir);
  ASSERT_EQ(tool.exit_status, 0) << tool.err;
  EXPECT_EQ(tool.out, comparison_json(whole) + "\n");
}

TEST(ReadersCompare, StreamingRefusesBeforeReadingAFrame) {
  TempDir dir;
  SphViewReader five(write_run(dir.file("five.out"), 5, small_frames(5, 2)));
  SphViewReader six(write_run(dir.file("six.out"), 6, small_frames(6, 2)));
  EXPECT_THROW(compare_runs(five, six, CompareSettings{}), CompareError);
  EXPECT_EQ(five.frames_read(), 0u);
  EXPECT_EQ(six.frames_read(), 0u);
  SphViewReader none(write_file(dir.file("none.out"), header_with(5, 0)));
  EXPECT_THROW(compare_runs(five, none, CompareSettings{}), CompareError);
}

// ---- sph-convert ---------------------------------------------------------------------------------------

// What the test needs of VTK XML: an element's attributes and a named DataArray's numbers. Purpose-written
// for the files sph-convert writes (one element per tag, attributes in double quotes).
std::string attribute(const std::string& element, const std::string& name) {
  const std::string key = " " + name + "=\"";
  const std::size_t at = element.find(key);
  if (at == std::string::npos) return "";
  const std::size_t start = at + key.size();
  return element.substr(start, element.find('"', start) - start);
}

// Every <tag ...> element's text (up to its '>').
std::vector<std::string> elements(const std::string& xml, const std::string& tag) {
  std::vector<std::string> out;
  for (std::size_t at = xml.find("<" + tag + " "); at != std::string::npos; at = xml.find("<" + tag + " ", at + 1))
    out.push_back(xml.substr(at, xml.find('>', at) - at + 1));
  return out;
}

std::vector<double> data_array(const std::string& xml, const std::string& name) {
  for (std::size_t at = xml.find("<DataArray "); at != std::string::npos; at = xml.find("<DataArray ", at + 1)) {
    const std::size_t open_end = xml.find('>', at);
    if (attribute(xml.substr(at, open_end - at + 1), "Name") != name) continue;
    std::istringstream numbers(xml.substr(open_end + 1, xml.find("</DataArray>", open_end) - open_end - 1));
    std::vector<double> values;
    for (double v; numbers >> v;) values.push_back(v);
    return values;
  }
  return {};
}

struct VtkRun {
  std::string path, final_state;
  std::uint32_t n = 0;
  std::vector<std::vector<float>> frames;
};

// A small real run with its final state: Naive's dam at h = 0.1 (49 particles), 8 frames of 100 steps.
VtkRun simulator_run(const TempDir& dir) {
  VtkRun run;
  run.path = dir.file("dam.out");
  run.final_state = dir.file("dam.final.csv");
  const CommandResult r = run_command(bin("sph-naive") + " -s 0.1 -t 2e-4 -f 50 -F 8 -o " + shell_quoted(run.path) +
                                      " --final-state " + shell_quoted(run.final_state));
  EXPECT_EQ(r.exit_status, 0) << r.output;
  const SphViewFile file = read_sphview(run.path);
  run.n = file.n;
  run.frames = file.frames;
  return run;
}

TEST(Convert, WritesFramesThatParseBackToTheRunAndItsVelocityEstimate) {
  TempDir dir;
  const VtkRun run = simulator_run(dir);
  ASSERT_EQ(run.frames.size(), 8u);
  const std::string out = dir.file("vtk/nested");  // created, parents too
  const SplitResult r =
      run_split(bin("sph-convert") + " " + shell_quoted(run.path) + " --vtk " + shell_quoted(out) +
                    " --every 3 --dt 2e-4 --steps-per-frame=50 --final-state " + shell_quoted(run.final_state),
                dir);
  ASSERT_EQ(r.exit_status, 0) << r.err;
  EXPECT_EQ(r.err, "");

  // The collection: frames 0, 3, 6 and always the last, 7, at frame x 2e-4 x 50 = frame x 0.01 s.
  const std::string pvd = read_file(out + "/dam.pvd");
  const std::vector<std::string> datasets = elements(pvd, "DataSet");
  const std::size_t expected_frames[] = {0, 3, 6, 7};
  ASSERT_EQ(datasets.size(), 4u) << pvd;
  EXPECT_NE(pvd.find("<VTKFile type=\"Collection\""), std::string::npos);
  const double interval = 2e-4 * 50;
  for (std::size_t k = 0; k < 4; ++k) {
    const std::size_t f = expected_frames[k];
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05zu.vtp", f);
    EXPECT_EQ(attribute(datasets[k], "file"), name);
    EXPECT_NEAR(std::stod(attribute(datasets[k], "timestep")), static_cast<double>(f) * interval, 1e-12) << f;
  }
  std::size_t vtp_files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(out)) vtp_files += entry.path().extension() == ".vtp";
  EXPECT_EQ(vtp_files, 4u) << "one .vtp for every DataSet and no other";

  const std::size_t n = run.n;
  const std::size_t particle = 31;  // one that moves: the dam is falling and spreading
  for (const std::size_t f : expected_frames) {
    char name[32];
    std::snprintf(name, sizeof name, "/frame_%05zu.vtp", f);
    const std::string vtp = read_file(out + name);
    const std::vector<std::string> piece = elements(vtp, "Piece");
    ASSERT_EQ(piece.size(), 1u) << name;
    EXPECT_EQ(attribute(piece[0], "NumberOfPoints"), std::to_string(n));
    EXPECT_EQ(attribute(piece[0], "NumberOfVerts"), std::to_string(n)) << "a vertex per particle, or nothing shows";
    EXPECT_EQ(data_array(vtp, "connectivity").size(), n);
    EXPECT_EQ(data_array(vtp, "offsets").size(), n);

    // Points: the frame's positions, exactly (the shortest text that reads back as the same float), z = 0.
    const std::vector<double> points = data_array(vtp, "position");
    ASSERT_EQ(points.size(), 3 * n) << name;
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_EQ(static_cast<float>(points[3 * i]), run.frames[f][2 * i]) << name << " particle " << i;
      ASSERT_EQ(static_cast<float>(points[3 * i + 1]), run.frames[f][2 * i + 1]) << name << " particle " << i;
      ASSERT_EQ(points[3 * i + 2], 0.0);
    }

    // Velocity: central differences inside, one-sided at the ends, over the frame interval.
    const std::vector<double> velocity = data_array(vtp, "velocity"), speed = data_array(vtp, "speed");
    ASSERT_EQ(velocity.size(), 3 * n);
    ASSERT_EQ(speed.size(), n);
    const std::size_t earlier = f == 0 ? 0 : f - 1, later = f == 7 ? 7 : f + 1;
    const double span = static_cast<double>(later - earlier) * interval;
    for (std::size_t c = 0; c < 2; ++c) {
      const double expected =
          (double{run.frames[later][2 * particle + c]} - double{run.frames[earlier][2 * particle + c]}) / span;
      EXPECT_NEAR(velocity[3 * particle + c], expected, 1e-6 * std::fabs(expected) + 1e-9) << name << " comp " << c;
    }
    EXPECT_NE(velocity[3 * particle + 1], 0.0) << "a falling particle has a vertical velocity";
    EXPECT_EQ(velocity[3 * particle + 2], 0.0);
    EXPECT_NEAR(speed[particle], std::hypot(velocity[3 * particle], velocity[3 * particle + 1]), 1e-6);

    // The exact values only on the last frame, from the final-state file.
    const std::vector<double> exact = data_array(vtp, "velocity_exact"), density = data_array(vtp, "density");
    if (f != 7) {
      EXPECT_TRUE(exact.empty() && density.empty()) << name;
      continue;
    }
    ASSERT_EQ(exact.size(), 3 * n);
    ASSERT_EQ(density.size(), n);
    std::ifstream csv(run.final_state);
    std::string line;
    std::getline(csv, line);
    ASSERT_EQ(line, "id,x,y,vx,vy,rho,p");
    for (std::size_t i = 0; i <= particle; ++i) std::getline(csv, line);
    std::vector<double> row;
    std::istringstream fields(line);
    for (std::string field; std::getline(fields, field, ',');) row.push_back(std::stod(field));
    ASSERT_EQ(row.size(), 7u);
    EXPECT_EQ(static_cast<float>(exact[3 * particle]), static_cast<float>(row[3]));
    EXPECT_EQ(static_cast<float>(exact[3 * particle + 1]), static_cast<float>(row[4]));
    EXPECT_EQ(static_cast<float>(density[particle]), static_cast<float>(row[5]));
    EXPECT_EQ(static_cast<float>(row[1]), run.frames[7][2 * particle]) << "the final state is the last frame's";
  }

  // Every frame by default.
  const SplitResult all =
      run_split(bin("sph-convert") + " " + shell_quoted(run.path) + " --vtk " + shell_quoted(out + "/all"), dir);
  ASSERT_EQ(all.exit_status, 0) << all.err;
  EXPECT_EQ(elements(read_file(out + "/all/dam.pvd"), "DataSet").size(), 8u);
}

TEST(Convert, APartialLastFrameConvertsTheWholeFramesWithAWarning) {
  TempDir dir;
  const VtkRun run = simulator_run(dir);
  const std::string cut = write_file(dir.file("cut.out"), read_file(run.path).substr(0, 18 + 3 * 49 * 12 + 100));
  const std::string out = dir.file("vtk");
  // The cut copy has no sidecar: its parameters are given.
  const SplitResult r = run_split(
      bin("sph-convert") + " " + shell_quoted(cut) + " --dt 2e-4 --steps-per-frame 50 --vtk " + shell_quoted(out), dir);
  EXPECT_EQ(r.exit_status, 0) << r.err;
  EXPECT_TRUE(is_one_line(r.err)) << r.err;
  EXPECT_NE(r.err.find("sph-convert: warning: " + cut +
                       ": ends in a partial frame (a run stopped while writing "
                       "it?): read its 3 whole frames"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(std::filesystem::exists(out + "/frame_00002.vtp"));
  EXPECT_FALSE(std::filesystem::exists(out + "/frame_00003.vtp"));
}

TEST(Convert, HelpSaysTheVelocityIsAnEstimateFromFrames) {
  TempDir dir;
  const SplitResult r = run_split(bin("sph-convert") + " --help", dir);
  EXPECT_EQ(r.exit_status, 0);
  for (const char* words : {"Usage: sph-convert RUN.out --vtk DIR", "--dt", "--steps-per-frame", "--every",
                            "--final-state", "estimate from the frames", "central differences", "Exit status"})
    EXPECT_NE(r.out.find(words), std::string::npos) << words;
}

TEST(Convert, BadInputExitsTwoWithOneLineAndWritesNothing) {
  TempDir dir;
  const VtkRun run = simulator_run(dir);
  const std::string out = dir.file("out");
  const std::string file_as_dir = write_file(dir.file("plain-file"), "keep me");
  const std::string header_only = write_file(dir.file("header-only.out"), header_with(49, 0));
  const std::string truncated = write_file(dir.file("cut.out"), read_file(run.path).substr(0, 18 + 49 * 12 + 7));
  const std::string short_state = dir.file("short.csv");
  {
    std::ifstream in(run.final_state);
    std::ofstream cut(short_state);
    std::string line;
    for (int i = 0; i < 11 && std::getline(in, line); ++i) cut << line << "\n";  // the header and 10 rows
  }
  const std::string good = shell_quoted(run.path), vtk = " --vtk " + shell_quoted(out);
  const std::pair<std::string, std::string> cases[] = {
      {"", "expected one run file"},
      {good, "--vtk DIR is required"},
      {good + vtk + " --frobnicate", "unknown option '--frobnicate'"},
      {good + " --vtk", "--vtk needs a value"},
      {good + vtk + " --dt abc", "--dt got 'abc'"},
      {good + vtk + " --dt 0", "--dt got '0'; accepted: a time step > 0"},
      {good + vtk + " --dt=-1e-4", "--dt got '-1e-4'"},
      {good + vtk + " --steps-per-frame 1.5", "--steps-per-frame got '1.5'"},
      {good + vtk + " --every 0", "--every got '0'"},
      {good + " " + good + vtk, "expected one run file, RUN.out; got 2"},
      {shell_quoted(dir.file("missing.out")) + vtk, "cannot open: No such file or directory"},
      {shell_quoted(dir.file("")) + vtk, "is a directory, not an SPHView01 file"},
      {shell_quoted(truncated) + vtk + " --strict", "truncated: 1 whole frames then 7 of 588 bytes"},
      {shell_quoted(truncated) + vtk + " --final-state " + shell_quoted(run.final_state), "drop --final-state"},
      {shell_quoted(header_only) + vtk, "has no frame to convert"},
      {good + " --vtk " + shell_quoted(file_as_dir), "exists and is not a directory"},
      {good + vtk + " --final-state " + shell_quoted(short_state), "has 10 particle rows but the run has n = 49"},
      {good + vtk + " --final-state " + shell_quoted(dir.file("none.csv")), "cannot open"},
      {good + vtk + " --final-state " + shell_quoted(run.path), "line 1: the header has no 'id' column"},
  };
  for (const auto& [args, says] : cases) {
    const SplitResult r = run_split(bin("sph-convert") + " " + args, dir);
    EXPECT_EQ(r.exit_status, 2) << args << ": " << r.err;
    EXPECT_TRUE(is_one_line(r.err)) << args;
    EXPECT_EQ(r.err.rfind("sph-convert: error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(says), std::string::npos) << args << ": '" << says << "' not in " << r.err;
    EXPECT_EQ(r.out, "") << args;
    EXPECT_FALSE(std::filesystem::exists(out)) << args << ": written before refusing";
  }
  EXPECT_EQ(read_file(file_as_dir), "keep me");
}

// ---- fuzz ------------------------------------------------------------------------------------------------
// Seeded random mutation: fixed seeds, so a failure reproduces by running the test again; each failure
// names its seed and mutant. A few thousand small mutants: well under a second, a few under the sanitizers.

// Counts that break readers: 0, the edges of the signed and unsigned ranges, off by one from the truth.
constexpr std::uint32_t kHostileCounts[] = {0,          1,           2,           8,          10,
                                            0x7fffffff, 0x80000000u, 0xffffffffu, 0x15555555, 0x0aaaaaab};

Bytes mutate_binary(const Bytes& original, std::mt19937& rng) {
  Bytes bytes = original;
  auto pick = [&](std::size_t bound) { return std::uniform_int_distribution<std::size_t>(0, bound)(rng); };
  const std::size_t mutations = 1 + pick(2);
  for (std::size_t m = 0; m < mutations; ++m) {
    switch (pick(6)) {
      case 0:  // flip bits
        for (std::size_t k = 0, flips = 1 + pick(7); k < flips && !bytes.empty(); ++k)
          bytes[pick(bytes.size() - 1)] ^= static_cast<char>(1u << pick(7));
        break;
      case 1:  // a hostile count
        if (bytes.size() >= 14)
          put_u32(bytes, 10,
                  kHostileCounts[pick(std::size(kHostileCounts) - 1)] +
                      (pick(3) == 0 ? static_cast<std::uint32_t>(pick(2)) : 0u));
        break;
      case 2:  // a random count
        if (bytes.size() >= 14) put_u32(bytes, 10, static_cast<std::uint32_t>(rng()));
        break;
      case 3:  // truncate
        bytes.resize(pick(bytes.size()));
        break;
      case 4: {  // extend with random bytes
        for (std::size_t k = 0, more = 1 + pick(99); k < more; ++k) bytes.push_back(static_cast<char>(rng()));
        break;
      }
      case 5: {  // splice: a piece of the file copied elsewhere in it
        if (bytes.empty()) break;
        const std::size_t from = pick(bytes.size() - 1),
                          length = 1 + pick(std::min<std::size_t>(64, bytes.size() - from - 1));
        bytes.insert(pick(bytes.size()), bytes.substr(from, length));
        break;
      }
      default:  // overwrite a byte anywhere, the magic included
        if (!bytes.empty()) bytes[pick(bytes.size() - 1)] = static_cast<char>(rng());
    }
  }
  return bytes;
}

TEST(Fuzz, MutatedRunFilesAreReadOrRefusedNeverCrash) {
  TempDir dir;
  const std::string good = write_run(dir.file("good.out"), 9, small_frames(9, 4));
  const Bytes original = read_file(good);
  const std::string mutant = dir.file("mutant.out");
  std::map<std::string, std::size_t> outcomes;
  for (const std::uint32_t seed : {1u, 2u, 3u, 4u}) {
    std::mt19937 rng(seed);
    for (std::size_t i = 0; i < 1000; ++i) {
      write_file(mutant, mutate_binary(original, rng));
      const std::string where = "seed " + std::to_string(seed) + ", mutant " + std::to_string(i);
      try {
        SphViewReader reader(mutant);
        std::vector<float> xy;
        std::size_t frames = 0;
        while (reader.next_frame(xy)) {
          ASSERT_EQ(xy.size(), 2 * std::size_t{reader.n()}) << where;
          ++frames;
        }
        ASSERT_EQ(frames, reader.frames()) << where;
        // Accepted: its size must be exactly what the header says.
        ASSERT_EQ(file_size(mutant), 18 + 12 * std::uintmax_t{reader.n()} * frames) << where;
        ++outcomes["read"];
      } catch (const SphViewError& e) {
        ASSERT_EQ(std::string(e.what()).find('\n'), std::string::npos) << where << ": " << e.what();
        ++outcomes["refused by the reader"];
      } catch (const std::exception& e) {
        FAIL() << where << ": the reader threw something other than SphViewError: " << e.what();
      }
      try {
        SphViewReader a(good), b(mutant);
        const Comparison c = compare_runs(a, b, CompareSettings{});
        ASSERT_EQ(c.frames_compared(), std::min(a.frames(), b.frames())) << where;
        ++outcomes["compared"];
      } catch (const SphViewError&) {
      } catch (const CompareError&) {
        ++outcomes["refused by compare"];
      } catch (const std::exception& e) {
        FAIL() << where << ": compare threw something other than SphViewError / CompareError: " << e.what();
      }
      try {
        first_difference(good, mutant);
      } catch (const SphViewError&) {
      } catch (const std::exception& e) {
        FAIL() << where << ": first_difference threw " << e.what();
      }
    }
  }
  // The mutants reach every outcome: a fuzz test whose mutants were all refused at the magic would test
  // nothing past it.
  for (const char* outcome : {"read", "refused by the reader", "compared", "refused by compare"})
    EXPECT_GT(outcomes[outcome], 10u) << outcome;
}

std::string observables_text() {
  std::ostringstream out;
  out << "frame,t,n,com_x,com_y,kinetic_energy,potential_energy,x_max,rho_mean,rho_min,rho_max,rho_rel_rms\n";
  for (int f = 0; f < 6; ++f)
    out << f << "," << 0.01 * f << ",9,0.3,0.2," << 1e-3 * f << ",5.5,0.5,1000,990,1010,0.01\n";
  return out.str();
}

// Text mutations that reach the parser's checks: separators, signs, exponents, nan and inf, whole fields.
std::string mutate_text(const std::string& original, std::mt19937& rng) {
  static const char kAlphabet[] = "0123456789,,,\n\n-+.eEnaifx \r\"";
  static const char* const kFields[] = {"-1",   "1.5",   "1e9",        "nan",   "inf",   "-inf",
                                        "",     "00",    "4294967296", "1e308", "frame", "kinetic_energy",
                                        "0x10", "1e-400"};
  std::string text = original;
  auto pick = [&](std::size_t bound) { return std::uniform_int_distribution<std::size_t>(0, bound)(rng); };
  for (std::size_t m = 0, mutations = 1 + pick(3); m < mutations; ++m) {
    switch (pick(5)) {
      case 0:  // a character from the alphabet
        if (!text.empty()) text[pick(text.size() - 1)] = kAlphabet[pick(sizeof kAlphabet - 2)];
        break;
      case 1:  // a random byte
        if (!text.empty()) text[pick(text.size() - 1)] = static_cast<char>(rng());
        break;
      case 2:  // a field replaced by a hostile one
        if (const std::size_t comma = text.find(',', pick(text.size())); comma != std::string::npos) {
          const std::size_t end = text.find_first_of(",\n", comma + 1);
          text.replace(comma + 1, (end == std::string::npos ? text.size() : end) - comma - 1,
                       kFields[pick(std::size(kFields) - 1)]);
        }
        break;
      case 3:  // truncate
        text.resize(pick(text.size()));
        break;
      case 4: {  // splice a piece elsewhere (a line repeated, a header cut into a row)
        if (text.empty()) break;
        const std::size_t from = pick(text.size() - 1);
        text.insert(pick(text.size()), text.substr(from, 1 + pick(80)));
        break;
      }
      default:  // delete a range
        if (!text.empty()) text.erase(pick(text.size() - 1), 1 + pick(20));
    }
  }
  return text;
}

TEST(Fuzz, MutatedObservablesAreParsedOrRefusedNeverCrash) {
  const std::string original = observables_text();
  std::map<std::string, std::size_t> outcomes;
  for (const std::uint32_t seed : {11u, 12u, 13u, 14u}) {
    std::mt19937 rng(seed);
    for (std::size_t i = 0; i < 2500; ++i) {
      const std::string text = mutate_text(original, rng);
      const std::string where = "seed " + std::to_string(seed) + ", mutant " + std::to_string(i) + ":\n" + text;
      try {
        std::istringstream in(text);
        const ObservablesTable table = parse_observables_csv(in, "fuzz.csv");
        ASSERT_EQ(table.rows.size(), table.present.size()) << where;
        ASSERT_LE(table.frames(), 10'000'001u) << where;
        ++outcomes["parsed"];
      } catch (const CompareError& e) {
        ASSERT_EQ(std::string(e.what()).find("fuzz.csv"), 0u) << where << "\n" << e.what();
        ++outcomes["refused"];
      } catch (const std::exception& e) {
        FAIL() << where << "\nthrew something other than CompareError: " << e.what();
      }
    }
  }
  EXPECT_GT(outcomes["parsed"], 10u);
  EXPECT_GT(outcomes["refused"], 10u);
}

}  // namespace
}  // namespace sph::test
