/* obsctl_sin_table.c - see obsctl_sin_table.h */
#include "obsctl_sin_table.h"

#include <math.h>
#include <string.h>

#include "obsctl_sin_table_rom.h"

/* 2^24 / (2 pi): radians to 2^-24 turns. */
#define TURNS24_PER_RADIAN 2670176.8503f
#define QUARTER_TURN24 0x400000UL
/* Bit pattern of 512.0f: |x| below it (compared on the magnitude bits) keeps
   |x * TURNS24_PER_RADIAN| < 2^31, so the int32 conversion is defined. */
#define RANGE_BITS 0x44000000UL

float obsctl_sin_turns24(uint32_t phase)
{
  const uint8_t k = (uint8_t)(phase >> 16);
  /* 1 + frac / 2^16 as a float's bits: the AVR's u16 -> float conversion would cost
     more than the rest of the interpolation. */
  const uint16_t frac = (uint16_t)phase;
  /* Spelled as byte moves: a plain << 7 of a u32 is a 7-pass shift loop on the AVR. */
  const uint32_t one_plus_frac = 0x3F800000UL | ((uint32_t)(uint8_t)(frac >> 9) << 16) |
                                 ((uint32_t)(uint8_t)(frac >> 1) << 8) | (uint32_t)(uint8_t)(frac << 7);
  float m;
  memcpy(&m, &one_plus_frac, sizeof m);
  return OBSCTL_ROM_FLOAT(&obsctl_sin_ctab[k]) + OBSCTL_ROM_FLOAT(&obsctl_sin_dtab[k]) * m;
}

static uint8_t in_range(float x)
{
  uint32_t bits;
  memcpy(&bits, &x, sizeof bits);
  return (bits & 0x7FFFFFFFUL) < RANGE_BITS;
}

/* Truncation towards zero, not floor: for x < 0 the two's complement bits still give
   the right cell and fraction, off by at most 2^-24 turn. */
static uint32_t turns24(float x)
{
  return (uint32_t)(int32_t)(x * TURNS24_PER_RADIAN);
}

float obsctl_sin_table(float x)
{
  if (!in_range(x)) {
    return sinf(x);
  }
  return obsctl_sin_turns24(turns24(x));
}

float obsctl_cos_table(float x)
{
  if (!in_range(x)) {
    return cosf(x);
  }
  return obsctl_sin_turns24(turns24(x) + QUARTER_TURN24);
}
