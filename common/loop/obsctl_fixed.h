/*
  obsctl_fixed.h - the fixed-point arithmetic of the fast loop step (FIXED_POINT.md)

  Every signal is an int32 with a number of fractional bits the host chose from its
  range (the OBSCTL_FX_* formats of the generated header). Three operations carry the
  whole step, each with exactly one definition that the AVR and the host both compute:

    obsctl_fx_mul(v, c) = floor(floor(v / 2^8) * c / 2^8)   int32 x int16, |result| < 2^30
    obsctl_fx_mulu(v, c): the same with c a uint16 (the generated products: the
                         generator subtracts the product of a negative coefficient)
    obsctl_fx_add_sat(a, b) = a + b clamped to [INT32_MIN, INT32_MAX]
    obsctl_fx_sin_turns(phase) = sin(2 pi phase / 2^32) in Q31, table and interpolation

  The narrow forms (obsctl_fx_mac16, obsctl_fx_mul16, obsctl_fx_mulu16) read only v's top
  16 bits, for the products whose error budget allows it (FIXED_POINT.md). The multiply drops v's low byte: a 24 x 16 product is six 8 x 8 MULs on the AVR where
  avr-gcc would call its 64-bit multiply (~358 cycles). The byte dropped costs at most
  |c| * 255 / 2^16 < 128 units of the result's last place, far below the coefficient's
  own rounding (a 15-bit c): FIXED_POINT.md has the error budget. On the AVR the multiply
  is inline assembly; everywhere else it is the portable C line below, and the two are
  checked against each other on random and edge operands under simavr
  (tests/common/avr_fixed_check.sh).
*/
#ifndef OBSCTL_FIXED_H
#define OBSCTL_FIXED_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef int32_t obsctl_fx_t;

/* The products' index operands must be constants where the asm reads them (a displacement),
   so those products are inlined even where the optimiser would not. */
#if defined(__GNUC__)
#define OBSCTL_FX_ALWAYS_INLINE static inline __attribute__((always_inline))
#else
#define OBSCTL_FX_ALWAYS_INLINE static inline
#endif

static inline int32_t obsctl_fx_mulu_portable(int32_t v, uint16_t c)
{
  return (int32_t)(((int64_t)(v >> 8) * c) >> 8);
}

static inline int32_t obsctl_fx_mul_portable(int32_t v, int16_t c)
{
  /* >> of a negative int is arithmetic in every compiler this code meets (gcc, clang,
     avr-gcc document it); the product fits in 39 bits. */
  return (int32_t)(((int64_t)(v >> 8) * c) >> 8);
}

#if defined(__AVR__) && !defined(OBSCTL_FX_PORTABLE)
static inline int32_t obsctl_fx_mul(int32_t v, int16_t c)
{
  /* v = a3 a2 a1 a0 (a0 unused), c = b1 b0; the product of (a3 a2 a1) and (b1 b0) is 40
     bits at byte offsets 0..4, and the result is its bytes 1..4 (R0..R3). Byte 0 only
     ever holds the low byte of a1 b0, so it never carries and is not kept. Signed
     partial products (MULS, MULSU leave bit 15 in C) are sign-extended by subtracting
     C from the bytes above them. */
  int32_t r;
  uint8_t z;
  __asm__("clr  %[z]\n\t"
          "mul  %B[v], %A[c]\n\t" /* a1 b0 at 0 */
          "mov  %A[r], r1\n\t"
          "muls %D[v], %B[c]\n\t" /* a3 b1 at 3 */
          "mov  %C[r], r0\n\t"
          "mov  %D[r], r1\n\t"
          "mul  %C[v], %A[c]\n\t" /* a2 b0 at 1: R1 cannot overflow (r1 <= 0xFE) */
          "clr  %B[r]\n\t"
          "add  %A[r], r0\n\t"
          "adc  %B[r], r1\n\t"
          "mulsu %D[v], %A[c]\n\t" /* a3 b0 at 2, signed */
          "sbc  %D[r], %[z]\n\t"
          "add  %B[r], r0\n\t"
          "adc  %C[r], r1\n\t"
          "adc  %D[r], %[z]\n\t"
          "mulsu %B[c], %B[v]\n\t" /* b1 a1 at 1, signed */
          "sbc  %C[r], %[z]\n\t"
          "sbc  %D[r], %[z]\n\t"
          "add  %A[r], r0\n\t"
          "adc  %B[r], r1\n\t"
          "adc  %C[r], %[z]\n\t"
          "adc  %D[r], %[z]\n\t"
          "mulsu %B[c], %C[v]\n\t" /* b1 a2 at 2, signed */
          "sbc  %D[r], %[z]\n\t"
          "add  %B[r], r0\n\t"
          "adc  %C[r], r1\n\t"
          "adc  %D[r], %[z]\n\t"
          "clr  r1"
          : [r] "=&r"(r), [z] "=&r"(z)
          : [v] "a"(v), [c] "a"(c)
          : "r0");
  return r;
}

