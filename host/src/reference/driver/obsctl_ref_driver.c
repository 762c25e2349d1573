/* obsctl_ref_driver.c - the host reference's entry points into the loop of common/

   `obsctl simulate` writes obsctl_gains.h for the spec and gains given, compiles this
   file with common/loop/*.c into a private shared library (float, or double with
   OBSCTL_REAL_DOUBLE), loads it and calls obsctl_ref_run. The loop is the firmware's,
   unchanged: this file only drives it as the firmware does (init, scenario, reset, then
   one step per tick) and hands the sampled records to the host as doubles (exact for a
   float build, and for the fixed formats). Built with -fvisibility=hidden, so only these names are exported
   and the loop's own symbols cannot clash with a loop linked into obsctl itself. */
#include <math.h>
#include <stdint.h>

#include "obsctl_loop.h"
#include "obsctl_loop_halves.h"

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

/* A record's x, xhat, u, y as doubles into v (2n + m + p values). Hidden, but not static:
   a driver compiled into the same library (obsctl campaign's) reports rows with it too. */
void obsctl_ref_values(const obsctl_loop_record_t *r, double *v);
void obsctl_ref_values(const obsctl_loop_record_t *r, double *v)
{
  unsigned i;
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
    obsctl_ref_values(r, v);
    row(ctx, r->step, v);
  }
  return 0;
}

/* ---- the loop cut in halves, for hardware in the loop (reference/hil_halves.hpp) ----
   One loop's state lives in caller memory of obsctl_ref_hil_state_bytes() bytes
   (aligned for a double). The plant half uses its x, the controller half its xhat:
   a host runs the plant in one library (double) and the controller in another
   (float, the chip's arithmetic), or on the chip itself. */

OBSCTL_REF_EXPORT uint32_t obsctl_ref_hil_state_bytes(void)
{
  return (uint32_t)sizeof(obsctl_loop_t);
}

/* x0, xhat0, step 0, scenario s at phase 0; 1 for a scenario the header does not have. */
OBSCTL_REF_EXPORT int32_t obsctl_ref_hil_start(void *state, uint8_t scenario)
{
  obsctl_loop_t *loop = (obsctl_loop_t *)state;
  obsctl_loop_init(loop);
  if (obsctl_loop_set_scenario(loop, scenario) != 0) {
    return 1;
  }
  obsctl_loop_reset(loop);
  return 0;
}

/* Sensor: y = g(x_k, u) with step k's noise, and x_k. */
OBSCTL_REF_EXPORT void obsctl_ref_hil_measure(const void *state, const double *u, double *x, double *y)
{
  const obsctl_loop_t *loop = (const obsctl_loop_t *)state;
  const obsctl_loop_record_t *r = obsctl_loop_state(loop);
  obsctl_real ur[OBSCTL_M];
  obsctl_real yr[OBSCTL_P];
  unsigned i;
  for (i = 0; i < OBSCTL_M; i++) {
    ur[i] = (obsctl_real)u[i];
  }
  (void)obsctl_loop_measure(&loop->noise, r->x, ur, yr);
  for (i = 0; i < OBSCTL_N; i++) {
    x[i] = (double)r->x[i];
  }
  for (i = 0; i < OBSCTL_P; i++) {
    y[i] = (double)yr[i];
  }
}

/* Plant: x_k+1 from x_k with u_k held over the step and step k's noise on f. */
OBSCTL_REF_EXPORT void obsctl_ref_hil_plant_step(void *state, const double *u)
{
  obsctl_loop_t *loop = (obsctl_loop_t *)state;
  obsctl_loop_record_t *r = obsctl_loop_now(loop);
  obsctl_loop_record_t *next = obsctl_loop_after(loop);
  obsctl_real y[OBSCTL_P];
  obsctl_real bu[OBSCTL_N];
  obsctl_real nf;
  unsigned i;
  for (i = 0; i < OBSCTL_M; i++) {
    r->u[i] = (obsctl_real)u[i];
  }
  nf = obsctl_loop_measure(&loop->noise, r->x, r->u, y);
  obsctl_hot_dt_bu(r->u, bu);
  obsctl_integrate_plant(r->x, r->u, bu, nf, next->x);
  next->step = r->step + 1u;
  obsctl_noise_advance(&loop->noise);
  obsctl_loop_advance(loop);
}

/* Controller: u_k = -K xhat_k, and xhat_k. */
OBSCTL_REF_EXPORT void obsctl_ref_hil_control(void *state, double *u, double *xhat)
{
  obsctl_loop_t *loop = (obsctl_loop_t *)state;
  obsctl_loop_record_t *r = obsctl_loop_now(loop);
  unsigned i;
  obsctl_hot_control(r->xhat, r->u);
  for (i = 0; i < OBSCTL_M; i++) {
    u[i] = (double)r->u[i];
  }
  for (i = 0; i < OBSCTL_N; i++) {
    xhat[i] = (double)r->xhat[i];
  }
}

/* Observer: xhat_k+1 from xhat_k, the u_k of the last obsctl_ref_hil_control and y_k. */
OBSCTL_REF_EXPORT void obsctl_ref_hil_observe(void *state, const double *y)
{
  obsctl_loop_t *loop = (obsctl_loop_t *)state;
  obsctl_loop_record_t *r = obsctl_loop_now(loop);
  obsctl_loop_record_t *next = obsctl_loop_after(loop);
  obsctl_real bu[OBSCTL_N];
  unsigned i;
  for (i = 0; i < OBSCTL_P; i++) {
    r->y[i] = (obsctl_real)y[i];
  }
  obsctl_hot_dt_bu(r->u, bu);
  obsctl_loop_observe(r->xhat, r->u, bu, r->y, next->xhat);
  next->step = r->step + 1u;
  obsctl_loop_advance(loop);
}
