// The host's conversion of a SAMPLE's fixed-point words (obsctl_proto_sample_value) against
// the two conversions it replaces: the chip's, which the firmware ran before the stream
// carried raw words (its integer code, kept here as the oracle), and the loop's own
// obsctl_loop_value() formula, ldexpf((float)raw, -frac). The CSV's values stay bit for
// bit what they were only if all three agree on every raw value and format.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>

#include "protocol/obsctl_protocol.h"

namespace {

uint32_t bitsOf(float f) {
  uint32_t b;
  std::memcpy(&b, &f, sizeof b);
  return b;
}

// The firmware's conversion of raw 2^-frac to float32 bits, as it ran on the chip
// (firmware/obsctl_link.c before protocol version 5), transcribed unchanged.
uint32_t chipFloatBits(int32_t raw, uint8_t frac) {
  uint32_t a;
  uint16_t hi = 0;
  uint8_t e = static_cast<uint8_t>(127 + 31 - frac);
  uint32_t m;
  uint8_t low;
  if (raw == 0) return 0;
  if (raw < 0) {
    hi = 0x8000u;
    a = static_cast<uint32_t>(0) - static_cast<uint32_t>(raw);
  } else {
    a = static_cast<uint32_t>(raw);
  }
  while (!(a & 0xFF000000UL)) {
    a <<= 8;
    e = static_cast<uint8_t>(e - 8u);
  }
  while (!(a & 0x80000000UL)) {
    a <<= 1;
    e--;
  }
  m = a >> 8;
  low = static_cast<uint8_t>(a);
  if (low > 0x80u || (low == 0x80u && (m & 1u))) {
    m++;
    if (m == 0x01000000UL) {
      m >>= 1;
      e++;
    }
  }
  hi |= static_cast<uint16_t>(static_cast<uint16_t>(e << 7) | static_cast<uint16_t>(static_cast<uint8_t>(m >> 16) & 0x7Fu));
  return (static_cast<uint32_t>(hi) << 16) | static_cast<uint16_t>(m);
}

void expectAllAgree(int32_t raw, uint8_t frac) {
  uint32_t word;
  std::memcpy(&word, &raw, sizeof word);
  const uint32_t host = bitsOf(obsctl_proto_sample_value(word, frac));
  ASSERT_EQ(host, chipFloatBits(raw, frac)) << "raw " << raw << " frac " << int(frac);
  ASSERT_EQ(host, bitsOf(std::ldexp(static_cast<float>(raw), -frac))) << "raw " << raw << " frac " << int(frac);
}

TEST(SampleValue, FixedWordsConvertAsTheChipAndTheLoopDid) {
  const int32_t edges[] = {0, 1, -1, 2, -2, 0x00FFFFFF, 0x01000000, 0x01000001, 0x01000003, -0x01000001,
                           0x7FFFFFFF, -0x7FFFFFFF, std::numeric_limits<int32_t>::min(), 0x7FFFFF80, 0x7FFFFFC0,
                           0x00800001, 0x12345678, -0x12345678};
  for (uint8_t frac = 0; frac <= OBSCTL_PROTO_MAX_FRAC; ++frac) {
    for (int32_t raw : edges) expectAllAgree(raw, frac);
  }
  // Random words, and words with their low byte at a rounding tie (0x80) or next to it.
  std::mt19937 rng(20261222u);
  for (int i = 0; i < 2000000; ++i) {
    uint32_t w = rng();
    if (i % 3 == 1) w = (w & ~0xFFu) | 0x80u;
    if (i % 3 == 2) w = (w & ~0xFFu) | (0x7Fu + (rng() % 3));
    int32_t raw;
    std::memcpy(&raw, &w, sizeof raw);
    const int shift = static_cast<int>(rng() % 31);
    raw = static_cast<int32_t>(raw >> shift);  // every magnitude, not only 2^31
    expectAllAgree(raw, static_cast<uint8_t>(rng() % (OBSCTL_PROTO_MAX_FRAC + 1)));
  }
}

TEST(SampleValue, Float32WordsAreTheirBits) {
  for (float f : {0.0f, -0.0f, 1.5f, -3.25e-20f, std::numeric_limits<float>::infinity(),
                  std::numeric_limits<float>::denorm_min()}) {
    EXPECT_EQ(bitsOf(obsctl_proto_sample_value(bitsOf(f), OBSCTL_PROTO_FORMAT_FLOAT32)), bitsOf(f));
  }
  const float nan = obsctl_proto_sample_value(0x7FC00001u, OBSCTL_PROTO_FORMAT_FLOAT32);
  EXPECT_EQ(bitsOf(nan), 0x7FC00001u);
}

TEST(SampleValue, AFormatPastTheFixedRangeIsNotANumber) {
  EXPECT_TRUE(std::isnan(obsctl_proto_sample_value(1234u, OBSCTL_PROTO_MAX_FRAC + 1)));
  EXPECT_TRUE(std::isnan(obsctl_proto_sample_value(1234u, 0xFEu)));
}

}  // namespace