static inline int32_t obsctl_fx_mulu(int32_t v, uint16_t c)
{
  /* As obsctl_fx_mul with c unsigned: only the two products of a3 are signed (MULSU),
     and only a3 and c need the registers MULSU can read, so avr-gcc moves less. */
  int32_t r;
  uint8_t z;
  __asm__("clr  %[z]\n\t"
          "mul  %A[lo], %A[c]\n\t" /* a1 b0 at 0 */
          "mov  %A[r], r1\n\t"
          "mulsu %[hi], %B[c]\n\t" /* a3 b1 at 3, signed */
          "mov  %C[r], r0\n\t"
          "mov  %D[r], r1\n\t"
          "mul  %B[lo], %A[c]\n\t" /* a2 b0 at 1 */
          "clr  %B[r]\n\t"
          "add  %A[r], r0\n\t"
          "adc  %B[r], r1\n\t"
          "mul  %A[lo], %B[c]\n\t" /* a1 b1 at 1 */
          "add  %A[r], r0\n\t"
          "adc  %B[r], r1\n\t"
          "adc  %C[r], %[z]\n\t"
          "adc  %D[r], %[z]\n\t"
          "mul  %B[lo], %B[c]\n\t" /* a2 b1 at 2 */
          "add  %B[r], r0\n\t"
          "adc  %C[r], r1\n\t"
          "adc  %D[r], %[z]\n\t"
          "mulsu %[hi], %A[c]\n\t" /* a3 b0 at 2, signed */
          "sbc  %D[r], %[z]\n\t"
          "add  %B[r], r0\n\t"
          "adc  %C[r], r1\n\t"
          "adc  %D[r], %[z]\n\t"
          "clr  r1"
          : [r] "=&r"(r), [z] "=&r"(z)
          : [lo] "r"((uint16_t)(v >> 8)), [hi] "a"((int8_t)(v >> 24)), [c] "a"(c)
          : "r0");
  return r;
}

/* acc + obsctl_fx_mulu(*v, c) and acc - obsctl_fx_mulu(*v, c), reading v's top three bytes
   straight from memory and adding each partial product into acc (the same bytes 1..4 of
   the 40-bit product as obsctl_fx_mulu: byte 0 has one contributor and never carries),
   so that a generated sum is a chain of these in a few registers. op/opc are add/adc or
   sub/sbc; sx undoes a signed product's borrow (sbc for add, adc for sub). */
