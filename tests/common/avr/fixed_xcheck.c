/*
  fixed_xcheck.c - the fixed-point primitives of common/loop/obsctl_fixed.h on edge and
  random operands, printed so that the avr-gcc build (inline assembly, run under simavr)
  and the host build (portable C) can be diffed line by line. Edge results are printed
  one by one; 2 x 16384 random operand pairs per primitive are folded into a checksum
  per 4096 (rotate-add, so any one differing result changes it).
*/
#include <stdint.h>

#include "loop/obsctl_fixed.h"
#include "xcheck_out.h"

static uint32_t lcg = 12345u;
static uint32_t next_random(void)
{
  lcg = lcg * 1664525u + 1013904223u;
  return lcg;
}

static uint32_t fold(uint32_t sum, uint32_t v) { return ((sum << 5) | (sum >> 27)) + v; }

static const int32_t edge_v[] = {0, 1, -1, 255, 256, -256, 0x7FFFFF, -0x800000, 0x12345678, -0x12345678,
                                 INT32_MAX, INT32_MIN, INT32_MAX - 255, INT32_MIN + 255, 0x40000000, -0x40000000};
static const uint16_t edge_c[] = {0, 1, 2, 255, 256, 0x7FFF, 0x8000, 0xFFFF, 0x1234, 0xFF00};

static void line(const char *label, uint32_t v)
{
  out_str(label);
  out_char(' ');
  out_hex32(v);
  out_char('\n');
}

int main(void)
{
  uint8_t i, j;
  uint16_t k;
  uint8_t round;
  out_init();
  out_str("obsctl fixed xcheck\n");
  for (i = 0; i < sizeof edge_v / sizeof edge_v[0]; i++) {
    for (j = 0; j < sizeof edge_c / sizeof edge_c[0]; j++) {
      int32_t acc = (int32_t)(0x01020304u * (uint32_t)(j + 1));
      out_hex8(i);
      out_hex8(j);
      out_char(' ');
      out_hex32((uint32_t)obsctl_fx_mul(edge_v[i], (int16_t)edge_c[j]));
      out_char(' ');
      out_hex32((uint32_t)obsctl_fx_mulu(edge_v[i], edge_c[j]));
      out_char(' ');
      out_hex32((uint32_t)obsctl_fx_mac(acc, &edge_v[i], edge_c[j]));
      out_char(' ');
      out_hex32((uint32_t)obsctl_fx_msc(acc, &edge_v[i], edge_c[j]));
      out_char(' ');
      out_hex32((uint32_t)obsctl_fx_mac16(acc, &edge_v[i], edge_c[j]));
      out_char(' ');
      out_hex32((uint32_t)obsctl_fx_msc16(acc, &edge_v[i], edge_c[j]));
      out_char(' ');
      out_hex32((uint32_t)obsctl_fx_mul16(edge_v[i], (int16_t)edge_c[j]));
      out_char(' ');
      out_hex32((uint32_t)obsctl_fx_mulu16(edge_v[i], edge_c[j]));
      out_char('\n');
    }
  }
  for (round = 0; round < 4; round++) {
    uint32_t smul = 0, smulu = 0, smac = 0, smsc = 0, smac16 = 0, smsc16 = 0, smul16 = 0, smulu16 = 0, ssin = 0, ssat = 0, sshr = 0;
    for (k = 0; k < 4096; k++) {
      const int32_t v = (int32_t)next_random();
      const uint16_t c = (uint16_t)(next_random() >> 16);
      const int32_t acc = (int32_t)next_random();
      smul = fold(smul, (uint32_t)obsctl_fx_mul(v, (int16_t)c));
      smul16 = fold(smul16, (uint32_t)obsctl_fx_mul16(v, (int16_t)c));
      smulu16 = fold(smulu16, (uint32_t)obsctl_fx_mulu16(v, c));
      smulu = fold(smulu, (uint32_t)obsctl_fx_mulu(v, c));
      smac = fold(smac, (uint32_t)obsctl_fx_mac(acc, &v, c));
      smsc = fold(smsc, (uint32_t)obsctl_fx_msc(acc, &v, c));
      smac16 = fold(smac16, (uint32_t)obsctl_fx_mac16(acc, &v, c));
      smsc16 = fold(smsc16, (uint32_t)obsctl_fx_msc16(acc, &v, c));
      ssin = fold(ssin, (uint32_t)obsctl_fx_sin_turns((uint32_t)v));
      ssin = fold(ssin, (uint32_t)obsctl_fx_sin_inline((uint32_t)acc));
      ssat = fold(ssat, (uint32_t)obsctl_fx_add_sat(v, acc));
      /* Constant shift counts, as the generated code has them. */
      sshr = fold(sshr, (uint32_t)obsctl_fx_shr(v, 5) ^ (uint32_t)obsctl_fx_shr(acc, 6));
      sshr = fold(sshr, (uint32_t)obsctl_fx_shr(v, 7) ^ (uint32_t)obsctl_fx_shr(acc, 3));
      sshr = fold(sshr, (uint32_t)obsctl_fx_shr(v, 14) ^ (uint32_t)obsctl_fx_shr(acc, 21));
    }
    line("mul", smul);
    line("mulu", smulu);
    line("mac", smac);
    line("msc", smsc);
    line("mul16", smul16);
    line("mulu16", smulu16);
    line("mac16", smac16);
    line("msc16", smsc16);
    line("sin", ssin);
    line("sat", ssat);
    line("shr", sshr);
  }
  line("saturations", obsctl_fx_saturations);
  line("sat max b", (uint32_t)obsctl_fx_add_sat(1, INT32_MAX));
  line("sat min b", (uint32_t)obsctl_fx_add_sat(-1, INT32_MIN));
  line("sat none", (uint32_t)obsctl_fx_add_sat(INT32_MAX, INT32_MIN));
  line("sat max", (uint32_t)obsctl_fx_add_sat(INT32_MAX, 1));
  line("sat min", (uint32_t)obsctl_fx_add_sat(INT32_MIN, -1));
  line("sin quarter", (uint32_t)obsctl_fx_sin_turns(0x40000000UL));
  line("sin last cell", (uint32_t)obsctl_fx_sin_inline(0xFFFFFFFFUL));
  line("sin peak", (uint32_t)obsctl_fx_sin_inline(0x3FFFFF00UL));
  out_str("end\n");
  out_done();
  return 0;
}
