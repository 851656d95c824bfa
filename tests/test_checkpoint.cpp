// Checkpoint and restart (docs/checks.md, "Checkpoint and restart"). In-process: every rung of both models, in each
// precision it is built in, at 1 and 2 threads, saved part-way through a run and resumed in a fresh instance, must go
// on bit for bit as the run that was never interrupted. Through the executables: a run cut after its checkpoint, or
// killed, or stopped by SIGTERM, restarted, ends byte for byte as the uninterrupted run; and every checkpoint or
// output that cannot be continued is refused in one line, exit 2, nothing changed.
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>

#include "common/checkpoint.hpp"
#include "common/wcsph.hpp"
#include "support.hpp"

namespace sph::test {
namespace {

struct Case {
  std::string ident;
  bool f64;
  int threads;
};

std::string case_name(const ::testing::TestParamInfo<Case>& info) {
  return info.param.ident + (info.param.f64 ? "_f64" : "") + "_t" + std::to_string(info.param.threads);
}

std::vector<Case> every_rung_precision_and_thread_count() {
  std::vector<Case> cases;
  for (const RungEntry& entry : all_rungs())
    for (bool f64 : {false, true})
      if (!f64 || entry.make_double)
        for (int threads : {1, 2})
          if (threads == 1 || entry.info->kind == RungKind::parallel)
            cases.push_back({entry.info->ident, f64, threads});
  return cases;
}

// A moving start, so that the lists are rebuilt and particles change boxes on both sides of the cut: the starter's
// fallen dam, or the wcsph dam a few hundred steps on.
Params params_for(const RungEntry& entry) {
  Params p;
  if (gate_model(entry.info->gate) == Model::wcsph) p.use_wcsph();
  return p;
}

template <class Real>
const ParticleState<Real>& moving_start(const Params& p) {
  static std::map<Model, ParticleState<Real>> cache;
  auto found = cache.find(p.model);
  if (found != cache.end()) return found->second;
  ParticleState<Real> start;
  if (p.model == Model::starter) {
    start = fallen_dam<Real>(p, 1500);
  } else {
    start = wcsph_initial_state<Real>(p);
  }
  return cache.emplace(p.model, std::move(start)).first->second;
}

struct Ending {
  std::vector<float> frame;
  ParticleState<double> state;  // every field, widened: compared bit for bit through the same conversion
  double rebuilds = -1;         // the rung's rebuilds_total (or regrids_total) at the end, -1 when it has none
};

template <class Real>
Ending ending_of(Simulation<Real>& sim) {
  Ending e;
  sim.positions(e.frame);
  ParticleState<Real> s;
  sim.store(s);
  e.state = convert_state<double>(s);
  const Counters c = sim.counters();
  for (const char* name : {"rebuilds_total", "regrids_total"})
    if (c.count(name)) e.rebuilds = c.at(name);
  return e;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

class Resume : public ::testing::TestWithParam<Case> {
 protected:
  template <class Real>
  void resumes_bit_for_bit() {
    const Case c = GetParam();
    const RungEntry& entry = rung_entry(c.ident);
    ThreadCount threads;
    threads.set(c.threads);
    const Params p = params_for(entry);
    const ParticleState<Real>& start = moving_start<Real>(p);
    constexpr int kBefore = 173, kAfter = 260;  // cuts between rebuilds and between Evict's re-grids
    PhaseTimes times;

    auto whole = make_rung<Real>(entry, p);
    whole->load(start);
    for (int step = 0; step < kBefore; ++step) ASSERT_FALSE(timed_step(*whole, step == 0, p.dt, times)) << step;
    SnapshotWriter saved;
    whole->save(saved);
    const double rebuilds_at_cut = ending_of(*whole).rebuilds;
    for (int step = 0; step < kAfter; ++step) ASSERT_FALSE(timed_step(*whole, false, p.dt, times)) << step;
    const Ending uninterrupted = ending_of(*whole);

    auto resumed = make_rung<Real>(entry, p);
    SnapshotReader reader(saved.bytes());
    resumed->resume(reader);
    reader.finish();
    for (int step = 0; step < kAfter; ++step) ASSERT_FALSE(timed_step(*resumed, false, p.dt, times)) << step;
    const Ending restarted = ending_of(*resumed);

    ASSERT_EQ(uninterrupted.frame.size(), restarted.frame.size());
    EXPECT_EQ(std::memcmp(uninterrupted.frame.data(), restarted.frame.data(), restarted.frame.size() * sizeof(float)),
              0)
        << "the positions differ after the restart";
    for (auto field : {&ParticleState<double>::rho, &ParticleState<double>::x, &ParticleState<double>::v,
                       &ParticleState<double>::vh, &ParticleState<double>::a})
      EXPECT_TRUE(same_bits(uninterrupted.state.*field, restarted.state.*field)) << "a field of the state differs";
    // The cut fell between rebuilds, with rebuilds after it: the continuation had to rebuild from what was saved.
    if (uninterrupted.rebuilds >= 0) {
      EXPECT_GT(rebuilds_at_cut, 1) << "the run before the cut did not rebuild: make kBefore longer";
      EXPECT_GT(uninterrupted.rebuilds, rebuilds_at_cut) << "no rebuild after the cut: make kAfter longer";
    }
  }
};

TEST_P(Resume, EveryRungResumesBitForBit) {
  if (GetParam().f64)
    resumes_bit_for_bit<double>();
  else
    resumes_bit_for_bit<float>();
}

INSTANTIATE_TEST_SUITE_P(Snapshot, Resume, ::testing::ValuesIn(every_rung_precision_and_thread_count()), case_name);

// The check can fail: a history-dependent rung resumed from its state alone (the default save and resume, which
// suffice for the state-vector rungs) goes on in another memory order, so another summation order, other bits.
TEST(CheckpointControl, TheStateAloneDoesNotResumeARungWhoseOrderHasAHistory) {
  const Params p;
  const ParticleState<float>& start = moving_start<float>(p);
  PhaseTimes times;
  auto whole = make_rung<float>(rung_entry("nostate"), p);
  whole->load(start);
  for (int step = 0; step < 173; ++step) ASSERT_FALSE(timed_step(*whole, step == 0, p.dt, times));
  SnapshotWriter saved;
  whole->Simulation<float>::save(saved);  // the default: the state in original order
  for (int step = 0; step < 260; ++step) ASSERT_FALSE(timed_step(*whole, false, p.dt, times));
  auto resumed = make_rung<float>(rung_entry("nostate"), p);
  SnapshotReader reader(saved.bytes());
  resumed->Simulation<float>::resume(reader);
  for (int step = 0; step < 260; ++step) ASSERT_FALSE(timed_step(*resumed, false, p.dt, times));
  std::vector<float> a, b;
  whole->positions(a);
  resumed->positions(b);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_NE(std::memcmp(a.data(), b.data(), a.size() * sizeof(float)), 0);
}

// A snapshot that does not hold what the rung reads is refused, not read past its end.
TEST(CheckpointControl, ASnapshotCutShortOrWithBytesLeftOverIsRefused) {
  const Params p;
  auto sim = make_rung<float>(rung_entry("rows"), p);
  sim->load(moving_start<float>(p));
  SnapshotWriter saved;
  sim->save(saved);
  const std::string& bytes = saved.bytes();
  for (std::size_t cut : {std::size_t{0}, std::size_t{7}, bytes.size() / 2, bytes.size() - 1}) {
    const std::string shorter = bytes.substr(0, cut);
    SnapshotReader reader(shorter);
    auto fresh = make_rung<float>(rung_entry("rows"), p);
    EXPECT_THROW(fresh->resume(reader), SnapshotError) << cut;
  }
  const std::string longer = bytes + "x";
  SnapshotReader reader(longer);
  auto fresh = make_rung<float>(rung_entry("rows"), p);
  fresh->resume(reader);
  EXPECT_THROW(reader.finish(), SnapshotError);
}

// What the executables cannot be made to show without a second build: a checkpoint of another build, or of the
// other model, is refused by name (the header is covered by the checksum, so it cannot be edited in a test).
TEST(CheckpointControl, AnotherBuildOrModelIsRefusedByName) {
  Params p;
  const CheckpointInfo here{"rows", "float", build_identity(), checkpoint_parameters(p), 169};
  auto refusal = [&](const CheckpointInfo& saved) {
    try {
      check_continues(saved, here, p, "x.ckpt");
    } catch (const BadInput& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(refusal(here), "accepted");
  CheckpointInfo other_build = here;
  other_build.build = "g++ 11.4.0, Release: -O3";
  EXPECT_NE(refusal(other_build).find("written by another build (g++ 11.4.0, Release: -O3"), std::string::npos)
      << refusal(other_build);
  Params wcsph = p;
  wcsph.use_wcsph();
  CheckpointInfo other_model = here;
  other_model.parameters = checkpoint_parameters(wcsph);
  EXPECT_NE(refusal(other_model).find("had -t "), std::string::npos) << refusal(other_model);  // the first to differ
  other_model.parameters = checkpoint_parameters(p);
  other_model.parameters.replace(other_model.parameters.find("--physics starter"), 17, "--physics wcsph");
  EXPECT_NE(refusal(other_model).find("had --physics wcsph; this one has --physics starter"), std::string::npos)
      << refusal(other_model);
  CheckpointInfo other_n = here;
  other_n.n = 170;
  EXPECT_NE(refusal(other_n).find("holds 170 particles; this run places 169"), std::string::npos);
}

// ---- through the executables ------------------------------------------------------------------------

std::string contents(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void cut_to(const std::string& path, std::uintmax_t size) { std::filesystem::resize_file(path, size); }

struct ExeCase {
  std::string exe;   // sph-<ident>[-f64]
  std::string args;  // the scene and size
};

// One rung of each family and precision, each model; every rung's snapshot is the in-process suite's.
const std::vector<ExeCase> kExeCases = {
    {"sph-naive", "-s 0.05"}, {"sph-nostate-f64", "-s 0.05"}, {"sph-loadbal", "-s 0.05"}, {"sph-evict", "-s 0.05"},
    {"sph-rows", "-s 0.04"},  {"sph-mpi", "-s 0.04"},         {"sph-wcsph", "-s 0.05"},   {"sph-wcsphpar", "-s 0.04"},
};

// A run that wrote past its last checkpoint and was then cut anywhere (as a kill leaves it: frames and rows after the
// checkpoint, the last one partial), restarted, on another thread count, ends as the uninterrupted run: -o and
// --observables byte for byte.
TEST(Restart, ARunCutAfterItsCheckpointEndsByteForByteAsTheUninterruptedOne) {
  for (const ExeCase& c : kExeCases) {
    TempDir dir;
    const std::string common = bin(c.exe) + " " + c.args + " -F 12 -f 50";
    const std::string a = dir.file("a.out"), b = dir.file("b.out"), ckpt = dir.file("b.ckpt");
    ASSERT_EQ(run_command(common + " --threads 2 -o " + a + " --observables " + a + ".csv").exit_status, 0) << c.exe;
    const CommandResult wrote = run_command(common + " --threads 2 -o " + b + " --observables " + b + ".csv" +
                                            " --checkpoint " + ckpt + " --checkpoint-every 235");
    ASSERT_EQ(wrote.exit_status, 0) << c.exe << ": " << wrote.output;
    // The last checkpoint: after step 470, frames 0-9 whole (frame f follows step 1 + 50 f).
    const std::string header = contents(ckpt).substr(0, 200);
    EXPECT_NE(header.find("\nsteps 470\nframes 10\n"), std::string::npos) << header;
    const std::uintmax_t frame = (file_size(b) - 18) / 12;
    cut_to(b, 18 + 10 * frame + frame / 2);
    cut_to(b + ".csv", file_size(b + ".csv") - 40);
    const CommandResult resumed = run_command(common + " --threads 1 -o " + b + " --observables " + b + ".csv" +
                                              " --checkpoint " + ckpt + " --restart " + ckpt);
    ASSERT_EQ(resumed.exit_status, 0) << c.exe << ": " << resumed.output;
    EXPECT_NE(resumed.output.find("steps (from step 470)"), std::string::npos) << resumed.output;
    EXPECT_EQ(sha256_of(a), sha256_of(b)) << c.exe;
    EXPECT_EQ(contents(a + ".csv"), contents(b + ".csv")) << c.exe;
  }
}

// A real kill -9 at an arbitrary moment (after the first checkpoint is in place): the restart, given a -F of its own,
// ends as an uninterrupted run of that length.
TEST(Restart, ARunKilledWithSigkillRestartsFromItsLastCheckpoint) {
  TempDir dir;
  const std::string out = dir.file("killed.out"), ckpt = dir.file("killed.ckpt");
  const std::string run =
      bin("sph-nostate") + " -s 0.02 -f 20 -o " + out + " --checkpoint " + ckpt + " --checkpoint-every 70";
  const std::string command = "exec " + run + " -F 1000000 2> /dev/null";
  const char* argv[] = {"sh", "-c", command.c_str(), nullptr};
  pid_t pid = 0;
  ASSERT_EQ(posix_spawnp(&pid, "sh", nullptr, nullptr, const_cast<char* const*>(argv), environ), 0);
  for (int i = 0; i < 500 && !std::filesystem::exists(ckpt); ++i) usleep(10000);
  usleep(100000);
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status));
  const Checkpoint saved = read_checkpoint(ckpt);
  ASSERT_GE(saved.info.frames, 1);
  const std::string frames = std::to_string(saved.info.frames + 4);
  const CommandResult resumed = run_command(run + " -F " + frames + " --restart " + ckpt);
  ASSERT_EQ(resumed.exit_status, 0) << resumed.output;
  const std::string whole = dir.file("whole.out");
  ASSERT_EQ(run_command(bin("sph-nostate") + " -s 0.02 -f 20 -F " + frames + " -o " + whole).exit_status, 0);
  EXPECT_EQ(sha256_of(whole), sha256_of(out));
}

// SIGTERM with --checkpoint: one line that names the checkpoint and the command that resumes the run; that command
// finishes it as the uninterrupted run.
TEST(Restart, SigtermWritesACheckpointAndSaysHowToResume) {
  TempDir dir;
  const std::string out = dir.file("stopped.out"), err = dir.file("err.txt"), ckpt = dir.file("stop.ckpt");
  const std::string run = bin("sph-naive") + " -s 0.03 -F 120 -f 10 -o " + out + " --checkpoint " + ckpt;
  const std::string command = "exec " + run + " 2> " + err;
  const char* argv[] = {"sh", "-c", command.c_str(), nullptr};
  pid_t pid = 0;
  ASSERT_EQ(posix_spawnp(&pid, "sh", nullptr, nullptr, const_cast<char* const*>(argv), environ), 0);
  for (int i = 0; i < 500 && (!std::filesystem::exists(out) || file_size(out) < 18 + 3 * 12 * 400); ++i) usleep(10000);
  ASSERT_EQ(kill(pid, SIGTERM), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 143);
  const std::string said = contents(err);
  EXPECT_EQ(std::count(said.begin(), said.end(), '\n'), 1) << said;
  const std::size_t at = said.find("; resume with: "), end = said.find("; exit 143");
  ASSERT_NE(at, std::string::npos) << said;
  ASSERT_NE(end, std::string::npos) << said;
  EXPECT_NE(said.find("checkpoint " + ckpt), std::string::npos) << said;
  const std::string resume = said.substr(at + 15, end - at - 15);
  EXPECT_NE(resume.find("--restart " + ckpt), std::string::npos) << resume;
  const CommandResult resumed = run_command(resume);
  ASSERT_EQ(resumed.exit_status, 0) << resume << "\n" << resumed.output;
  const std::string whole = dir.file("whole.out");
  ASSERT_EQ(run_command(bin("sph-naive") + " -s 0.03 -F 120 -f 10 -o " + whole).exit_status, 0);
  EXPECT_EQ(sha256_of(whole), sha256_of(out));
}

// Every checkpoint or output that this run cannot continue: one line naming what is wrong, exit 2, and neither the
// output nor the checkpoint changed.
TEST(Restart, WhatCannotBeContinuedIsRefusedInOneLineWithNothingChanged) {
  TempDir dir;
  const std::string out = dir.file("run.out"), ckpt = dir.file("run.ckpt"), obs = dir.file("run.csv");
  const std::string base = " -s 0.05 -F 8 -f 50";
  ASSERT_EQ(run_command(bin("sph-rows") + base + " -o " + out + " --checkpoint " + ckpt + " --checkpoint-every 120")
                .exit_status,
            0);
  const std::string good = contents(ckpt);
  auto variant = [&](const std::string& name, const std::string& bytes) {
    std::ofstream(dir.file(name), std::ios::binary) << bytes;
    return dir.file(name);
  };
  std::string flipped = good;
  flipped[flipped.size() / 2] ^= 1;
  const std::string other_n = dir.file("other.out");
  ASSERT_EQ(run_command(bin("sph-rows") + " -s 0.04 -F 8 -f 50 -o " + other_n).exit_status, 0);
  const struct {
    std::string command;
    std::string says;
  } refused[] = {
      {bin("sph-naive") + base + " -o " + out + " --restart " + ckpt, "written by rung rows (float)"},
      {bin("sph-rows") + " -s 0.04 -F 8 -f 50 -o " + out + " --restart " + ckpt, "had -s 0.05; this one has -s 0.04"},
      {bin("sph-rows") + base + " --skin 0.5 -o " + out + " --restart " + ckpt, "had --skin 0.3"},
      {bin("sph-rows") + " -s 0.05 -F 3 -f 50 -o " + out + " --restart " + ckpt, "more than -F 3"},
      {bin("sph-rows") + base + " -f 40 -o " + out + " --restart " + ckpt, "had -f 50"},
      {bin("sph-rows") + base + " -o " + out + " --restart " + variant("flip.ckpt", flipped), "corrupted"},
      {bin("sph-rows") + base + " -o " + out + " --restart " + variant("cut.ckpt", good.substr(0, good.size() - 9)),
       "cut short"},
      {bin("sph-rows") + base + " -o " + out + " --restart " + variant("empty.ckpt", ""), "not a checkpoint"},
      {bin("sph-rows") + base + " -o " + out + " --restart " + out, "not a checkpoint"},
      {bin("sph-rows") + base + " -o " + out + " --restart " + dir.file("missing.ckpt"), "cannot open it"},
      {bin("sph-rows") + base + " -o " + dir.file("missing.out") + " --restart " + ckpt, "cannot open it to go on"},
      {bin("sph-rows") + base + " -o " + other_n + " --restart " + ckpt, "does not start as the checkpointed run's"},
      {bin("sph-rows") + base + " -o " + out + " --observables " + obs + " --restart " + ckpt,
       "wrote no --observables"},
      {bin("sph-rows") + base + " --checkpoint-every 5 -o " + out, "--checkpoint-every needs --checkpoint"},
      {bin("sph-rows") + base + " --checkpoint " + ckpt + " --checkpoint-every 0 -o " + out, "--checkpoint-every"},
  };
  const std::string out_before = contents(out), other_before = contents(other_n);
  for (const auto& r : refused) {
    const CommandResult got = run_command(r.command);
    EXPECT_EQ(got.exit_status, 2) << r.command << "\n" << got.output;
    EXPECT_NE(got.output.find(r.says), std::string::npos) << r.command << "\n" << got.output;
    EXPECT_EQ(std::count(got.output.begin(), got.output.end(), '\n'),
              r.says.rfind("--checkpoint-every", 0) == 0 ? 2 : 1)
        << got.output;
    EXPECT_EQ(contents(out), out_before) << r.command;
    EXPECT_EQ(contents(other_n), other_before) << r.command;
    EXPECT_EQ(contents(ckpt), good) << r.command;
    EXPECT_FALSE(std::filesystem::exists(obs)) << r.command;
  }
  // And a run with an output shorter than the checkpoint's frames (cut before it, not after).
  cut_to(out, 18 + 12 * 169 * 2);
  const CommandResult shorter = run_command(bin("sph-rows") + base + " -o " + out + " --restart " + ckpt);
  EXPECT_EQ(shorter.exit_status, 2);
  EXPECT_NE(shorter.output.find("fewer than the"), std::string::npos) << shorter.output;
  EXPECT_EQ(file_size(out), 18u + 12 * 169 * 2);
}

}  // namespace
}  // namespace sph::test