#define OBSCTL_FX_MAC_ASM(op, opc, sx)                                                    \
  __asm__ __volatile__("ldd  %A[lo], %a[p]+%[o]+1\n\t"                                                 \
          "ldd  %B[lo], %a[p]+%[o]+2\n\t"                                                 \
          "ldd  %[hi], %a[p]+%[o]+3\n\t"                                                  \
          "mul  %A[lo], %A[c]\n\t" /* a1 b0, high byte at R0 */                           \
          op "  %A[acc], r1\n\t" opc " %B[acc], %[z]\n\t" opc " %C[acc], %[z]\n\t"        \
          opc " %D[acc], %[z]\n\t"                                                        \
          "mul  %B[lo], %A[c]\n\t" /* a2 b0 at R0 */                                      \
          op "  %A[acc], r0\n\t" opc " %B[acc], r1\n\t" opc " %C[acc], %[z]\n\t"          \
          opc " %D[acc], %[z]\n\t"                                                        \
          "mul  %A[lo], %B[c]\n\t" /* a1 b1 at R0 */                                      \
          op "  %A[acc], r0\n\t" opc " %B[acc], r1\n\t" opc " %C[acc], %[z]\n\t"          \
          opc " %D[acc], %[z]\n\t"                                                        \
          "mul  %B[lo], %B[c]\n\t" /* a2 b1 at R1 */                                      \
          op "  %B[acc], r0\n\t" opc " %C[acc], r1\n\t" opc " %D[acc], %[z]\n\t"          \
          "mulsu %[hi], %A[c]\n\t" /* a3 b0 at R1, signed: C = its sign */                \
          sx "  %D[acc], %[z]\n\t"                                                        \
          op "  %B[acc], r0\n\t" opc " %C[acc], r1\n\t" opc " %D[acc], %[z]\n\t"          \
          "mulsu %[hi], %B[c]\n\t" /* a3 b1 at R2, signed: its sign is above R3 */        \
          op "  %C[acc], r0\n\t" opc " %D[acc], r1\n\t"                                  \
          "clr  r1"                                                                       \
          : [acc] "+r"(acc), [lo] "=&r"(lo), [hi] "=&a"(hi)                               \
          : [p] "b"(v), [o] "n"(4 * i), [c] "a"(c), [z] "r"((uint8_t)0) /* one zero shared */ \
          : "r0")

/* acc +- obsctl_fx_mulu(v[i], c), i a constant: one base pointer and a displacement per
   element, so a row's products share a pointer register (avr-gcc would otherwise keep a
   pointer per element and reload it before each product). */
OBSCTL_FX_ALWAYS_INLINE int32_t obsctl_fx_mac_at(int32_t acc, const int32_t *v, uint8_t i, uint16_t c)
{
  uint16_t lo;
  uint8_t hi;
  OBSCTL_FX_MAC_ASM("add", "adc", "sbc");
  return acc;
}

OBSCTL_FX_ALWAYS_INLINE int32_t obsctl_fx_msc_at(int32_t acc, const int32_t *v, uint8_t i, uint16_t c)
{
  uint16_t lo;
  uint8_t hi;
  OBSCTL_FX_MAC_ASM("sub", "sbc", "adc");
  return acc;
}

/* acc +- floor(v / 2^16) c: the same scale as obsctl_fx_mac (v c / 2^16), from v's top two
   bytes only, four MULs instead of six and one load less. It drops v's low 16 bits: the
   error is below c units of the result's last place (c / 2^8 times obsctl_fx_mac's), so
   the generator takes it only for a product whose error budget allows it
   (FIXED_POINT.md, "Narrow products"). The 32-bit product is exact, so nothing is dropped
   below it: a2 b0 at 0, a2 b1 and a3 b0 at 1, a3 b1 at 2 (a3 signed). */
