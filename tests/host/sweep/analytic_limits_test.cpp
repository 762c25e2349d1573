// The classical baselines' analytic limits for the robot, against computations that share
// nothing with the implementation: a non-orthonormal kernel with a generalised eigenvalue
// problem, and a brute-force minimisation over the unit circle of the null space.
#include <gtest/gtest.h>

#include <cmath>

#include "polytope/polytope.hpp"
#include "spec/spec.hpp"
#include "sweep/analytic_limits.hpp"
#include "independent_limit.hpp"

namespace obsctl::sweep {
namespace {

const std::string kTable1 = OBSCTL_SOURCE_DIR "/specs/table1.toml";

using test::independentLimit;

TEST(AnalyticLimits, RobotObserverAndControllerLimits) {
  const Spec spec = loadSpec(kTable1);
  const Polytope poly = buildPolytope(spec);
  const AnalyticLimits limits = analyticLimits(spec.A, spec.B, poly.C);
  EXPECT_NEAR(limits.observer, independentLimit(spec.A, poly.C), 5e-3);
  EXPECT_NEAR(limits.controller, independentLimit(spec.A.transpose(), spec.B.transpose()), 5e-3);
  EXPECT_NEAR(limits.observer, 5.85, 5e-3);    // docs/method.md, Facts about the paper's example
  EXPECT_NEAR(limits.controller, 2.45, 5e-3);
}

TEST(AnalyticLimits, ObserverLimitByBruteForceOverTheNullSpace) {
  const Spec spec = loadSpec(kTable1);
  // y = [x1; x2]: the null space of C is span(e3, e4), so ||A v|| over its unit circle.
  double best = INFINITY;
  for (int i = 0; i < 200000; ++i) {
    const double t = M_PI * i / 200000.0;
    Eigen::VectorXd v = Eigen::VectorXd::Zero(4);
    v(2) = std::cos(t);
    v(3) = std::sin(t);
    best = std::min(best, (spec.A * v).norm());
  }
  const Polytope poly = buildPolytope(spec);
  EXPECT_NEAR(analyticLimits(spec.A, spec.B, poly.C).observer, best, 1e-6);
}

TEST(AnalyticLimits, NullSpaceBasisIsOrthonormalAndAnnihilated) {
  Eigen::MatrixXd b(4, 1);
  b << 0, 1, 0, 0.5;
  const Eigen::MatrixXd n = nullSpaceBasis(b.transpose());
  ASSERT_EQ(n.cols(), 3);
  EXPECT_LT((b.transpose() * n).norm(), 1e-12);
  EXPECT_LT((n.transpose() * n - Eigen::MatrixXd::Identity(3, 3)).norm(), 1e-12);
  EXPECT_EQ(nullSpaceBasis(Eigen::MatrixXd::Identity(3, 3)).cols(), 0);
}

TEST(AnalyticLimits, LipschitzConstantOfTheRobotIsGamma) {
  const Spec spec = loadSpec(kTable1, {{"gamma", 333.0}});
  EXPECT_NEAR(lipschitzConstant(spec, buildPolytope(spec)), 333.0, 1e-9);
}

}  // namespace
}  // namespace obsctl::sweep
