/*
  obsctl_sin_table.h - sin and cos from a 256-entry table with linear interpolation

  The AVR's libm sin costs ~1720 cycles and the loop needs four per step; this costs
  about a third of that (docs/method.md, Target hardware). It is float-only and plain C arithmetic
  (one multiply, one float->int conversion, one multiply and one add in separate
  roundings), so the host float build and avr-gcc give bit-identical
  results; that is why the host float reference uses it too (obsctl_real.h).

  Error against the exact sine, for float inputs with |x| < 512: at most
  7.6e-5 + 1.1e-7 |x| (linear interpolation over a 2 pi / 256 cell: (2 pi/256)^2 / 8 =
  7.53e-5; the argument scaling in float adds |x| 2^-24 (1 + 2^-1)-ish; table and result
  rounding a few 1e-8). tests/common/sin_table_test.cpp measures it against libm over
  the whole range and pins the figure. |x| >= 512 (and inf, NaN) falls back to libm
  sinf/cosf: the loop never gets there, and a table gains nothing when the float
  argument itself is that coarse.
*/
#ifndef OBSCTL_SIN_TABLE_H
#define OBSCTL_SIN_TABLE_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define OBSCTL_SIN_TABLE_SIZE 256u

/* Bound of |obsctl_sin_table(x) - sin(x)| for |x| < OBSCTL_SIN_TABLE_RANGE:
   OBSCTL_SIN_TABLE_ERR_ABS + OBSCTL_SIN_TABLE_ERR_REL * |x|. */
#define OBSCTL_SIN_TABLE_RANGE   512.0f
#define OBSCTL_SIN_TABLE_ERR_ABS 7.6e-5
#define OBSCTL_SIN_TABLE_ERR_REL 1.1e-7

/* sin(2 pi phase / 2^24): the low 24 bits of phase are a fraction of a turn. The noise
   scenarios use this directly (their phase is already an integer). */
/* Pure (no side effects): lets the compiler drop a call whose result is unused, such
   as g(xhat) of an output the observer does not use. */
#if defined(__GNUC__)
#define OBSCTL_PURE __attribute__((pure))
#else
#define OBSCTL_PURE
#endif

OBSCTL_PURE float obsctl_sin_turns24(uint32_t phase);
OBSCTL_PURE float obsctl_sin_table(float x);
OBSCTL_PURE float obsctl_cos_table(float x);

#ifdef __cplusplus
}
#endif

#endif