#define OBSCTL_FX_MAC16_ASM(op, opc, sx)                                                  \
  __asm__ __volatile__("ldd  %[lo], %a[p]+%[o]+2\n\t"                                                  \
          "ldd  %[hi], %a[p]+%[o]+3\n\t"                                                  \
          "mul  %[lo], %A[c]\n\t" /* a2 b0 at 0 */                                        \
          op "  %A[acc], r0\n\t" opc " %B[acc], r1\n\t" opc " %C[acc], %[z]\n\t"          \
          opc " %D[acc], %[z]\n\t"                                                        \
          "mul  %[lo], %B[c]\n\t" /* a2 b1 at 1 */                                        \
          op "  %B[acc], r0\n\t" opc " %C[acc], r1\n\t" opc " %D[acc], %[z]\n\t"          \
          "mulsu %[hi], %A[c]\n\t" /* a3 b0 at 1, signed: C = its sign */                 \
          sx "  %D[acc], %[z]\n\t"                                                        \
          op "  %B[acc], r0\n\t" opc " %C[acc], r1\n\t" opc " %D[acc], %[z]\n\t"          \
          "mulsu %[hi], %B[c]\n\t" /* a3 b1 at 2, signed: its sign is above byte 3 */     \
          op "  %C[acc], r0\n\t" opc " %D[acc], r1\n\t"                                  \
          "clr  r1"                                                                       \
          : [acc] "+r"(acc), [lo] "=&r"(lo), [hi] "=&a"(hi)                               \
          : [p] "b"(v), [o] "n"(4 * i), [c] "a"(c), [z] "r"((uint8_t)0) /* one zero shared */ \
          : "r0")

/* floor(v / 2^16) c, c signed: the sine arguments' obsctl_fx_mul from v's top two bytes
   (the generator adds back the mean loss, c / 2). An exact 16 x 16 product: a2 c0 at 0,
   a3 c0 and c1 a2 at 1, a3 c1 at 2. */
static inline int32_t obsctl_fx_mul16(int32_t v, int16_t c)
{
  int32_t r;
  uint8_t z;
  __asm__("clr  %[z]\n\t"
          "muls %D[v], %B[c]\n\t" /* a3 c1 at 2 */
          "movw %C[r], r0\n\t"
          "mul  %C[v], %A[c]\n\t" /* a2 c0 at 0 */
          "movw %A[r], r0\n\t"
          "mulsu %D[v], %A[c]\n\t" /* a3 c0 at 1, signed */
          "sbc  %D[r], %[z]\n\t"
          "add  %B[r], r0\n\t"
          "adc  %C[r], r1\n\t"
          "adc  %D[r], %[z]\n\t"
          "mulsu %B[c], %C[v]\n\t" /* c1 a2 at 1, signed */
          "sbc  %D[r], %[z]\n\t"
          "add  %B[r], r0\n\t"
          "adc  %C[r], r1\n\t"
          "adc  %D[r], %[z]\n\t"
          "clr  r1"
          : [r] "=&r"(r), [z] "=&r"(z)
          : [v] "a"(v), [c] "a"(c)
          : "r0");
  return r;
}

/* floor(v / 2^16) c, c unsigned: a generated product of a value in registers (a sine)
   whose error budget allows v's top 16 bits. a2 c0 at 0, a2 c1 and a3 c0 at 1, a3 c1 at
   2 (a3 signed). */
static inline int32_t obsctl_fx_mulu16(int32_t v, uint16_t c)
{
  int32_t r;
  uint8_t z;
  __asm__("clr  %[z]\n\t"
          "mulsu %D[v], %B[c]\n\t" /* a3 c1 at 2, signed */
          "movw %C[r], r0\n\t"
          "mul  %C[v], %A[c]\n\t" /* a2 c0 at 0 */
          "movw %A[r], r0\n\t"
          "mulsu %D[v], %A[c]\n\t" /* a3 c0 at 1, signed */
          "sbc  %D[r], %[z]\n\t"
          "add  %B[r], r0\n\t"
          "adc  %C[r], r1\n\t"
          "adc  %D[r], %[z]\n\t"
          "mul  %C[v], %B[c]\n\t" /* a2 c1 at 1 */
          "add  %B[r], r0\n\t"
          "adc  %C[r], r1\n\t"
          "adc  %D[r], %[z]\n\t"
          "clr  r1"
          : [r] "=&r"(r), [z] "=&r"(z)
          : [v] "a"(v), [c] "a"(c)
          : "r0");
  return r;
}

OBSCTL_FX_ALWAYS_INLINE int32_t obsctl_fx_mac16_at(int32_t acc, const int32_t *v, uint8_t i, uint16_t c)
{
  uint8_t lo, hi;
  OBSCTL_FX_MAC16_ASM("add", "adc", "sbc");
  return acc;
}

