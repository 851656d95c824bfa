// The command line: every starter flag and its default, our long options, and the refusal of bad input
// by the executable itself (exit 2, a message naming the flag, the value and the accepted range, and no
// work done: not even the output file is created).
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/observables.hpp"
#include "common/params.hpp"
#include "common/sphview.hpp"
#include "support.hpp"

namespace sph::test {
namespace {

CommandLine parse(std::vector<const char*> args) {
  args.insert(args.begin(), "sph-test");
  return parse_command_line(static_cast<int>(args.size()), args.data());
}

TEST(CommandLine, DefaultsAreTheStarters) {
  const Params p = parse({}).params;
  EXPECT_EQ(p.output, "run.out");
  EXPECT_EQ(p.frames, 400);
  EXPECT_EQ(p.steps_per_frame, 100);
  EXPECT_EQ(p.dt, 1e-4f);
  EXPECT_EQ(p.h, 5e-2f);
  EXPECT_EQ(p.rho0, 1000.0f);
  EXPECT_EQ(p.k, 1e3f);
  EXPECT_EQ(p.mu, 0.1f);
  EXPECT_EQ(p.g, 9.8f);
  EXPECT_EQ(p.scene, Scene::dam);
  EXPECT_EQ(p.total_steps(), 39901);
}

TEST(CommandLine, EveryStarterFlagSetsItsParameter) {
  const Params p = parse({"-o", "x.out", "-F", "7", "-f", "9", "-t", "2e-5", "-s", "0.02", "-d", "998", "-k", "500",
                          "-v", "0.25", "-g", "1.5"})
                       .params;
  EXPECT_EQ(p.output, "x.out");
  EXPECT_EQ(p.frames, 7);
  EXPECT_EQ(p.steps_per_frame, 9);
  EXPECT_EQ(p.dt, 2e-5f);
  EXPECT_EQ(p.h, 0.02f);
  EXPECT_EQ(p.rho0, 998.0f);
  EXPECT_EQ(p.k, 500.0f);
  EXPECT_EQ(p.mu, 0.25f);
  EXPECT_EQ(p.g, 1.5f);
}

TEST(CommandLine, LongOptionsAndAttachedValues) {
  const Params p = parse({"--output=y.out", "--frames", "3", "--steps-per-frame=4", "--dt", "1e-5", "--size=0.03",
                          "--scene", "drop", "--threads", "2", "--json", "--no-output", "-s0.04", "--gravity=-2"})
                       .params;
  EXPECT_EQ(p.output, "y.out");
  EXPECT_EQ(p.frames, 3);
  EXPECT_EQ(p.steps_per_frame, 4);
  EXPECT_EQ(p.dt, 1e-5f);
  EXPECT_EQ(p.h, 0.04f);  // the later -s0.04 wins over --size=0.03
  EXPECT_EQ(p.scene, Scene::drop);
  EXPECT_EQ(p.threads, 2);
  EXPECT_TRUE(p.json);
  EXPECT_FALSE(p.write_output);
  EXPECT_EQ(p.g, -2.0f);
  EXPECT_EQ(parse({"-h"}).request, Request::help);
  EXPECT_EQ(parse({"--list"}).request, Request::list);
}

TEST(CommandLine, HelpListsEveryFlagAndExitsZero) {
  const CommandResult r = run_command(bin("sph-naive") + " --help");
  EXPECT_EQ(r.exit_status, 0);
  for (const char* flag : {"-o", "-F", "-f", "-t", "-s", "-d", "-k", "-v", "-g", "-h", "--scene", "--threads", "--json",
                           "--no-output", "--evict-every", "--evict-margin"}) {
    EXPECT_NE(r.output.find(std::string("  ") + flag), std::string::npos) << flag << " missing from --help";
  }
}

TEST(CommandLine, ListPrintsTheRegistry) {
  const CommandResult r = run_command(bin("sph-naive") + " --list");
  EXPECT_EQ(r.exit_status, 0);
  for (const RungInfo& info : rung_catalogue())
    EXPECT_NE(r.output.find(info.ident + "\t" + info.report_name), std::string::npos);
}

struct BadInputCase {
  const char* args;
  const char* must_mention;  // the flag as the message names it
};

void PrintTo(const BadInputCase& c, std::ostream* os) { *os << "'" << c.args << "'"; }

class BadInputRefused : public ::testing::TestWithParam<BadInputCase> {};

TEST_P(BadInputRefused, ExitTwoWithAMessageAndNoOutputFile) {
  TempDir dir;
  const std::string out = dir.file("never.out");
  const CommandResult r = run_command(bin("sph-naive") + " -o " + out + " " + GetParam().args);
  EXPECT_EQ(r.exit_status, 2) << r.output;
  EXPECT_NE(r.output.find("error"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(GetParam().must_mention), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out)) << "work started before the refusal";
}

INSTANTIATE_TEST_SUITE_P(
    Spec8, BadInputRefused,
    ::testing::Values(
        BadInputCase{"-s 0", "-s (particle size h) got '0'; accepted: 0 < h <= 1"},
        BadInputCase{"-s -0.05", "0 < h <= 1"}, BadInputCase{"-s 1.5", "0 < h <= 1"},
        BadInputCase{"-s abc", "-s got 'abc'"}, BadInputCase{"-s 0.05x", "-s got '0.05x'"},
        BadInputCase{"-s ''", "-s got ''"}, BadInputCase{"-s nan", "finite"}, BadInputCase{"-s inf", "finite"},
        BadInputCase{"-t 0", "dt > 0"}, BadInputCase{"-t -1e-4", "dt > 0"},
        BadInputCase{"-t 1e-4junk", "-t got '1e-4junk'"}, BadInputCase{"-F 0", "-F (frames) got '0'"},
        BadInputCase{"-F 1.5", "-F got '1.5'"}, BadInputCase{"-F 99999999999", "below 2^31"},
        BadInputCase{"-f 0", "-f (steps per frame)"}, BadInputCase{"-f -3", "-f (steps per frame)"},
        BadInputCase{"-d 0", "rho0 > 0"}, BadInputCase{"-d -1000", "rho0 > 0"}, BadInputCase{"-k -1", "k >= 0"},
        BadInputCase{"-v -0.1", "mu >= 0"}, BadInputCase{"-g 1e39", "float range"},
        BadInputCase{"-s 1e-5", "fit memory"}, BadInputCase{"--threads 0", "--threads"},
        BadInputCase{"--scene lake", "--scene got 'lake'"}, BadInputCase{"--bogus", "unknown option"},
        BadInputCase{"-s", "-s needs a value"}, BadInputCase{"--json=yes", "takes no value"},
        BadInputCase{"--perturb -1e-6", "0 <= EPS <= 0.5"}, BadInputCase{"--perturb 1", "0 <= EPS"},
        BadInputCase{"--seed -2", "[0, 2^32)"}, BadInputCase{"--scene blob -g 3", "is weightless"},
        BadInputCase{"--observables /nonexistent-dir/o.csv", "--observables '/nonexistent-dir/o.csv' cannot be"},
        BadInputCase{"--final-state /nonexistent-dir/f.csv", "--final-state '/nonexistent-dir/f.csv' cannot"},
        BadInputCase{"--final-state /", "'/' cannot be written: it is a directory"},
        BadInputCase{"--spacing-ratio 0.5", "1 <= R <= 4"}, BadInputCase{"--spacing-ratio 5", "1 <= R"},
        BadInputCase{"--spacing-ratio nan", "finite"},
        BadInputCase{"--evict-every 0", "--evict-every got '0'; accepted: an integer 1 <= K <= 100000"},
        BadInputCase{"--evict-every 2.5", "--evict-every got '2.5'"},
        BadInputCase{"--evict-every 100001", "1 <= K <= 100000"},
        BadInputCase{"--evict-margin -0.1", "--evict-margin got '-0.1'; accepted: 0 <= M <= 2"},
        BadInputCase{"--evict-margin 2.5", "0 <= M <= 2"}, BadInputCase{"--evict-margin nan", "finite"}));

// --spacing-ratio 1.3 spelled out is the starter's run, byte for byte; another ratio is another run.
TEST(CommandLine, TheStartersSpacingRatioSpelledOutIsTheDefaultRun) {
  TempDir dir;
  auto run = [&](const std::string& args, const std::string& name) {
    const CommandResult r = run_command(bin("sph-nostate") + " -F 3 -f 10 -o " + dir.file(name) + " " + args);
    EXPECT_EQ(r.exit_status, 0) << r.output;
    return read_sphview(dir.file(name));
  };
  const SphViewFile plain = run("", "plain.out"), spelled = run("--spacing-ratio 1.3", "spelled.out");
  const SphViewFile packed = run("--spacing-ratio 2", "packed.out");
  EXPECT_EQ(plain.frames, spelled.frames);
  EXPECT_GT(packed.n, 2 * plain.n);
}

// --perturb moves frame 0 by at most eps spacings, the same seed gives the same file, another seed another.
TEST(CommandLine, PerturbationIsBoundedAndReproducible) {
  TempDir dir;
  auto frames_of = [&](const std::string& args, const std::string& name) {
    const CommandResult r = run_command(bin("sph-nostate") + " -F 2 -f 10 -o " + dir.file(name) + " " + args);
    EXPECT_EQ(r.exit_status, 0) << r.output;
    return read_sphview(dir.file(name)).frames;
  };
  const auto plain = frames_of("", "plain.out");
  const auto a = frames_of("--perturb 1e-3 --seed 5", "a.out");
  const auto b = frames_of("--perturb 1e-3 --seed 5", "b.out");
  const auto c = frames_of("--perturb 1e-3 --seed 6", "c.out");
  ASSERT_EQ(plain.size(), 2u);
  EXPECT_EQ(a, b);
  EXPECT_NE(a[0], c[0]);
  const double spacing = static_cast<float>(0.05f / 1.3);
  double largest = 0;
  for (std::size_t i = 0; i < plain[0].size(); ++i)
    largest = std::max(largest, std::abs(double(a[0][i]) - double(plain[0][i])));
  EXPECT_GT(largest, 0.5e-3 * spacing);
  EXPECT_LE(largest, 1e-3 * spacing * (1 + 1e-6) + 1e-7);
}

TEST(CommandLine, UnopenableOutputFileIsRefusedWithExitTwo) {
  const CommandResult r = run_command(bin("sph-naive") + " -o /nonexistent-dir/sub/run.out");
  EXPECT_EQ(r.exit_status, 2) << r.output;
  EXPECT_NE(r.output.find("-o (output file) '/nonexistent-dir/sub/run.out' cannot be written"), std::string::npos)
      << r.output;
}

// A device that is full (/dev/full fails every write with ENOSPC): one line naming the file, the frame and the
// reason, exit 4 (not 2: the input was good, the output could not be written).
TEST(CommandLine, AFullDiskIsOneLineNamingTheFrameAndExitFour) {
  const CommandResult r = run_command(bin("sph-naive") + " -s 0.1 -F 4 -o /dev/full");
  EXPECT_EQ(r.exit_status, 4) << r.output;
  EXPECT_NE(r.output.find("sph-naive: error: cannot write frame 0 to '/dev/full': No space left on device"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  // the CSV outputs too: each a line naming its flag, exit 4 (--observables was written without a word before)
  const std::pair<const char*, const char*> csv_outputs[] = {
      {"--observables", "cannot write the header to '/dev/full' (--observables): No space left on device"},
      {"--final-state", "cannot write the final state to '/dev/full' (--final-state): No space left on device"}};
  for (const auto& [flag, says] : csv_outputs) {
    const CommandResult csv = run_command(bin("sph-naive") + " -s 0.1 -F 4 --no-output " + flag + " /dev/full");
    EXPECT_EQ(csv.exit_status, 4) << flag << ": " << csv.output;
    EXPECT_NE(csv.output.find(says), std::string::npos) << csv.output;
    EXPECT_EQ(std::count(csv.output.begin(), csv.output.end(), '\n'), 1) << csv.output;
  }
}

// A file system that fills up part-way: the run stops at the frame that does not fit, the file is cut back to
// the frames before it, which are the uncut run's bytes. Needs root to mount a small tmpfs; skips without it.
TEST(CommandLine, AFileSystemThatFillsUpKeepsTheWholeFramesBeforeIt) {
  if (geteuid() != 0) GTEST_SKIP() << "mounting a small tmpfs needs root";
  TempDir dir;
  const std::string mount_point = dir.file("small");
  std::filesystem::create_directory(mount_point);
  // 12 KiB: one 4 KiB page for the run's sidecar (run.out.json, written first), two for its frames.
  const CommandResult mounted = run_command("mount -t tmpfs -o size=12k tmpfs " + mount_point);
  if (mounted.exit_status != 0) GTEST_SKIP() << "cannot mount a tmpfs here: " << mounted.output;
  const std::string full_run = dir.file("full.out"), cut_run = mount_point + "/run.out";
  ASSERT_EQ(run_command(bin("sph-naive") + " -s 0.1 -F 40 -f 10 -o " + full_run).exit_status, 0);
  const CommandResult r = run_command(bin("sph-naive") + " -s 0.1 -F 40 -f 10 -o " + cut_run);
  const std::size_t frame_bytes = 49 * 12, whole = (8192 - 18) / frame_bytes;  // 13 frames of 49 particles fit
  EXPECT_EQ(r.exit_status, 4) << r.output;
  EXPECT_NE(r.output.find("cannot write frame " + std::to_string(whole) + " to '" + cut_run +
                          "': No space left on device; the " + std::to_string(whole) + " frames before it are whole"),
            std::string::npos)
      << r.output;
  const SphViewFile kept = read_sphview(cut_run);  // strict: no partial frame left behind
  const SphViewFile all = read_sphview(full_run);
  EXPECT_EQ(kept.frames.size(), whole);
  EXPECT_EQ(kept.frames, std::vector<std::vector<float>>(all.frames.begin(), all.frames.begin() + whole));
  run_command("umount " + mount_point);
}

// SIGTERM and SIGINT stop a run at the next step boundary: one line with the step reached and the frames kept,
// exit 128 + the signal, and a file of whole frames only, the first frames of the same run left to finish.
TEST(CommandLine, SigtermAndSigintStopAtAStepBoundaryWithWholeFrames) {
  for (const int signal : {SIGTERM, SIGINT}) {
    TempDir dir;
    const std::string out = dir.file("stopped.out"), err = dir.file("err.txt");
    const std::string command = "exec " + bin("sph-naive") + " -s 0.05 -F 1000000 -f 10 -o " + out + " 2> " + err;
    const char* argv[] = {"sh", "-c", command.c_str(), nullptr};
    pid_t pid = 0;
    ASSERT_EQ(posix_spawnp(&pid, "sh", nullptr, nullptr, const_cast<char* const*>(argv), environ), 0);
    // Wait until a few frames are out (the run would take hours), then signal it.
    for (int i = 0; i < 200 && (!std::filesystem::exists(out) || std::filesystem::file_size(out) < 18 + 5 * 169 * 12);
         ++i)
      usleep(20000);
    ASSERT_EQ(kill(pid, signal), 0);
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status)) << "killed by the signal, not stopped by it";
    EXPECT_EQ(WEXITSTATUS(status), 128 + signal);
    std::ifstream in(err);
    const std::string said((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(std::count(said.begin(), said.end(), '\n'), 1) << said;
    EXPECT_NE(
        said.find(std::string("sph-naive: stopped by ") + (signal == SIGTERM ? "SIGTERM" : "SIGINT") + " at step "),
        std::string::npos)
        << said;
    const SphViewFile stopped = read_sphview(out);  // strict: whole frames only
    ASSERT_GE(stopped.frames.size(), 5u);
    EXPECT_NE(said.find(std::to_string(stopped.frames.size()) + " whole frames in " + out + "; exit " +
                        std::to_string(128 + signal)),
              std::string::npos)
        << said;
    const std::string finished = dir.file("finished.out");
    ASSERT_EQ(
        run_command(bin("sph-naive") + " -s 0.05 -F " + std::to_string(stopped.frames.size()) + " -f 10 -o " + finished)
            .exit_status,
        0);
    EXPECT_EQ(stopped.frames, read_sphview(finished).frames);
  }
}

// Every output path is checked before any is created: whichever of the three is bad, none of the other two
// is left behind (a run refused for --final-state once left the --observables file it had already opened).
TEST(CommandLine, OneUnwritableOutputLeavesNoOtherOutputBehind) {
  const char* const flags[] = {"-o", "--observables", "--final-state"};
  for (const char* bad : flags) {
    TempDir dir;
    std::string args;
    std::vector<std::string> good;
    for (const char* flag : flags) {
      const std::string path = std::string(flag) == bad ? "/nonexistent-dir/x" : dir.file(std::string(flag + 1) + ".f");
      if (std::string(flag) != bad) good.push_back(path);
      args += std::string(" ") + flag + " " + path;
    }
    const CommandResult r = run_command(bin("sph-naive") + " -F 2" + args);
    EXPECT_EQ(r.exit_status, 2) << bad << ": " << r.output;
    EXPECT_NE(
        r.output.find(std::string(bad) + (std::string(bad) == "-o" ? " (output file)" : "") + " '/nonexistent-dir/x'"),
        std::string::npos)
        << r.output;
    for (const std::string& path : good) EXPECT_FALSE(std::filesystem::exists(path)) << bad << " left " << path;
  }
}

// The check refuses what it must and passes what it must not refuse: a new file in a writable directory, an
// existing writable file (replaced by the run), a bare file name in the working directory.
TEST(CommandLine, CreatableCheckPassesGoodPaths) {
  TempDir dir;
  EXPECT_NO_THROW(check_creatable(dir.file("new.csv"), "--observables"));
  EXPECT_FALSE(std::filesystem::exists(dir.file("new.csv"))) << "the check created the file";
  { std::ofstream(dir.file("old.csv")) << "x"; }
  EXPECT_NO_THROW(check_creatable(dir.file("old.csv"), "--observables"));
  EXPECT_NO_THROW(check_creatable("relative-name.csv", "-o"));
  EXPECT_THROW(check_creatable(dir.file("old.csv") + "/below-a-file", "-o"), std::runtime_error);
  EXPECT_THROW(check_creatable("", "-o"), std::runtime_error);
}

}  // namespace
}  // namespace sph::test
