// The state check must fire on NaN, Inf and escaped particles (the starter's never could), accept the
// whole default run with its corner-reflection defect, and a blow-up must be reported at its step with
// the frames before it intact.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>

#include "common/check.hpp"
#include "common/scene.hpp"
#include "support.hpp"

namespace sph::test {
namespace {

constexpr const char* kFieldNames[] = {"x", "y", "vx", "vy", "vxh", "vyh", "ax", "ay", "rho"};

std::optional<CheckFailure> check_with(int field, float value) {
  float f[9] = {0.5f, 0.5f, 0.1f, -0.2f, 0.1f, -0.2f, 0.0f, -9.8f, 1000.0f};
  if (field >= 0) f[field] = value;
  return check_particle<float>(42, f[0], f[1], f[2], f[3], f[4], f[5], f[6], f[7], f[8], CheckLimits{1e-4, 0.05});
}

TEST(StateCheck, AcceptsAHealthyParticle) { EXPECT_FALSE(check_with(-1, 0)); }

TEST(StateCheck, RejectsNaNAndInfInEveryField) {
  for (int field = 0; field < 9; ++field) {
    for (float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                      -std::numeric_limits<float>::infinity()}) {
      const auto failure = check_with(field, bad);
      ASSERT_TRUE(failure) << kFieldNames[field] << " = " << bad << " accepted";
      EXPECT_EQ(failure->field, kFieldNames[field]);
      EXPECT_EQ(failure->particle, 42u);
      EXPECT_EQ(failure->reason, std::isnan(bad) ? "NaN" : "Inf");
    }
  }
}

TEST(StateCheck, RejectsEscapedParticlesAndToleratesTheCornerDefect) {
  for (int axis = 0; axis < 2; ++axis) {
    for (float outside : {-6e-4f, 1.0006f, -1.0f, 5.0f}) {
      const auto failure = check_with(axis, outside);
      ASSERT_TRUE(failure) << kFieldNames[axis] << " = " << outside << " accepted";
      EXPECT_EQ(failure->field, kFieldNames[axis]);
      EXPECT_EQ(failure->reason, "outside the box");
    }
    for (float inside : {0.0f, 1.0f, -1e-6f, 1.000001f, -5e-5f, -4e-4f}) {
      EXPECT_FALSE(check_with(axis, inside)) << kFieldNames[axis] << " = " << inside << " rejected";
    }
  }
}

// Moving more than h in one step is a blow-up, wherever the particle is.
TEST(StateCheck, RejectsAParticleThatMovesMoreThanHInOneStep) {
  auto check_speed = [](float vx) {
    return check_particle<float>(3, 0.5f, 0.5f, vx, 0, vx, 0, 0, -9.8f, 1000, CheckLimits{1e-4, 0.05});
  };
  EXPECT_FALSE(check_speed(499.0f));  // 0.0499 per step
  const auto failure = check_speed(-501.0f);
  ASSERT_TRUE(failure);
  EXPECT_EQ(failure->field, "speed");
  EXPECT_EQ(failure->reason, "moved more than h in one step");
  EXPECT_NEAR(failure->value, 501.0, 1e-9);
}

// The allowance beyond the walls: max(1e-4, h / 100) for a particle touching the wall, plus (|vx| + |vy|) dt / 2
// for the walls' corner defect, which grows with the step (common/check.hpp); none without walls.
TEST(StateCheck, TheAllowanceGrowsWithSpeedAndStepAndNoFurther) {
  // |vx| + |vy| = 10, h = 0.05: at dt = 1e-4 the allowance is 5e-4 + 5e-4, at dt = 1e-5 it is 5.5e-4.
  auto check_at = [](float x, double dt, bool walls = true) {
    return check_particle<float>(7, x, 0.5f, -6, 4, -6, 4, 0, -9.8f, 1000, CheckLimits{dt, 0.05, walls});
  };
  EXPECT_FALSE(check_at(-9e-4f, 1e-4));
  EXPECT_FALSE(check_at(1.0f + 9.9e-4f, 1e-4));
  const auto beyond = check_at(-1.1e-3f, 1e-4);
  ASSERT_TRUE(beyond);
  EXPECT_NEAR(beyond->allowance, 1e-3, 1e-12);
  EXPECT_NE(beyond->describe().find("allowed [-0.001, 1.001]"), std::string::npos) << beyond->describe();
  EXPECT_TRUE(check_at(-6e-4f, 1e-5));
  EXPECT_TRUE(check_at(-6e-4f, 0));
  EXPECT_FALSE(check_at(-4e-4f, 0));
  EXPECT_TRUE(check_at(-2e-4f, 1e-4, false)) << "without walls only 1e-4 is allowed";
}

TEST(StateCheck, TheDefaultRunPassesAndItsExcursionsAreWellInsideTheTolerance) {
  Params p;
  auto sim = make_rung<float>(rung_entry("naive"), p);
  sim->load(initial_state<float>(p));
  PhaseTimes times;
  std::vector<float> xy;
  double worst = 0;
  long long steps_outside = 0;
  for (long long step = 0; step < p.total_steps(); ++step) {
    sim->compute_forces(times);
    sim->integrate(step == 0, p.dt, times);
    ASSERT_FALSE(sim->check()) << "step " << step + 1 << ": " << sim->check()->describe();
    sim->positions(xy);
    double excursion = 0;
    for (float c : xy) excursion = std::max({excursion, -static_cast<double>(c), static_cast<double>(c) - 1.0});
    steps_outside += excursion > 0;
    worst = std::max(worst, excursion);
  }
  RecordProperty("largest_excursion", std::to_string(worst));
  std::printf("default run: largest excursion outside the unit square %.3g, in %lld of %lld steps\n", worst,
              steps_outside, p.total_steps());
  EXPECT_GT(worst, 0.0)
      << "the starter's default run has the corner defect (docs/physics.md, the model: walls); did the walls change?";
  EXPECT_LT(worst, kEscapeTolerance / 10);
}

TEST(StateCheck, ABlowUpIsReportedAtItsStepWithTheFramesBeforeItIntact) {
  TempDir dir;
  // k = 1e6 gives c0 dt / h = 2: far beyond the acoustic limit. By step 10 a particle moves faster than
  // h per step (575 m/s against h / dt = 500): the blow-up is reported there, before frame 1 (step 11).
  const std::string failed = dir.file("failed.out");
  const CommandResult r = run_command(bin("sph-naive") + " -k 1e6 -f 10 -o " + failed);
  EXPECT_EQ(r.exit_status, 3) << r.output;
  EXPECT_NE(r.output.find("state check failed at step 10"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("particle "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("moved more than h in one step"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("1 whole frames were written"), std::string::npos) << r.output;
  ASSERT_EQ(file_size(failed), 18u + 169 * 12);

  // The same run stopped by -F before the blow-up writes the same frame.
  const std::string healthy = dir.file("healthy.out");
  ASSERT_EQ(run_command(bin("sph-naive") + " -k 1e6 -f 10 -F 1 -o " + healthy).exit_status, 0);
  EXPECT_EQ(sha256_of(failed), sha256_of(healthy));
}

TEST(StateCheck, JsonReportsTheFailure) {
  TempDir dir;
  const CommandResult r = run_command(bin("sph-naive") + " -k 1e6 -f 10 --json -o " + dir.file("x.out"));
  EXPECT_EQ(r.exit_status, 3);
  std::string output = r.output;
  while (!output.empty() && output.back() == '\n') output.pop_back();
  const std::string last_line = output.substr(output.rfind('\n') + 1);
  ASSERT_EQ(last_line.front(), '{') << r.output;
  EXPECT_NE(last_line.find("\"check\":\"failed\""), std::string::npos) << last_line;
  EXPECT_NE(last_line.find("\"failure\":{\"step\":10"), std::string::npos) << last_line;
}

}  // namespace
}  // namespace sph::test
