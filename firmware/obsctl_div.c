/* obsctl_div.c - see obsctl_div.h */
#include "obsctl_div.h"

void obsctl_div_start(obsctl_div_t *d, uint32_t num, uint32_t den)
{
  d->num = num;
  d->den = den;
  d->rem = 0;
  d->bits_left = 32;
}

uint8_t obsctl_div_run(obsctl_div_t *d, uint8_t bits)
{
  uint32_t num = d->num;
  uint32_t rem = d->rem;
  const uint32_t den = d->den;
  uint8_t left = d->bits_left;
  if (bits > left) {
    bits = left;
  }
  left = (uint8_t)(left - bits);
  while (bits-- != 0) {
    /* rem can reach 2 den - 1 > 2^32 only when den > 2^31: its top bit is kept apart. */
    const uint8_t carry = (uint8_t)(rem >> 31);
    rem = (rem << 1) | (num >> 31);
    num <<= 1;
    if (carry || rem >= den) {
      rem -= den;
      num |= 1u;
    }
  }
  d->num = num;
  d->rem = rem;
  d->bits_left = left;
  return left == 0;
}
