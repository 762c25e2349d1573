/* obsctl_ref_driver.c - the host reference's entry points into the loop of common/

   `obsctl simulate` writes obsctl_gains.h for the spec and gains given, compiles this
   file with common/loop/*.c into a private shared library (float, or double with
   OBSCTL_REAL_DOUBLE), loads it and calls obsctl_ref_run. The loop is the firmware's,
   unchanged: this file only drives it as the firmware does (init, scenario, reset, then
   one step per tick) and hands the sampled records to the host as doubles (exact for a
   float build, and for the fixed formats). Built with -fvisibility=hidden, so only the obsctl_ref_* names are exported
   and the loop's own symbols cannot clash with a loop linked into obsctl itself. */
#include <math.h>
#include <stdint.h>

#include "obsctl_loop.h"

#define OBSCTL_REF_EXPORT __attribute__((visibility("default")))

/* Called once per sampled step with x, xhat, u, y in that order (2n + m + p values). */
typedef void (*obsctl_ref_row_fn)(void *ctx, uint32_t step, const double *values);

/* Dimensions and number type the library was built with: 4 or 8 bytes per real, and
   whether the step is the fixed-point one. */
OBSCTL_REF_EXPORT void obsctl_ref_info(int32_t *n, int32_t *m, int32_t *p, int32_t *real_bytes, int32_t *fixed)
{
  *n = OBSCTL_N;
  *m = OBSCTL_M;
  *p = OBSCTL_P;
  *real_bytes = (int32_t)sizeof(obsctl_real);
  *fixed = OBSCTL_LOOP_FIXED;
}

/* Saturations of the fixed-point step since the last run started (0 for the others). */
OBSCTL_REF_EXPORT uint32_t obsctl_ref_saturations(void)
{
#if OBSCTL_LOOP_FIXED
  return obsctl_fx_saturations;
#else
  return 0;
#endif
}

/* A record's value as a double: exact for float and for the fixed formats. */
static double value(const obsctl_loop_record_t *r, uint8_t kind, uint8_t i)
{
#if OBSCTL_LOOP_FIXED
  return ldexp((double)obsctl_loop_field(r, kind, i), -(int)obsctl_loop_frac(kind, i));
#else
  return (double)obsctl_loop_field(r, kind, i);
#endif
}

/* Runs steps 0 .. steps-1 of scenario s from x0, xhat0 (as the firmware after
   SET_SCENARIO s, RESET, START) and reports every step k with k % decimation == 0.
   Returns 1 for a scenario the header does not have or decimation 0, else 0. */
OBSCTL_REF_EXPORT int32_t obsctl_ref_run(uint8_t scenario, uint32_t steps, uint32_t decimation,
                                         obsctl_ref_row_fn row, void *ctx)
{
  obsctl_loop_t loop;
  double v[2 * OBSCTL_N + OBSCTL_M + OBSCTL_P];
  uint32_t k;
  unsigned i;
  if (decimation == 0) {
    return 1;
  }
  obsctl_loop_init(&loop);
  if (obsctl_loop_set_scenario(&loop, scenario) != 0) {
    return 1;
  }
  obsctl_loop_reset(&loop);
  for (k = 0; k < steps; k++) {
    const obsctl_loop_record_t *r = obsctl_loop_step(&loop);
    if (r->step % decimation != 0) {
      continue;
    }
    for (i = 0; i < OBSCTL_N; i++) {
      v[i] = value(r, OBSCTL_SIGNAL_X, (uint8_t)i);
      v[OBSCTL_N + i] = value(r, OBSCTL_SIGNAL_XHAT, (uint8_t)i);
    }
    for (i = 0; i < OBSCTL_M; i++) {
      v[2 * OBSCTL_N + i] = value(r, OBSCTL_SIGNAL_U, (uint8_t)i);
    }
    for (i = 0; i < OBSCTL_P; i++) {
      v[2 * OBSCTL_N + OBSCTL_M + i] = value(r, OBSCTL_SIGNAL_Y, (uint8_t)i);
    }
    row(ctx, r->step, v);
  }
  return 0;
}
