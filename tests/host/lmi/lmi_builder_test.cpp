#include <gtest/gtest.h>

#include "lmi/lmi_builder.hpp"

namespace obsctl::lmi {
namespace {

TEST(Variables, PackAndUnpack) {
  Variables v;
  const auto s = v.symmetric(3);
  const auto m = v.matrix(2, 3);
  const auto t = v.scalar();
  EXPECT_EQ(v.count(), 6 + 6 + 1);
  Eigen::VectorXd y = Eigen::VectorXd::LinSpaced(v.count(), 1, v.count());
  const Eigen::MatrixXd S = Variables::value(y, s);
  EXPECT_TRUE(S.isApprox(S.transpose()));
  EXPECT_EQ(S(0, 1), 2.0);
  EXPECT_EQ(Variables::value(y, m).rows(), 2);
  EXPECT_EQ(Variables::value(y, t), 13.0);
}

TEST(LmiBuilder, RecoversAffineCoefficientsBySampling) {
  Variables v;
  const auto x = v.scalar();
  const auto yv = v.scalar();
  LmiBuilder lmi(v);
  // G(y) = [[x, 1], [1, y]] - 2I  <= -0.5 I   =>  F = -G - 0.5 I
  lmi.requireNegativeDefinite(
      [&](const Eigen::VectorXd& y) {
        Eigen::MatrixXd g(2, 2);
        g << Variables::value(y, x) - 2, 1, 1, Variables::value(y, yv) - 2;
        return g;
      },
      0.5);
  lmi.minimise([&](const Eigen::VectorXd& y) { return 3 * Variables::value(y, x) - Variables::value(y, yv) + 7; });
  const solver::SdpProblem& p = lmi.problem();
  ASSERT_EQ(p.blocks.size(), 1U);
  const solver::LmiBlock& b = p.blocks[0];
  EXPECT_TRUE(b.constant.isApprox((Eigen::MatrixXd(2, 2) << 1.5, -1, -1, 1.5).finished()));
  ASSERT_EQ(b.coefficients.size(), 2U);
  EXPECT_EQ(Eigen::MatrixXd(b.coefficients[0].second)(0, 0), -1.0);
  EXPECT_EQ(Eigen::MatrixXd(b.coefficients[1].second)(1, 1), -1.0);
  EXPECT_EQ(p.objective(0), 3.0);
  EXPECT_EQ(p.objective(1), -1.0);
}

TEST(LmiBuilder, SolvesAKnownProblem) {
  // minimise t subject to [[t, 1], [1, 1]] >= 0: t = 1.
  Variables v;
  const auto t = v.scalar();
  LmiBuilder lmi(v);
  lmi.requirePositiveDefinite(
      [&](const Eigen::VectorXd& y) { return (Eigen::MatrixXd(2, 2) << Variables::value(y, t), 1, 1, 1).finished(); }, 0.0);
  lmi.minimise([&](const Eigen::VectorXd& y) { return Variables::value(y, t); });
  const auto r = solver::makeCsdpSolver()->solve(lmi.problem(), {});
  ASSERT_EQ(r.status, solver::SdpStatus::Optimal) << r.message;
  EXPECT_NEAR(r.y(0), 1.0, 1e-6);
}

}  // namespace
}  // namespace obsctl::lmi
