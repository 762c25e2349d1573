#include <gtest/gtest.h>

#include <cmath>

#include "run/compare.hpp"
#include "spec/input_error.hpp"

namespace obsctl::run {
namespace {

trajectory::Trajectory make(int steps, double offset = 0.0, std::uint32_t offsetFrom = 0) {
  trajectory::Trajectory t;
  t.n = 1;
  t.m = 1;
  t.p = 1;
  for (int k = 0; k < steps; ++k) {
    trajectory::Sample s;
    s.step = static_cast<std::uint32_t>(10 * k);
    s.t = 0.01 * k;
    const double add = s.step >= offsetFrom ? offset : 0.0;
    s.x = {2.0 * std::sin(0.1 * k) + add};
    s.xhat = {std::cos(0.1 * k)};
    s.u = {-0.5};
    s.y = {0.0};
    t.samples.push_back(s);
  }
  return t;
}

TEST(Compare, EqualTrajectoriesHaveNoError) {
  const auto c = compareTrajectories(make(100), make(100), 0.0, "a", "b");
  EXPECT_FALSE(c.over());
  EXPECT_EQ(c.matched, 100u);
  for (const auto& s : c.signals) {
    EXPECT_EQ(s.maxAbsError, 0.0) << s.name;
    EXPECT_EQ(s.relativeError, 0.0) << s.name;
    EXPECT_FALSE(s.firstStepOver) << s.name;
  }
}

TEST(Compare, KnownOffsetGivesItsErrorAndFirstStep) {
  const auto c = compareTrajectories(make(100), make(100, 0.1, 300), 0.01, "a", "b");
  ASSERT_EQ(c.signals.size(), 4u);
  const SignalError& x = c.signals[0];
  EXPECT_EQ(x.name, "x1");
  EXPECT_NEAR(x.maxAbsError, 0.1, 1e-12);
  EXPECT_NEAR(x.peak, 2.0, 1e-3);
  EXPECT_NEAR(x.relativeError, 0.1 / x.peak, 1e-12);
  ASSERT_TRUE(x.firstStepOver);
  EXPECT_EQ(*x.firstStepOver, 300u);
  EXPECT_TRUE(c.over());
  EXPECT_FALSE(c.signals[1].firstStepOver);
  // 0.1 is 5 % of the peak: within a 10 % tolerance.
  EXPECT_FALSE(compareTrajectories(make(100), make(100, 0.1, 300), 0.1, "a", "b").over());
}

TEST(Compare, MatchesOnStepNotRow) {
  auto b = make(100);
  b.samples.erase(b.samples.begin() + 5);  // a lost sample
  const auto c = compareTrajectories(make(100), b, 0.0, "a", "b");
  EXPECT_EQ(c.matched, 99u);
  EXPECT_EQ(c.onlyA, 1u);
  EXPECT_FALSE(c.over());
}

TEST(Compare, DifferentDimensionsOrNoCommonStepAreInputErrors) {
  auto b = make(10);
  b.n = 2;
  EXPECT_THROW(compareTrajectories(make(10), b, 0.01, "a", "b"), InputError);
  auto c = make(10);
  for (auto& s : c.samples) s.step += 1;
  EXPECT_THROW(compareTrajectories(make(10), c, 0.01, "a", "b"), InputError);
}

TEST(Compare, NanIsOver) {
  auto b = make(10);
  b.samples[3].u[0] = std::nan("");
  const auto c = compareTrajectories(make(10), b, 0.5, "a", "b");
  ASSERT_TRUE(c.signals[2].firstStepOver);
  EXPECT_EQ(*c.signals[2].firstStepOver, 30u);
}

}  // namespace
}  // namespace obsctl::run