OBSCTL_FX_ALWAYS_INLINE int32_t obsctl_fx_msc16_at(int32_t acc, const int32_t *v, uint8_t i, uint16_t c)
{
  uint8_t lo, hi;
  OBSCTL_FX_MAC16_ASM("sub", "sbc", "adc");
  return acc;
}
#else
static inline int32_t obsctl_fx_mul(int32_t v, int16_t c) { return obsctl_fx_mul_portable(v, c); }
static inline int32_t obsctl_fx_mac_at(int32_t acc, const int32_t *v, uint8_t i, uint16_t c)
{
  return (int32_t)((uint32_t)acc + (uint32_t)obsctl_fx_mulu_portable(v[i], c));
}
static inline int32_t obsctl_fx_msc_at(int32_t acc, const int32_t *v, uint8_t i, uint16_t c)
{
  return (int32_t)((uint32_t)acc - (uint32_t)obsctl_fx_mulu_portable(v[i], c));
}
static inline int32_t obsctl_fx_mulu(int32_t v, uint16_t c) { return obsctl_fx_mulu_portable(v, c); }
static inline int32_t obsctl_fx_mul16(int32_t v, int16_t c) { return (int32_t)(v >> 16) * c; }
static inline int32_t obsctl_fx_mulu16(int32_t v, uint16_t c) { return (int32_t)(v >> 16) * (int32_t)c; }
static inline int32_t obsctl_fx_mac16_at(int32_t acc, const int32_t *v, uint8_t i, uint16_t c)
{
  return (int32_t)((uint32_t)acc + (uint32_t)((int32_t)(v[i] >> 16) * (int32_t)c));
}
static inline int32_t obsctl_fx_msc16_at(int32_t acc, const int32_t *v, uint8_t i, uint16_t c)
{
  return (int32_t)((uint32_t)acc - (uint32_t)((int32_t)(v[i] >> 16) * (int32_t)c));
}
#endif

/* The products from memory are volatile asm, kept in program order, which read memory the
   compiler does not see them read: a step stores what they read, then this barrier. */
#if defined(__GNUC__)
#define OBSCTL_FX_MEMORY_BARRIER() __asm__ __volatile__("" ::: "memory")
#else
#define OBSCTL_FX_MEMORY_BARRIER() ((void)0)
#endif

/* The same products at *v (v any pointer, the form the primitive tests use). */
static inline int32_t obsctl_fx_mac(int32_t acc, const int32_t *v, uint16_t c) { return obsctl_fx_mac_at(acc, v, 0, c); }
static inline int32_t obsctl_fx_msc(int32_t acc, const int32_t *v, uint16_t c) { return obsctl_fx_msc_at(acc, v, 0, c); }
static inline int32_t obsctl_fx_mac16(int32_t acc, const int32_t *v, uint16_t c) { return obsctl_fx_mac16_at(acc, v, 0, c); }
static inline int32_t obsctl_fx_msc16(int32_t acc, const int32_t *v, uint16_t c) { return obsctl_fx_msc16_at(acc, v, 0, c); }

/* g (1 + fnoise / 2^16): the scenario's noise on f, skipped when there is none. The
   product reads g's top 16 bits (below |fnoise| units of g's last place off, a few 2^-17
   of g: the generator's bounds count it). */
static inline int32_t obsctl_fx_noisy(int32_t g, int16_t fnoise)
{
  return fnoise != 0 ? g + obsctl_fx_mul16(g, fnoise) : g;
}

/* Counts saturations, so a test can show that the formats hold every scenario's range
   (it stays 0) and that a forced overflow clamps instead of wrapping. */
extern uint16_t obsctl_fx_saturations;

