/* The one float/double switch of the loop code (common/, firmware, host reference).
 * The firmware builds with float; the host reference builds both, with
 * OBSCTL_REAL_DOUBLE defined for the double-precision reference. Generated headers
 * spell every maths function through these macros, so a faster sin (a table, say)
 * is a change here and not in generated code.
 *
 * Float builds take sin and cos from the table of loop/obsctl_sin_table.h: the AVR
 * cannot afford libm's sin at 1 kHz, and with the table the host float build is
 * bit-identical to the chip (libm sinf differs by a few ulp per call between the two,
 * which a loop that is not contractive amplifies). Define OBSCTL_SIN_LIBM for libm in
 * a float build. Double builds always use libm: they are the reference. */
#ifndef OBSCTL_REAL_H
#define OBSCTL_REAL_H

#include <math.h>

#if defined(OBSCTL_REAL_DOUBLE)
typedef double obsctl_real;
#define OBSCTL_SIN(v) sin(v)
#define OBSCTL_COS(v) cos(v)
#define OBSCTL_TAN(v) tan(v)
#define OBSCTL_TANH(v) tanh(v)
#define OBSCTL_EXP(v) exp(v)
#define OBSCTL_SQRT(v) sqrt(v)
#define OBSCTL_FABS(v) fabs(v)
#define OBSCTL_POW(a, b) pow((a), (b))
#else
typedef float obsctl_real;
#if defined(OBSCTL_SIN_LIBM)
#define OBSCTL_SIN(v) sinf(v)
#define OBSCTL_COS(v) cosf(v)
#else
#include "loop/obsctl_sin_table.h"
#define OBSCTL_SIN(v) obsctl_sin_table(v)
#define OBSCTL_COS(v) obsctl_cos_table(v)
#endif
#define OBSCTL_TAN(v) tanf(v)
#define OBSCTL_TANH(v) tanhf(v)
#define OBSCTL_EXP(v) expf(v)
#define OBSCTL_SQRT(v) sqrtf(v)
#define OBSCTL_FABS(v) fabsf(v)
#define OBSCTL_POW(a, b) powf((a), (b))
#endif

#endif /* OBSCTL_REAL_H */
