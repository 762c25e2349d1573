#include "simavr/pin_trace.hpp"

#include <gtest/gtest.h>

#include "simavr/simulator.hpp"

namespace obsctl::sim {
namespace {

// 25% duty, period 100, starting low at cycle 0: rises at 100, 200, ...
PinTrace square(int periods) {
  PinTrace t("x", 'D', 6, false, 0);
  for (int i = 1; i <= periods; ++i) {
    t.record(static_cast<std::uint64_t>(100 * i), true);
    t.record(static_cast<std::uint64_t>(100 * i + 25), false);
  }
  return t;
}

TEST(PinTrace, IgnoresRepeatedLevels) {
  PinTrace t("x", 'B', 3, false, 0);
  t.record(5, false);
  t.record(10, true);
  t.record(12, true);
  t.record(20, false);
  ASSERT_EQ(t.edges().size(), 2u);
  EXPECT_EQ(t.edges()[0].cycle, 10u);
  EXPECT_FALSE(t.level());
}

TEST(PinTrace, PeriodsRunFromRiseToRise) {
  const PinTrace t = square(5);
  const auto p = t.periods();
  ASSERT_EQ(p.size(), 4u);  // the last rise has no successor
  for (const PwmPeriod& q : p) {
    EXPECT_EQ(q.length, 100u);
    EXPECT_EQ(q.high, 25u);
    EXPECT_DOUBLE_EQ(q.duty(), 0.25);
  }
  EXPECT_EQ(p.front().start, 100u);
  EXPECT_EQ(t.periods(250, 10000).size(), 2u);  // rises at 300, 400, 500
}

TEST(PinTrace, HighFractionCoversStuckPins) {
  const PinTrace t = square(4);
  EXPECT_DOUBLE_EQ(t.highFraction(100, 500), 0.25);
  EXPECT_DOUBLE_EQ(t.highFraction(0, 100), 0.0);
  PinTrace high("h", 'D', 5, true, 0);
  EXPECT_DOUBLE_EQ(high.highFraction(0, 1000), 1.0);
  EXPECT_TRUE(t.levelAt(110));
  EXPECT_FALSE(t.levelAt(125));
  EXPECT_FALSE(t.levelAt(0));
}

TEST(PinTrace, ClearKeepsTheLevel) {
  PinTrace t = square(2);
  t.record(400, true);
  t.clear(450);
  EXPECT_TRUE(t.edges().empty());
  EXPECT_TRUE(t.levelAt(460));
  EXPECT_DOUBLE_EQ(t.highFraction(450, 500), 1.0);
}

TEST(ParsePin, ArduinoAndPortNames) {
  EXPECT_EQ(parsePin("D6").port, 'D');
  EXPECT_EQ(parsePin("D6").bit, 6);
  EXPECT_EQ(parsePin("D11").port, 'B');
  EXPECT_EQ(parsePin("D11").bit, 3);
  EXPECT_EQ(parsePin("PB5").port, 'B');
  EXPECT_EQ(parsePin("pd3").bit, 3);
  EXPECT_THROW(parsePin("D14"), SimError);
  EXPECT_THROW(parsePin("PD8"), SimError);
  EXPECT_THROW(parsePin("A0"), SimError);
}

}  // namespace
}  // namespace obsctl::sim
