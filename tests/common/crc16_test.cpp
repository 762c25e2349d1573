// CRC-16/MCRF4XX of the wire protocol against the catalogue, an independent
// Rocksoft-model implementation, and avr-libc's documented C equivalent of
// _crc_ccitt_update (the routine the firmware build uses).
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "protocol/obsctl_crc16.h"

namespace {

const std::string kCheck = "123456789";

const uint8_t* bytes(const std::string& s) { return reinterpret_cast<const uint8_t*>(s.data()); }

uint16_t reflect16(uint16_t v)
{
  uint16_t r = 0;
  for (int i = 0; i < 16; ++i) {
    if (v & (1u << i)) r = static_cast<uint16_t>(r | (1u << (15 - i)));
  }
  return r;
}

uint8_t reflect8(uint8_t v)
{
  uint8_t r = 0;
  for (int i = 0; i < 8; ++i) {
    if (v & (1u << i)) r = static_cast<uint8_t>(r | (1u << (7 - i)));
  }
  return r;
}

// Textbook MSB-first CRC with explicit reflection: shares no code or trick
// with the implementation under test.
uint16_t rocksoft(const std::vector<uint8_t>& data, uint16_t init, bool refin, bool refout,
                  uint16_t xorout)
{
  uint16_t crc = init;
  for (uint8_t b : data) {
    crc = static_cast<uint16_t>(crc ^ ((refin ? reflect8(b) : b) << 8));
    for (int i = 0; i < 8; ++i) {
      crc = static_cast<uint16_t>((crc & 0x8000u) ? (crc << 1) ^ 0x1021u : crc << 1);
    }
  }
  if (refout) crc = reflect16(crc);
  return static_cast<uint16_t>(crc ^ xorout);
}

// Verbatim from the comment above _crc_ccitt_update in avr-libc 2.0's util/crc16.h.
#define lo8(x) static_cast<uint8_t>((x) & 0xFFu)
#define hi8(x) static_cast<uint8_t>((x) >> 8)
uint16_t avr_libc_crc_ccitt_update(uint16_t crc, uint8_t data)
{
  data ^= lo8(crc);
  data = static_cast<uint8_t>(data ^ (data << 4));
  return static_cast<uint16_t>((((uint16_t)data << 8) | hi8(crc)) ^ (uint8_t)(data >> 4) ^
                               ((uint16_t)data << 3));
}
#undef lo8
#undef hi8

std::vector<uint8_t> vec(const std::string& s) { return {s.begin(), s.end()}; }

}  // namespace

TEST(Crc16, CatalogueCheckValue)
{
  EXPECT_EQ(obsctl_crc16(bytes(kCheck), kCheck.size()), 0x6F91);
  EXPECT_EQ(OBSCTL_CRC16_CHECK, 0x6F91u);
  EXPECT_EQ(OBSCTL_CRC16_INIT, 0xFFFFu);
}

// Same engine, other catalogue entries: KERMIT is init 0, X-25 adds xorout 0xFFFF.
TEST(Crc16, RelatedCatalogueEntries)
{
  EXPECT_EQ(obsctl_crc16_update_block(0x0000, bytes(kCheck), kCheck.size()), 0x2189);
  EXPECT_EQ(obsctl_crc16(bytes(kCheck), kCheck.size()) ^ 0xFFFFu, 0x906Eu);
}

TEST(Crc16, EmptyIsInit)
{
  EXPECT_EQ(obsctl_crc16(nullptr, 0), 0xFFFF);
}

TEST(Crc16, FixedVectors)
{
  // Pinned values, computed once with a separate Python bitwise CRC.
  struct V { std::string in; uint16_t crc; };
  const V vs[] = {
      {std::string(1, '\0'), 0x0F87},
      {"A", 0x5C0A},
      {std::string(4, '\xFF'), 0xF0B8},
      {"The quick brown fox jumps over the lazy dog", 0x6CA7},
  };
  for (const V& v : vs) {
    EXPECT_EQ(rocksoft(vec(v.in), 0xFFFF, true, true, 0), v.crc) << v.in;
    EXPECT_EQ(obsctl_crc16(bytes(v.in), v.in.size()), v.crc) << v.in;
  }
}

TEST(Crc16, MatchesIndependentModelOnRandomData)
{
  std::mt19937 rng(1234);
  for (int t = 0; t < 500; ++t) {
    std::vector<uint8_t> d(rng() % 300);
    for (auto& b : d) b = static_cast<uint8_t>(rng());
    EXPECT_EQ(obsctl_crc16(d.data(), d.size()), rocksoft(d, 0xFFFF, true, true, 0));
  }
}

TEST(Crc16, BlockEqualsBytewise)
{
  uint16_t a = OBSCTL_CRC16_INIT;
  for (char c : kCheck) a = obsctl_crc16_update(a, static_cast<uint8_t>(c));
  uint16_t b = obsctl_crc16_update_block(OBSCTL_CRC16_INIT, bytes(kCheck), 4);
  b = obsctl_crc16_update_block(b, bytes(kCheck) + 4, kCheck.size() - 4);
  EXPECT_EQ(a, 0x6F91);
  EXPECT_EQ(b, 0x6F91);
}

// Exhaustive, so the host routine is the firmware's routine (as documented by
// avr-libc) for every state and byte; the asm itself is compared under simavr
// by tests/common/avr_check.sh.
TEST(Crc16, EqualsAvrLibcCEquivalentForEveryStateAndByte)
{
  uint32_t mismatches = 0;
  for (uint32_t crc = 0; crc <= 0xFFFFu; ++crc) {
    for (uint32_t b = 0; b <= 0xFFu; ++b) {
      if (obsctl_crc16_update(static_cast<uint16_t>(crc), static_cast<uint8_t>(b)) !=
          avr_libc_crc_ccitt_update(static_cast<uint16_t>(crc), static_cast<uint8_t>(b))) {
        ++mismatches;
      }
    }
  }
  EXPECT_EQ(mismatches, 0u);
}

// The frame appends the CRC little-endian; for a reflected CRC without xorout
// the CRC over data+CRC is then zero.
TEST(Crc16, ZeroResidueWithLittleEndianAppend)
{
  std::mt19937 rng(99);
  for (int t = 0; t < 100; ++t) {
    std::vector<uint8_t> d(1 + rng() % 100);
    for (auto& b : d) b = static_cast<uint8_t>(rng());
    uint16_t c = obsctl_crc16(d.data(), d.size());
    d.push_back(static_cast<uint8_t>(c & 0xFF));
    d.push_back(static_cast<uint8_t>(c >> 8));
    EXPECT_EQ(obsctl_crc16(d.data(), d.size()), 0);
  }
}