static inline int32_t obsctl_fx_add_sat(int32_t a, int32_t b)
{
  int32_t s;
#if defined(__AVR__) && !defined(OBSCTL_FX_PORTABLE)
  /* The AVR's V flag says it, and the clamp and the count stay inside the assembly: the
     path without overflow is the four adds and one branch (avr-gcc makes a flag byte and
     tests it again otherwise). On overflow a and b have one sign and the wrapped sum the
     other: all its bytes become the complement of that sign, then bit 31 flips
     (0x7FFFFFFF for b >= 0, 0x80000000 for b < 0). */
  uint8_t t;
  s = a;
  __asm__("add  %A[s], %A[b]\n\t"
          "adc  %B[s], %B[b]\n\t"
          "adc  %C[s], %C[b]\n\t"
          "adc  %D[s], %D[b]\n\t"
          "brvc 1f\n\t"
          "lsl  %D[s]\n\t"
          "sbc  %A[s], %A[s]\n\t"
          "mov  %B[s], %A[s]\n\t"
          "mov  %C[s], %A[s]\n\t"
          "mov  %D[s], %A[s]\n\t"
          "ldi  %[t], 0x80\n\t"
          "eor  %D[s], %[t]\n\t"
          "lds  %[t], %[count]\n\t"
          "subi %[t], 0xFF\n\t"
          "sts  %[count], %[t]\n\t"
          "lds  %[t], %[count]+1\n\t"
          "sbci %[t], 0xFF\n\t"
          "sts  %[count]+1, %[t]\n"
          "1:"
          : [s] "+r"(s), [t] "=&d"(t), "+m"(obsctl_fx_saturations)
          : [b] "r"(b), [count] "i"(&obsctl_fx_saturations));
  return s;
#else
  if (__builtin_add_overflow(a, b, &s)) {
    obsctl_fx_saturations++;
    return b < 0 ? INT32_MIN : INT32_MAX;
  }
  return s;
#endif
}

/* x >> k, arithmetic, for a constant k < 32. From 6 bits on, a byte move and a shift the other
   way (plus the low byte's bits) cost the AVR less than k one-bit shifts of four bytes:
   x >> k = (x >> 8) 2^(8 - k) + (x mod 2^8) >> k. The same value on every target. */
static inline int32_t obsctl_fx_shr(int32_t x, uint8_t k)
{
#if defined(__AVR__)
  /* Whole bytes first (register moves); avr-gcc would loop k times. */
  if (k >= 16) {
    return obsctl_fx_shr(x >> 16, (uint8_t)(k - 16));
  }
  if (k >= 8) {
    return obsctl_fx_shr(x >> 8, (uint8_t)(k - 8));
  }
  /* Unrolled: avr-gcc loops from 3 bits on (7 cycles a bit), and makes 16-bit shifts of
     (uint8_t)x >> k. Up to 5 bits four cycles a bit; 6 and 7 bits the byte move and
     8 - k left shifts of five bytes, x's low byte below the moved ones. */
  if (__builtin_constant_p(k) && k >= 1 && k <= 5) {
    __asm__(".rept %[k]\n\t"
            "asr  %D[x]\n\t"
            "ror  %C[x]\n\t"
            "ror  %B[x]\n\t"
            "ror  %A[x]\n\t"
            ".endr"
            : [x] "+r"(x)
            : [k] "n"(k));
    return x;
  }
  if (__builtin_constant_p(k) && k >= 6) {
    int32_t r;
    uint8_t low;
    __asm__("mov  %[low], %A[x]\n\t"
            "mov  %A[r], %B[x]\n\t"
            "mov  %B[r], %C[x]\n\t"
            "mov  %C[r], %D[x]\n\t"
            "mov  %D[r], %D[x]\n\t"
            "lsl  %D[r]\n\t"
            "sbc  %D[r], %D[r]\n\t"
            ".rept %[left]\n\t"
            "lsl  %[low]\n\t"
            "rol  %A[r]\n\t"
            "rol  %B[r]\n\t"
            "rol  %C[r]\n\t"
            "rol  %D[r]\n\t"
            ".endr"
            : [r] "=&r"(r), [low] "=&r"(low)
            : [x] "r"(x), [left] "n"(8 - k));
    return r;
  }
  if (k >= 5) {
    return (int32_t)(((uint32_t)(x >> 8) << (8 - k)) | (uint32_t)((uint8_t)x >> k));
  }
#endif
  return x >> k;
}

