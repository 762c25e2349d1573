#include <gtest/gtest.h>

#include <cmath>

#include "run/rc_filter.hpp"

namespace obsctl::run {
namespace {

constexpr double hz = 16e6;
constexpr std::uint64_t period = 256;  // Timer0/2 fast PWM, no prescaler: 62.5 kHz

// Edges of a constant-duty PWM on [from, to): high for `high` cycles of every period.
std::vector<sim::Edge> pwm(std::uint64_t from, std::uint64_t to, std::uint64_t high) {
  std::vector<sim::Edge> edges;
  for (std::uint64_t c = from; c < to; c += period) {
    edges.push_back({c, true});
    edges.push_back({c + high, false});
  }
  return edges;
}

TEST(RcSteadyState, MeanIsDutyTimesSupply) {
  const RcParams rc;
  for (double d : {0.01, 0.25, 0.5, 0.75, 0.99}) {
    const RcSteadyState s = steadyState(rc, d, period / hz);
    EXPECT_NEAR(s.mean, 5.0 * d, 1e-9) << d;  // the integral's cancellation costs ~1e-12
    EXPECT_LT(s.vMin, s.vMax);
  }
}

TEST(RcFilter, ConstantLevelIsTheExactExponential) {
  RcParams rc;
  RcFilter f(rc, hz, 1e-3, true, 0);  // held high from t = 0, v0 = 0
  f.advance({}, static_cast<std::uint64_t>(hz));
  ASSERT_EQ(f.points().size(), 1001u);
  for (const RcPoint& p : f.points()) {
    EXPECT_NEAR(p.volts, 5.0 * (1 - std::exp(-p.t / rc.tau())), 1e-12) << p.t;
    EXPECT_EQ(p.duty, 1.0);
  }
}

// Paper's filter (tau = 0.1287 s), duty 96/256: after 40 tau the ripple is the closed
// form's, at the rising edge (minimum) and the falling edge (maximum).
TEST(RcFilter, ConstantDutyReachesTheClosedFormRipple) {
  const RcParams rc;
  const std::uint64_t high = 96;
  const double d = static_cast<double>(high) / period;
  const RcSteadyState s = steadyState(rc, d, period / hz);
  // Fed in chunks, as the run does, to check that chunking changes nothing.
  const std::uint64_t chunk = 800000;  // 50 ms, a multiple of the period
  const std::uint64_t settle = static_cast<std::uint64_t>(40 * rc.tau() * hz) / chunk * chunk;

  RcFilter f(rc, hz, 1e-3, false, 0);
  for (std::uint64_t c = 0; c < settle; c += chunk) f.advance(pwm(c, c + chunk, high), c + chunk);
  EXPECT_NEAR(f.volts(), s.vMin, 1e-9);  // at a rising edge
  f.advance({{settle, true}}, settle + high);
  EXPECT_NEAR(f.volts(), s.vMax, 1e-9);  // at the falling edge
  // The reported duty is the period's.
  EXPECT_NEAR(f.points().back().duty, d, 1e-15);
  // Every settled point lies within the ripple, around 5 d.
  for (const RcPoint& p : f.points())
    if (p.t > 30 * rc.tau()) {
      EXPECT_GE(p.volts, s.vMin - 1e-9);
      EXPECT_LE(p.volts, s.vMax + 1e-9);
    }
  EXPECT_NEAR(f.points().back().volts, 5.0 * d, s.vMax - s.vMin);
}

// A fast filter (tau = 4 periods) against the two-level exponential inside one period.
TEST(RcFilter, PointsInsideAPeriodMatchTheTwoLevelFormula) {
  RcParams rc;
  rc.resistanceOhm = 64;
  rc.capacitanceF = 1e-6;  // tau = 64 us = 4 periods
  const std::uint64_t high = 160;
  const double T = period / hz;
  const double d = static_cast<double>(high) / period;
  const RcSteadyState s = steadyState(rc, d, T);
  const double interval = 1.0 / 16e6 * 37;  // not a divisor of the period: points land anywhere
  RcFilter f(rc, hz, interval, false, 0);
  const std::uint64_t end = period * 4000;  // 1000 tau
  f.advance(pwm(0, end, high), end);
  int checked = 0;
  for (const RcPoint& p : f.points()) {
    if (p.t < 200 * rc.tau()) continue;
    const double phase = std::fmod(p.t * hz, static_cast<double>(period)) / hz;
    const double expected = phase <= d * T ? 5.0 + (s.vMin - 5.0) * std::exp(-phase / rc.tau())
                                           : s.vMax * std::exp(-(phase - d * T) / rc.tau());
    ASSERT_NEAR(p.volts, expected, 1e-9) << p.t;
    ++checked;
  }
  EXPECT_GT(checked, 1000);
}

TEST(RcFilter, IdlePinReportsItsLevelAsDuty) {
  RcFilter f(RcParams{}, hz, 1e-3, false, 0);
  f.advance(pwm(0, 16000, 128), 16000);  // 1 ms of PWM, then nothing
  f.advance({}, 48000);
  EXPECT_NEAR(f.points()[1].duty, 0.5, 1e-15);
  EXPECT_EQ(f.points().back().duty, 0.0);
}

}  // namespace
}  // namespace obsctl::run
