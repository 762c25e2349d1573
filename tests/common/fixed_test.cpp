// The fixed-point primitives on the host: the sine table entry by entry, the sine's error
// against libm pinned to the bound obsctl_fixed.h documents, the multiply against its
// definition in exact arithmetic, and saturation instead of wrap-around.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>

extern "C" {
#include "loop/obsctl_fixed.h"
}

namespace {

TEST(FixedSine, TableIsTheRoundedSineClippedAtTheTop) {
  for (int k = 0; k <= 256; ++k) {
    const long want = std::min(32767L, std::lround(std::ldexp(std::sin(2.0 * M_PI * k / 256.0), 15)));
    EXPECT_EQ(obsctl_fx_sin_q15[k], want) << k;
  }
}

TEST(FixedSine, ErrorAgainstLibmStaysInsideTheDocumentedBound) {
  double worst = 0.0;
  std::uint32_t worstAt = 0;
  // Every 2^8-th phase: 2^24 points, all 2^16 interpolation steps of every cell.
  for (std::uint64_t p = 0; p < (1ull << 32); p += 256) {
    const auto phase = static_cast<std::uint32_t>(p);
    const double got = std::ldexp(static_cast<double>(obsctl_fx_sin_turns(phase)), -31);
    const double e = std::fabs(got - std::sin(2.0 * M_PI * static_cast<double>(phase) / 4294967296.0));
    if (e > worst) {
      worst = e;
      worstAt = phase;
    }
  }
  std::printf("fixed sine: worst |error| %.4g at phase 0x%08x (bound %.3g)\n", worst, worstAt, OBSCTL_FX_SIN_ERR);
  EXPECT_LT(worst, OBSCTL_FX_SIN_ERR);
  // The bound is the interpolation's (7.53e-5) plus the table's rounding: not loose by more
  // than the rounding terms.
  EXPECT_GT(worst, 7.5e-5);
}

TEST(FixedMultiply, IsTheFloorOfTheTruncatedProduct) {
  const std::int32_t vs[] = {0, 1, -1, 255, 256, -257, std::numeric_limits<std::int32_t>::max(),
                             std::numeric_limits<std::int32_t>::min(), 123456789, -987654321};
  const int cs[] = {0, 1, -1, 32767, -32768, 12345, -54};
  for (std::int32_t v : vs)
    for (int c : cs) {
      // floor(floor(v / 2^8) * c / 2^8) computed with floor() in long double.
      const long double hi = std::floor(static_cast<long double>(v) / 256.0L);
      const long double want = std::floor(hi * c / 256.0L);
      EXPECT_EQ(static_cast<long double>(obsctl_fx_mul(v, static_cast<std::int16_t>(c))), want) << v << " " << c;
      if (c >= 0) {
        EXPECT_EQ(static_cast<long double>(obsctl_fx_mulu(v, static_cast<std::uint16_t>(c))), want) << v << " " << c;
      }
    }
  const std::int32_t v = -1000000;
  EXPECT_EQ(obsctl_fx_mac(7, &v, 65535u), 7 + obsctl_fx_mulu(v, 65535u));
  EXPECT_EQ(obsctl_fx_msc(7, &v, 65535u), 7 - obsctl_fx_mulu(v, 65535u));
  // The narrow product: floor(v / 2^16) c exactly, at the extremes of both operands.
  for (const std::int32_t w : {v, std::numeric_limits<std::int32_t>::min(), std::numeric_limits<std::int32_t>::max(), -1, 65535}) {
    const long long want = static_cast<long long>(std::floor(static_cast<long double>(w) / 65536.0L)) * 65535LL;
    EXPECT_EQ(obsctl_fx_mac16(7, &w, 65535u), static_cast<std::int32_t>(7 + want)) << w;
    EXPECT_EQ(obsctl_fx_msc16(7, &w, 65535u), static_cast<std::int32_t>(7 - want)) << w;
    const long long want16 = static_cast<long long>(std::floor(static_cast<long double>(w) / 65536.0L)) * -32768LL;
    EXPECT_EQ(obsctl_fx_mul16(w, -32768), want16) << w;
    EXPECT_EQ(obsctl_fx_mulu16(w, 65535u), static_cast<std::int32_t>(want)) << w;
  }
}

TEST(FixedSaturation, ClampsAndCountsInsteadOfWrapping) {
  obsctl_fx_saturations = 0;
  EXPECT_EQ(obsctl_fx_add_sat(std::numeric_limits<std::int32_t>::max(), 1), std::numeric_limits<std::int32_t>::max());
  EXPECT_EQ(obsctl_fx_add_sat(std::numeric_limits<std::int32_t>::min(), -5), std::numeric_limits<std::int32_t>::min());
  EXPECT_EQ(obsctl_fx_saturations, 2u);
  EXPECT_EQ(obsctl_fx_add_sat(1000, -3000), -2000);
  EXPECT_EQ(obsctl_fx_saturations, 2u);
}

}  // namespace
