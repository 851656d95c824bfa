// The Naive rung against the starter's own output, and the O(n) reference against the Naive rung.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <random>

#include "common/reference.hpp"
#include "common/scene.hpp"
#include "common/sphview.hpp"
#include "support.hpp"

namespace sph::test {
namespace {

// The sha256 of the starter's own output for its default run (h = 5e-2, 400 frames of 100 steps; docs/physics.md,
// the run and the file), also pinned for sph-naive in tests/rung_bytes/<SIMD target>.sha256.
constexpr const char* kReferenceSha256 = "ee9dfe70950a323e1a0a1a68608acfb0c7eade1c1af02cae8c9185f932327cda";

void expect_matches_reference(const std::string& produced) {
  EXPECT_EQ(sha256_of(produced), kReferenceSha256);
  if (sha256_of(produced) != kReferenceSha256 && std::filesystem::exists(SPH_REFERENCE_OUTPUT)) {
    ADD_FAILURE() << "first difference from the starter's output: "
                  << first_difference(SPH_REFERENCE_OUTPUT, produced).where;
  }
}

TEST(Reference, NaiveDefaultRunIsByteIdenticalToTheStarter) {
  TempDir dir;
  const CommandResult r = run_command("cd '" + dir.file("") + "' && " + bin("sph-naive"));
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_EQ(file_size(dir.file("run.out")), 811218u);
  expect_matches_reference(dir.file("run.out"));
}

TEST(Reference, StarterShortFlagsWithTheirDefaultsGiveTheSameFile) {
  TempDir dir;
  const std::string out = dir.file("flags.out");
  const CommandResult r =
      run_command(bin("sph-naive") + " -o " + out + " -F 400 -f 100 -t 1e-4 -s 5e-2 -d 1000 -k 1e3 -v 0.1 -g 9.8");
  ASSERT_EQ(r.exit_status, 0) << r.output;
  expect_matches_reference(out);
}

// sph-reference(-f64), the accuracy reference at O(n), writes sph-naive's (sph-naive-f64's) bytes.
TEST(Reference, ReferenceExecutableWritesNaivesBytesInBothPrecisions) {
  TempDir dir;
  for (const std::string suffix : {"", "-f64"}) {
    for (const char* args : {"-s 0.05 -F 30", "-s 0.02 -F 4 -f 50", "--scene still -F 5"}) {
      const std::string a = dir.file("naive.out"), b = dir.file("reference.out");
      ASSERT_EQ(run_command(bin("sph-naive" + suffix) + " " + args + " -o " + a).exit_status, 0) << args;
      const CommandResult r = run_command(bin("sph-reference" + suffix) + " " + args + " -o " + b);
      ASSERT_EQ(r.exit_status, 0) << r.output;
      const FirstDifference d = first_difference(a, b);
      EXPECT_TRUE(d.identical) << suffix << " " << args << ": " << d.where;
    }
  }
}

TEST(Reference, FirstDifferenceNamesTheFrameAndParticleOfAFlippedByte) {
  TempDir dir;
  const std::string a = dir.file("a.out");
  const std::string b = dir.file("b.out");
  ASSERT_EQ(run_command(bin("sph-naive") + " -F 4 -f 10 -o " + a).exit_status, 0);
  EXPECT_TRUE(first_difference(a, a).identical);

  std::filesystem::copy_file(a, b);
  {
    // Flip the low byte of particle 5's y in frame 2.
    std::fstream f(b, std::ios::in | std::ios::out | std::ios::binary);
    const std::streamoff at = 18 + 2 * 169 * 12 + 5 * 12 + 4 + 3;
    f.seekg(at);
    char c;
    f.get(c);
    f.seekp(at);
    f.put(static_cast<char>(c ^ 1));
  }
  const FirstDifference d = first_difference(a, b);
  EXPECT_FALSE(d.identical);
  EXPECT_NE(d.where.find("frame 2, particle 5, field y"), std::string::npos) << d.where;

  std::filesystem::resize_file(b, 18 + 169 * 12);
  EXPECT_NE(first_difference(a, b).where.find("file lengths differ"), std::string::npos);
}

// ---- the O(n) reference is bit-identical to the Naive rung ---------------------------------------------

template <class Real>
void expect_reference_equals_naive(ParticleState<Real> state, const Params& params) {
  auto sim = make_rung<Real>(rung_entry("naive"), params);
  sim->load(state);
  PhaseTimes times;
  sim->compute_forces(times);
  ParticleState<Real> from_naive;
  sim->store(from_naive);

  reference_forces(state, params);
  ASSERT_EQ(state.n, from_naive.n);
  EXPECT_EQ(0, std::memcmp(state.rho.data(), from_naive.rho.data(), state.n * sizeof(Real))) << "densities differ";
  EXPECT_EQ(0, std::memcmp(state.a.data(), from_naive.a.data(), 2 * state.n * sizeof(Real))) << "accelerations differ";
  // A bitwise comparison of two zero arrays would prove nothing: the state must have real interactions.
  Real largest = 0;
  for (Real a : state.a) largest = std::max(largest, std::abs(a));
  EXPECT_GT(largest, Real(2 * params.g));
}

template <class Real>
ParticleState<Real> random_state(std::size_t n, unsigned seed, Real mass) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> pos(0.2f, 0.8f);
  std::uniform_real_distribution<float> vel(-1.0f, 1.0f);
  ParticleState<Real> s(n);
  s.mass = mass;
  for (std::size_t i = 0; i < 2 * n; ++i) {
    s.x[i] = pos(rng);
    s.v[i] = vel(rng);
  }
  return s;
}

TEST(Reference, ForcesEqualNaiveBitwiseOnTheInitialLattice) {
  Params p;
  expect_reference_equals_naive(initial_state<float>(p), p);
  p.h = 2e-2f;
  expect_reference_equals_naive(initial_state<float>(p), p);
  expect_reference_equals_naive(initial_state<double>(p), p);
}

TEST(Reference, ForcesEqualNaiveBitwiseOnRandomStates) {
  Params p;
  p.h = 0.03f;
  expect_reference_equals_naive(random_state<float>(2000, 1, 0.05f), p);
  expect_reference_equals_naive(random_state<double>(2000, 2, 0.05), p);
  p.h = 0.5f;  // a grid of one box per axis
  expect_reference_equals_naive(random_state<float>(300, 3, 0.05f), p);
}

TEST(Reference, ForcesEqualNaiveBitwiseOnAFallenDamBreak) {
  const Params p;
  expect_reference_equals_naive(fallen_dam<float>(p), p);
}

}  // namespace
}  // namespace sph::test
