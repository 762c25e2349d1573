// The host reference of `obsctl simulate`: the loop compiled at run time must be the loop
// the build compiles (bit for bit in float), clean up after itself, report a failing
// compiler in one line; the continuous integration must agree with the discrete loop to
// the order of its step.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "io/gains_file.hpp"
#include "obsctl_loop.h"
#include "reference/c_compiler.hpp"
#include "reference/continuous_reference.hpp"
#include "codegen/host_reference.hpp"
#include "reference/discrete_reference.hpp"
#include "reference/noise_signal.hpp"
#include "reference/temp_dir.hpp"

#include "../generated_design_test.hpp"

namespace obsctl::reference {
namespace {

namespace fs = std::filesystem;

class ReferenceTest : public test::GeneratedDesignTest {};

// The in-tree float loop (built against generated/obsctl_gains.h from the same spec and
// gains) and the one compiled at run time give the same bits in every scenario.
TEST_F(ReferenceTest, RuntimeFloatLoopIsTheBuildsLoopBitForBit) {
  const DiscreteReference ref = codegen::hostReference(spec_, gains_.K, gains_.L, Precision::Float);
  for (int s = 0; s < 4; ++s) {
    const trajectory::Trajectory t = ref.run(s, 3000, 7);
    obsctl_loop_t loop;
    obsctl_loop_init(&loop);
    ASSERT_EQ(obsctl_loop_set_scenario(&loop, static_cast<std::uint8_t>(s)), 0);
    obsctl_loop_reset(&loop);
    std::size_t row = 0;
    for (std::uint32_t k = 0; k < 3000; ++k) {
      const obsctl_loop_record_t* r = obsctl_loop_step(&loop);
      if (k % 7) continue;
      ASSERT_LT(row, t.samples.size());
      const trajectory::Sample& q = t.samples[row++];
      ASSERT_EQ(q.step, k);
      for (int i = 0; i < OBSCTL_N; ++i) {
        ASSERT_EQ(static_cast<float>(q.x[static_cast<std::size_t>(i)]), r->x[i]) << "scenario " << s << " step " << k;
        ASSERT_EQ(static_cast<float>(q.xhat[static_cast<std::size_t>(i)]), r->xhat[i]) << "scenario " << s << " step " << k;
      }
      for (int i = 0; i < OBSCTL_P; ++i) ASSERT_EQ(static_cast<float>(q.y[static_cast<std::size_t>(i)]), r->y[i]);
    }
    EXPECT_EQ(row, t.samples.size());
  }
}

TEST_F(ReferenceTest, DoubleAndFloatAgreeToFloatRounding) {
  const trajectory::Trajectory f = codegen::hostReference(spec_, gains_.K, gains_.L, Precision::Float).run(0, 2000, 10);
  const trajectory::Trajectory d = codegen::hostReference(spec_, gains_.K, gains_.L, Precision::Double).run(0, 2000, 10);
  ASSERT_EQ(f.samples.size(), d.samples.size());
  bool differ = false;
  for (std::size_t k = 0; k < f.samples.size(); ++k)
    for (std::size_t i = 0; i < f.samples[k].x.size(); ++i) {
      EXPECT_NEAR(f.samples[k].x[i], d.samples[k].x[i], 1e-4) << k;
      differ = differ || f.samples[k].x[i] != d.samples[k].x[i];
    }
  EXPECT_TRUE(differ) << "the double build is not double";
}

TEST_F(ReferenceTest, LeavesNoTemporaryFolderBehind) {
  TempDir scratch("obsctl-reference-test");  // a private TMPDIR, so other tests do not interfere
  const char* old = std::getenv("TMPDIR");
  const std::string saved = old ? old : "";
  ::setenv("TMPDIR", scratch.path().c_str(), 1);
  { const DiscreteReference ref = codegen::hostReference(spec_, gains_.K, gains_.L, Precision::Double); }
  EXPECT_THROW(codegen::hostReference(spec_, gains_.K, gains_.L, Precision::Double, "cc -include /nonexistent/x.h"), CompileError);
  if (old) ::setenv("TMPDIR", saved.c_str(), 1); else ::unsetenv("TMPDIR");
  EXPECT_TRUE(fs::is_empty(scratch.path()));
}

TEST_F(ReferenceTest, CompilerFailureIsOneLine) {
  try {
    codegen::hostReference(spec_, gains_.K, gains_.L, Precision::Float, "cc -include /nonexistent/x.h");
    FAIL() << "no error";
  } catch (const CompileError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    EXPECT_NE(what.find("x.h"), std::string::npos) << what;
  }
  EXPECT_THROW(codegen::hostReference(spec_, gains_.K, gains_.L, Precision::Float, "/nonexistent/cc"), CompileError);
}

TEST(NoiseSignal, SweepPhaseIsTheIntegralOfTheFrequency) {
  const NoiseSignal s(noiseScenarios()[3]);
  const double h = 1e-6;
  for (double t : {0.5, 4.0, 9.9, 12.5}) {
    double d = s.phase(t + h) - s.phase(t - h);
    d -= std::round(d);
    const double tau = std::fmod(t, 10.0);
    EXPECT_NEAR(d / (2 * h), 550.0 + (3800.0 - 550.0) * tau / 10.0, 1e-3) << t;
  }
}

// Euler at 1 kHz against DOPRI5 at 1e-10 in the clean scenario: the gap is the
// discretisation error, first order in dt; it must be small but not zero.
TEST_F(ReferenceTest, ContinuousAndDiscreteDifferByTheDiscretisationError) {
  const trajectory::Trajectory d = codegen::hostReference(spec_, gains_.K, gains_.L, Precision::Double).run(0, 3000, 10);
  ContinuousOptions o;
  o.steps = 3000;
  o.decimation = 10;
  Dopri5Stats stats;
  const trajectory::Trajectory c = runContinuous(spec_, gains_.K, gains_.L, o, &stats);
  ASSERT_EQ(c.samples.size(), d.samples.size());
  double worst = 0.0, peak = 0.0;
  for (std::size_t k = 0; k < c.samples.size(); ++k)
    for (std::size_t i = 0; i < c.samples[k].x.size(); ++i) {
      worst = std::max(worst, std::fabs(c.samples[k].x[i] - d.samples[k].x[i]));
      peak = std::max(peak, std::fabs(c.samples[k].x[i]));
    }
  std::printf("[ ref ] clean, 3 s: max |continuous - Euler| of x = %.3e (peak %.3f), %llu DOPRI5 steps\n", worst, peak,
              static_cast<unsigned long long>(stats.accepted));
  EXPECT_GT(worst, 0.0);
  EXPECT_LT(worst, 0.05 * peak);
  EXPECT_EQ(c.samples[0].x, d.samples[0].x);
}

}  // namespace
}  // namespace obsctl::reference
