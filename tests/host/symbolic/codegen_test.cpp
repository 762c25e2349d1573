#include <gtest/gtest.h>

#include "test_support.hpp"

namespace obsctl::symbolic {
namespace {

using test::parse;

const CodegenOptions kNames{{"x[0]", "x[1]", "x[2]", "x[3]", "u[0]"}};

std::string c(const std::string& text) { return parse(text).toC(kNames); }

TEST(ToC, NumbersAreFloatLiterals) {
  EXPECT_EQ(c("2"), "2.0f");
  EXPECT_EQ(c("0"), "0.0f");
  EXPECT_EQ(c("-2.5"), "(-2.5f)");
  EXPECT_EQ(c("1e-5*x1"), "(1e-05f * x[0])");
  EXPECT_EQ(c("1e20*x1"), "(1e+20f * x[0])");
  EXPECT_EQ(c("x1/3"), "(0.333333333f * x[0])");
  EXPECT_EQ(c("gamma*x1"), "(3.33f * x[0])");
  EXPECT_EQ(c("pi*x1"), "(3.14159265f * x[0])");
}

TEST(ToC, Powers) {
  EXPECT_EQ(c("x1^2"), "(x[0] * x[0])");
  EXPECT_EQ(c("x1^3"), "(x[0] * x[0] * x[0])");
  EXPECT_EQ(c("x1^4"), "(x[0] * x[0] * x[0] * x[0])");
  EXPECT_EQ(c("x1^5"), "OBSCTL_POW(x[0], 5.0f)");
  EXPECT_EQ(c("1/x1"), "(1.0f / x[0])");
  EXPECT_EQ(c("x1^-2"), "(1.0f / (x[0] * x[0]))");
  EXPECT_EQ(c("x1^-7"), "(1.0f / OBSCTL_POW(x[0], 7.0f))");
  EXPECT_EQ(c("x1^1.5"), "OBSCTL_POW(x[0], 1.5f)");
  EXPECT_EQ(c("x1^(-2/3)"), "OBSCTL_POW(x[0], -0.666666667f)");
  EXPECT_EQ(c("sqrt(x1)"), "OBSCTL_SQRT(x[0])");
  EXPECT_EQ(c("1/sqrt(x1)"), "(1.0f / OBSCTL_SQRT(x[0]))");
  EXPECT_EQ(c("(x1 + 1)^2"), "((x[0] + 1.0f) * (x[0] + 1.0f))");
}

TEST(ToC, FunctionsAndOperators) {
  EXPECT_EQ(c("3.33*sin(x3)"), "(3.33f * OBSCTL_SIN(x[2]))");
  EXPECT_EQ(c("3.33*sin(x3) - x1*x2"), "((3.33f * OBSCTL_SIN(x[2])) - (x[0] * x[1]))");
  EXPECT_EQ(c("cos(2*x2)"), "OBSCTL_COS((2.0f * x[1]))");
  EXPECT_EQ(c("tan(x1) + tanh(x2) + exp(x3) + abs(x4)"),
            "(OBSCTL_EXP(x[2]) + OBSCTL_FABS(x[3]) + OBSCTL_TAN(x[0]) + OBSCTL_TANH(x[1]))");
  EXPECT_EQ(c("-x1 - 1"), "(-x[0] - 1.0f)");
  EXPECT_EQ(c("-x1*x2"), "(-x[0] * x[1])");
  EXPECT_EQ(c("x1 - 2*u1"), "(x[0] - (2.0f * u[0]))");
  EXPECT_EQ(c("x4/(1 + x1^2)"), "((1.0f / ((x[0] * x[0]) + 1.0f)) * x[3])");
}

TEST(ToC, SameTextInEveryRun) {
  // GiNaC orders terms by symbol creation; parsing other expressions in between changes that
  // order, the printed text must not change.
  const std::string first = c("x1 + x2*x3 + sin(x4) - u1");
  for (int i = 0; i < 20; ++i) {
    Expression::parse("u1 + x4 + x3 + x2 + x1", {{"u1", "x4", "x3", "x2", "x1"}, {}});
  }
  EXPECT_EQ(c("x1 + x2*x3 + sin(x4) - u1"), first);
  EXPECT_EQ(first, "((x[1] * x[2]) + OBSCTL_SIN(x[3]) + x[0] - u[0])");
}

TEST(ToC, NeedsOneNamePerVariable) {
  EXPECT_THROW(parse("x1").toC({{"x[0]"}}), std::invalid_argument);
}

}  // namespace
}  // namespace obsctl::symbolic
