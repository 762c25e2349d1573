// The in-process double loop (codegen/double_loop.hpp) against the compiled Double
// reference it stands in for: the same bits at every step of every scenario, and so the
// same fixed-point peaks (loopPeaks against compiledLoopPeaks), for the build's design and
// for specs that exercise every piece of the C the header writes (cos, tanh, exp, abs,
// powers, division, pi, a constant offset, u in g, a [plant.true], 5 kHz). A spec it does
// not reproduce (RK4, a libm call on a constant) is declined, and its peaks still come from
// the compiled reference.
#include <gtest/gtest.h>

#include <cstring>

#include "codegen/double_loop.hpp"
#include "codegen/host_reference.hpp"
#include "reference/discrete_reference.hpp"
#include "spec/noise_scenarios.hpp"

#include "../generated_design_test.hpp"
#include "../test_specs.hpp"

namespace obsctl::reference {
namespace {

// Bit for bit: the same double at every entry of every row (memcmp tells -0 from +0 too).
void expectSameBits(const std::vector<double>& a, const std::vector<double>& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i)
    ASSERT_EQ(std::memcmp(&a[i], &b[i], sizeof(double)), 0) << what << " entry " << i << ": " << a[i] << " vs " << b[i];
}

void expectLoopIsTheCompiledOne(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                                std::uint32_t steps) {
  const codegen::DoubleLoop loop(spec, K, L);
  ASSERT_EQ(loop.notCovered(), "");
  const DiscreteReference compiled = codegen::hostReference(spec, K, L, Precision::Double);
  for (std::size_t s = 0; s < noiseScenarios().size(); ++s) {
    const trajectory::Trajectory a = loop.trajectory(static_cast<int>(s), steps, 1);
    const trajectory::Trajectory b = compiled.run(static_cast<int>(s), steps, 1);
    ASSERT_EQ(a.samples.size(), b.samples.size());
    for (std::size_t r = 0; r < a.samples.size(); ++r) {
      const std::string what = noiseScenarios()[s].name + " step " + std::to_string(r);
      ASSERT_EQ(a.samples[r].step, b.samples[r].step);
      expectSameBits(a.samples[r].x, b.samples[r].x, what + " x");
      expectSameBits(a.samples[r].xhat, b.samples[r].xhat, what + " xhat");
      expectSameBits(a.samples[r].u, b.samples[r].u, what + " u");
      expectSameBits(a.samples[r].y, b.samples[r].y, what + " y");
    }
  }
  const Eigen::VectorXd fast = codegen::loopPeaks(spec, K, L, steps);
  const Eigen::VectorXd slow = codegen::compiledLoopPeaks(spec, K, L, steps);
  ASSERT_EQ(fast.size(), slow.size());
  for (Eigen::Index i = 0; i < fast.size(); ++i) EXPECT_EQ(fast(i), slow(i)) << "peak " << i;
}

class DoubleLoopTest : public test::GeneratedDesignTest {};

TEST_F(DoubleLoopTest, TheBuildsDesignIsTheCompiledReferenceBitForBit) {
  expectLoopIsTheCompiledOne(spec_, gains_.K, gains_.L, codegen::defaultPeakSteps(spec_));
}

TEST_F(DoubleLoopTest, At5kHzToo) {
  Spec spec = parseSpec(test::robotSpecText() + "[firmware]\nrate_hz = 5000\n", "robot5k.toml");
  expectLoopIsTheCompiledOne(spec, gains_.K, gains_.L, 20000);
}

TEST_F(DoubleLoopTest, WithATruePlant) {
  const Spec spec = parseSpec(test::robotWith("[design]", "[plant.true]\nparameters = { gamma = \"1.3 * gamma\" }\n"
                                                          "A = [[-10.0, 1.0, 0.0, 0.0], [-34.02, -1.26, 34.02, 0.0], "
                                                          "[0.0, 0.0, -22.0, 1.0], [1.95, 0.0, -13.65, -6.0]]\n[design]"),
                              "true_plant.toml");
  ASSERT_TRUE(spec.truePlant);
  expectLoopIsTheCompiledOne(spec, gains_.K, gains_.L, 5000);
}

// Every printer piece: sums with a subtracted term and a constant, products with a
// coefficient and with -1, powers 2, 3, 5 and -1, sqrt, division, pi, tanh, exp, abs, cos,
// and g reading u. Gains small enough that the box-regional loop stays finite.
TEST_F(DoubleLoopTest, EveryPieceOfTheCExpressions) {
  const Spec spec = parseSpec(
      test::robotWith("f = [\"0\", \"0\", \"0\", \"gamma*sin(x3)\"]\ng = [\"x1\", \"sin(2*x2)\"]",
                      "f = [\"0.1*cos(x1)*x2 - 0.1*x2\", \"-0.2*tanh(x3) + 0.01*x1^2\", "
                      "\"0.001*x2^3 - 0.0001*x4^5 + 0.01*sqrt(x1^2 + 1) - 0.01\", "
                      "\"gamma*sin(x3) - 0.01*abs(x4)*x4 + 0.01*exp(-x1^2)*x1 + 0.01*x1/(1 + x2^2) - pi/100*x3\"]\n"
                      "g = [\"x1 - 0.1*u1\", \"sin(2*x2) + 0.5*cos(x1/3)*x3 - x4*x1\"]\n"
                      "box = { lo = [-3, -3, -3, -3], hi = [3, 3, 3, 3] }"),
      "pieces.toml");
  Eigen::MatrixXd K = gains_.K, L = gains_.L;
  L.col(1).setConstant(0.5);
  expectLoopIsTheCompiledOne(spec, K, L, 5000);
}

TEST_F(DoubleLoopTest, DeclinesWhatItDoesNotReproduceAndThePeaksStillCome) {
  Spec rk4 = spec_;
  rk4.firmware.integrator = "rk4";
  EXPECT_NE(codegen::DoubleLoop(rk4, gains_.K, gains_.L).notCovered(), "");
  // sin(1) is a constant a C compiler may fold at build time with its own rounding.
  const Spec folded = parseSpec(test::robotWith("\"gamma*sin(x3)\"", "\"gamma*sin(1)*sin(x3)\""), "folded.toml");
  const codegen::DoubleLoop loop(folded, gains_.K, gains_.L);
  EXPECT_NE(loop.notCovered(), "");
  EXPECT_THROW(loop.trajectory(0, 10, 1), std::logic_error);
  const Eigen::VectorXd peaks = codegen::loopPeaks(folded, gains_.K, gains_.L, 2000);
  const Eigen::VectorXd compiled = codegen::compiledLoopPeaks(folded, gains_.K, gains_.L, 2000);
  for (Eigen::Index i = 0; i < peaks.size(); ++i) EXPECT_EQ(peaks(i), compiled(i));
}

}  // namespace
}  // namespace obsctl::reference
