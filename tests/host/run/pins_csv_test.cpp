// A PWM pin's duty mapped back to the signal it shows (run/pins_csv).
#include <gtest/gtest.h>

#include "run/pins_csv.hpp"

namespace obsctl::run {
namespace {

TEST(PinsCsv, DutyMapsBackToTheSignal) {
  const PwmChannel c{"D6", "x1", -1.0, 1.0};
  EXPECT_EQ(signalFromDuty(c, 0.0), -1.0);
  EXPECT_EQ(signalFromDuty(c, 1.0), 1.0);         // OCR 255: 256 of 256 counts high
  EXPECT_EQ(signalFromDuty(c, 128.0 / 256), 127.0 / 255 * 2 - 1);
}

}  // namespace
}  // namespace obsctl::run
