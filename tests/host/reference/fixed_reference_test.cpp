// The fixed-point step (reference::Precision::Fixed, the chip's integer arithmetic on the
// host): within 1e-3 of each signal's peak of the double reference of the same spec at the
// same rate, for 10 s of every scenario at 1 and 5 kHz, with no saturation (the formats
// hold every scenario's range); and a state pushed past its format saturates instead of
// wrapping around.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "io/gains_file.hpp"
#include "reference/discrete_reference.hpp"
#include "spec/noise_scenarios.hpp"
#include "spec/spec_edits.hpp"

namespace obsctl::reference {
namespace {

std::string generatedSpecText() {
  std::ifstream in(OBSCTL_GENERATED_SPEC);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The build's spec at rate_hz with the fixed-point step selected (obsctl synth --set's edit).
Spec fixedSpecAt(double rateHz) {
  const std::vector<SpecEdit> edits{{"firmware.rate_hz", std::to_string(static_cast<long>(rateHz))},
                                    {"firmware.arithmetic", "\"fixed\""}};
  return parseSpec(editedSpecText(generatedSpecText(), "fixed.toml", edits), "fixed.toml");
}

io::Gains generatedGains(const Spec& spec) {
  return io::readGains(std::string(OBSCTL_GENERATED_DIR) + "/gains.json", spec.n(), spec.m(), spec.p());
}

// Largest |a - b| over the rows, per signal, against the peak of b.
void expectWithinPeak(const trajectory::Trajectory& a, const trajectory::Trajectory& b, double fraction,
                      const std::string& what) {
  ASSERT_EQ(a.samples.size(), b.samples.size());
  const auto check = [&](auto field, int count, const char* name) {
    for (int i = 0; i < count; ++i) {
      double peak = 0.0, err = 0.0;
      for (std::size_t r = 0; r < a.samples.size(); ++r) {
        const double x = (b.samples[r].*field)[static_cast<std::size_t>(i)];
        peak = std::max(peak, std::fabs(x));
        err = std::max(err, std::fabs((a.samples[r].*field)[static_cast<std::size_t>(i)] - x));
      }
      EXPECT_LE(err, fraction * peak) << what << " " << name << i + 1 << ": error " << err << ", peak " << peak;
      std::printf("%s %s%d: max |fixed - double| %.3g = %.3g of peak\n", what.c_str(), name, i + 1, err, err / peak);
    }
  };
  check(&trajectory::Sample::x, a.n, "x");
  check(&trajectory::Sample::xhat, a.n, "xhat");
  check(&trajectory::Sample::u, a.m, "u");
  check(&trajectory::Sample::y, a.p, "y");
}

class FixedReference : public testing::TestWithParam<double> {};

TEST_P(FixedReference, MatchesTheDoubleReferenceWithin1e3OfPeakInEveryScenario) {
  const double rate = GetParam();
  const Spec spec = fixedSpecAt(rate);
  const io::Gains gains = generatedGains(spec);
  const DiscreteReference fixed(spec, gains.K, gains.L, Precision::Fixed);
  const DiscreteReference exact(spec, gains.K, gains.L, Precision::Double);
  const auto steps = static_cast<std::uint32_t>(10.0 * rate);
  for (std::size_t s = 0; s < noiseScenarios().size(); ++s) {
    const trajectory::Trajectory f = fixed.run(static_cast<int>(s), steps, 1);
    EXPECT_EQ(fixed.saturations(), 0u) << noiseScenarios()[s].name;
    const trajectory::Trajectory d = exact.run(static_cast<int>(s), steps, 1);
    expectWithinPeak(f, d, 1e-3, noiseScenarios()[s].name + " at " + std::to_string(static_cast<long>(rate)) + " Hz");
  }
}

INSTANTIATE_TEST_SUITE_P(Rates, FixedReference, testing::Values(1000.0, 5000.0));

// x0 near the top of its format (peaks of 0.5 give +-2): the transient overshoots it, and
// the step must clamp at the format's limit, not wrap to the other sign.
TEST(FixedReferenceSaturation, AStatePastItsFormatClampsInsteadOfWrapping) {
  Spec spec = fixedSpecAt(5000.0);
  spec.design.x0.setConstant(1.999);
  const io::Gains gains = generatedGains(spec);
  const Eigen::VectorXd peaks = Eigen::VectorXd::Constant(spec.n(), 0.5);
  const DiscreteReference fixed(spec, gains.K, gains.L, peaks);
  const trajectory::Trajectory t = fixed.run(0, 5000, 1);
  EXPECT_GT(fixed.saturations(), 0u);
  for (std::size_t r = 1; r < t.samples.size(); ++r)
    for (int i = 0; i < spec.n(); ++i) {
      const auto k = static_cast<std::size_t>(i);
      ASSERT_LE(std::fabs(t.samples[r].x[k]), 2.0);
      // A wrap would jump by the format's whole span (4); the dynamics move < 0.1 a step.
      ASSERT_LT(std::fabs(t.samples[r].x[k] - t.samples[r - 1].x[k]), 0.1) << "x" << i + 1 << " step " << r;
    }
}

}  // namespace
}  // namespace obsctl::reference
