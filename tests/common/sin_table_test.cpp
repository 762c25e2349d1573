// The table sin of common/loop: every table entry bit for bit, and its error against
// libm over its whole table range, pinned to the bound obsctl_sin_table.h documents.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

extern "C" {
#include "loop/obsctl_sin_table.h"
#include "loop/obsctl_sin_table_rom.h"
}

namespace {

float exactTableValue(int k) {
  if (k % 128 == 0) return 0.0f;
  if (k == 64) return 1.0f;
  if (k == 192) return -1.0f;
  return static_cast<float>(std::sin(2.0 * M_PI * k / 256.0));
}

TEST(SinTable, EntriesAreTheRoundedSineAndItsDifferences) {
  for (int k = 0; k < 256; ++k) {
    const float d = exactTableValue(k + 1) - exactTableValue(k);
    EXPECT_EQ(obsctl_sin_dtab[k], d) << k;
    EXPECT_EQ(obsctl_sin_ctab[k], exactTableValue(k) - d) << k;
  }
}

TEST(SinTable, TurnsHitTheGridAndInterpolate) {
  EXPECT_EQ(obsctl_sin_turns24(0), 0.0f);
  EXPECT_NEAR(obsctl_sin_turns24(0x400000u), 1.0f, 1e-7);   // quarter turn
  EXPECT_NEAR(obsctl_sin_turns24(0xC00000u), -1.0f, 1e-7);  // three quarters
  double worst = 0.0;
  for (std::uint32_t p = 0; p < (1u << 24); p += 97) {
    worst = std::fmax(worst, std::fabs(obsctl_sin_turns24(p) - std::sin(2.0 * M_PI * p / 16777216.0)));
  }
  EXPECT_LT(worst, 7.6e-5);
}

// A uniform sweep over the whole table range, and a 3e-6 sweep (about 8000 points per
// table cell) where the robot's arguments live.
TEST(SinTable, ErrorStaysInsideTheDocumentedBoundOverTheWholeRange) {
  double worstAbs = 0.0, worstExcess = -1.0, worstAt = 0.0;
  const auto check = [&](float x) {
    const double s = obsctl_sin_table(x), c = obsctl_cos_table(x);
    const double es = std::fabs(s - std::sin(static_cast<double>(x)));
    const double ec = std::fabs(c - std::cos(static_cast<double>(x)));
    const double e = std::fmax(es, ec);
    const double bound = OBSCTL_SIN_TABLE_ERR_ABS + OBSCTL_SIN_TABLE_ERR_REL * std::fabs(x);
    if (std::fabs(x) < 8.0f) worstAbs = std::fmax(worstAbs, e);
    if (e - bound > worstExcess) {
      worstExcess = e - bound;
      worstAt = x;
    }
  };
  for (double x = -512.0; x < 512.0; x += 1.0e-4) check(static_cast<float>(x));
  for (double x = -8.0; x < 8.0; x += 3.0e-6) check(static_cast<float>(x));
  std::printf("table sin: worst |error| %.3g for |x| < 8; worst excess over the bound %.3g at x = %.9g\n", worstAbs,
              worstExcess, worstAt);
  EXPECT_LT(worstExcess, 0.0) << "at x = " << worstAt;
  EXPECT_GT(worstAbs, 7.0e-5) << "the interpolation error should be near its (2 pi / 256)^2 / 8 maximum";
}

TEST(SinTable, OutsideTheRangeItIsLibm) {
  for (const float x : {512.0f, -512.0f, 1000.0f, -3.0e5f, 1.0e30f}) {
    EXPECT_EQ(obsctl_sin_table(x), std::sin(x)) << x;
    EXPECT_EQ(obsctl_cos_table(x), std::cos(x)) << x;
  }
  EXPECT_TRUE(std::isnan(obsctl_sin_table(NAN)));
  EXPECT_TRUE(std::isnan(obsctl_sin_table(INFINITY)));
  EXPECT_NE(obsctl_sin_table(511.9f), std::sin(511.9f)) << "just inside: the table, not libm";
}

TEST(SinTable, OddAndPeriodic) {
  for (float x = 0.01f; x < 6.0f; x += 0.37f) {
    EXPECT_NEAR(obsctl_sin_table(-x), -obsctl_sin_table(x), 2e-7) << x;
    EXPECT_NEAR(obsctl_sin_table(x + 6.28318531f), obsctl_sin_table(x), 2e-6) << x;
  }
}

}  // namespace