/* Bound of |obsctl_fx_sin_turns(p) / 2^31 - sin(2 pi p / 2^32)| over all p: the linear
   interpolation over a 1/256 turn cell, (2 pi / 256)^2 / 8 = 7.53e-5, plus the Q15
   table's rounding (2^-16, and 2^-15 at the clipped peaks, 32767 for 1), plus the
   interpolation fraction's truncation to 16 bits (2 pi 2^-24 = 3.7e-7).
   tests/common/fixed_test.cpp measures it. */
#define OBSCTL_FX_SIN_ERR 1.07e-4

#ifdef __AVR__
#include <avr/pgmspace.h>
#define OBSCTL_FX_ROM PROGMEM
#else
#define OBSCTL_FX_ROM
#endif

/* sin(2 pi k / 256) in Q15 for k = 0..256 (obsctl_fixed_sin.c). */
extern const int16_t obsctl_fx_sin_q15[257] OBSCTL_FX_ROM;

/* s_k 2^16 + (s_k+1 - s_k) frac, k the phase's top byte and frac the next two: exact
   integer arithmetic, between s_k 2^16 and s_k+1 2^16, so no overflow. Inline: a call
   and the libgcc 16 x 16 multiply would cost the AVR twice the work. */
static inline int32_t obsctl_fx_sin_inline(uint32_t phase)
{
  const int16_t *p = &obsctl_fx_sin_q15[(uint8_t)(phase >> 24)];
  const uint16_t frac = (uint16_t)(phase >> 8);
#if defined(__AVR__) /* the table is in flash: no portable read of it here */
  int32_t r;
  int16_t s0, d;
  uint8_t z;
  __asm__("lpm  %A[s0], Z+\n\t"
          "lpm  %B[s0], Z+\n\t"
          "lpm  %A[d], Z+\n\t"
          "lpm  %B[d], Z\n\t"
          "sub  %A[d], %A[s0]\n\t"
          "sbc  %B[d], %B[s0]\n\t"
          "clr  %[z]\n\t"
          "mul  %A[d], %A[f]\n\t" /* d0 f0 at 0 */
          "mov  %A[r], r0\n\t"
          "mov  %B[r], r1\n\t"
          "mulsu %B[d], %B[f]\n\t" /* d1 f1 at 2, signed */
          "mov  %C[r], r0\n\t"
          "mov  %D[r], r1\n\t"
          "mul  %A[d], %B[f]\n\t" /* d0 f1 at 1 */
          "add  %B[r], r0\n\t"
          "adc  %C[r], r1\n\t"
          "adc  %D[r], %[z]\n\t"
          "mulsu %B[d], %A[f]\n\t" /* d1 f0 at 1, signed */
          "sbc  %D[r], %[z]\n\t"
          "add  %B[r], r0\n\t"
          "adc  %C[r], r1\n\t"
          "adc  %D[r], %[z]\n\t"
          "add  %C[r], %A[s0]\n\t"
          "adc  %D[r], %B[s0]\n\t"
          "clr  r1"
          : [r] "=&r"(r), [s0] "=&r"(s0), [d] "=&a"(d), [z] "=&r"(z), "+z"(p)
          : [f] "a"(frac)
          : "r0");
  return r;
#else
  return (int32_t)((uint32_t)(int32_t)p[0] << 16) + (int32_t)(p[1] - p[0]) * (int32_t)frac;
#endif
}

/* The same, out of line (pure, so the sine of an output the observer does not use is
   dropped with it). */
#if defined(__GNUC__)
__attribute__((pure))
#endif
int32_t obsctl_fx_sin_turns(uint32_t phase);

#ifdef __cplusplus
}
#endif

#endif
