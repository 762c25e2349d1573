/* obsctl_campaign_driver.c - a campaign run of the firmware's loop on the host

   obsctl campaign compiles this with common/loop/*.c, the design's obsctl_gains.h and the
   generated obsctl_campaign_plant.c (the plant's f with its parameters read at run time),
   with OBSCTL_HOST_PLANT defined: the loop's observer and controller are the firmware's
   step in the chosen arithmetic, and its plant step calls obsctl_host_plant (or
   obsctl_fx_host_plant) below, an Euler step in double of the model set by
   obsctl_campaign_set_plant. So one build serves every run of a campaign: start, plant
   and noise amplitude are arguments, not constants of the build. */
#include <math.h>
#include <stdint.h>

#include "obsctl_loop.h"

#define OBSCTL_CAMPAIGN_EXPORT __attribute__((visibility("default")))

/* Generated (obsctl_campaign_plant.c): f(x) of the plant with parameters p. */
void obsctl_campaign_f(const double *x, const double *p, double *out);
/* The reference driver's (compiled into the same library): a record's x, xhat, u, y. */
void obsctl_ref_values(const obsctl_loop_record_t *r, double *v);

typedef void (*obsctl_campaign_row_fn)(void *ctx, uint32_t step, const double *values);

static double plant_a[OBSCTL_N][OBSCTL_N];
static double plant_b[OBSCTL_N][OBSCTL_M];
static double plant_p[64];
static double plant_dt;

/* A and B row-major, the parameters in the order the plant file reads them (at most 64). */
OBSCTL_CAMPAIGN_EXPORT int32_t obsctl_campaign_set_plant(const double *a, const double *b, const double *p,
                                                         uint32_t parameters, double dt)
{
  unsigned i, j;
  if (parameters > sizeof plant_p / sizeof plant_p[0]) {
    return 1;
  }
  for (i = 0; i < OBSCTL_N; i++) {
    for (j = 0; j < OBSCTL_N; j++) {
      plant_a[i][j] = a[i * OBSCTL_N + j];
    }
    for (j = 0; j < OBSCTL_M; j++) {
      plant_b[i][j] = b[i * OBSCTL_M + j];
    }
  }
  for (i = 0; i < parameters; i++) {
    plant_p[i] = p[i];
  }
  plant_dt = dt;
  return 0;
}

/* out = x + dt (A x + B u + nf f(x)), in double. */
static void euler_plant(const double *x, const double *u, double nf, double *out)
{
  double f[OBSCTL_N];
  unsigned i, j;
  obsctl_campaign_f(x, plant_p, f);
  for (i = 0; i < OBSCTL_N; i++) {
    double acc = nf * f[i];
    for (j = 0; j < OBSCTL_N; j++) {
      acc += plant_a[i][j] * x[j];
    }
    for (j = 0; j < OBSCTL_M; j++) {
      acc += plant_b[i][j] * u[j];
    }
    out[i] = x[i] + plant_dt * acc;
  }
}

#if OBSCTL_LOOP_FIXED

int16_t obsctl_fx_host_noise_q15;

/* value * 2^frac rounded into int32, saturating (and counted) as the step's own updates. */
static obsctl_fx_t to_raw(double v, uint8_t frac)
{
  const double r = nearbyint(ldexp(v, frac));
  if (!(r < 2147483647.0)) {
    obsctl_fx_saturations++;
    return (obsctl_fx_t)2147483647L;
  }
  if (!(r > -2147483648.0)) {
    obsctl_fx_saturations++;
    return (obsctl_fx_t)(-2147483647L - 1L);
  }
  return (obsctl_fx_t)r;
}

void obsctl_fx_host_plant(const obsctl_fx_t x[OBSCTL_N], const obsctl_fx_t u[OBSCTL_M], int16_t fnoise,
                          obsctl_fx_t out[OBSCTL_N])
{
  double xd[OBSCTL_N], ud[OBSCTL_M], next[OBSCTL_N];
  unsigned i;
  for (i = 0; i < OBSCTL_N; i++) {
    xd[i] = ldexp((double)x[i], -(int)obsctl_loop_frac(OBSCTL_SIGNAL_X, (uint8_t)i));
  }
  for (i = 0; i < OBSCTL_M; i++) {
    ud[i] = ldexp((double)u[i], -(int)obsctl_loop_frac(OBSCTL_SIGNAL_U, (uint8_t)i));
  }
  euler_plant(xd, ud, 1.0 + (double)fnoise / 65536.0, next);
  for (i = 0; i < OBSCTL_N; i++) {
    out[i] = to_raw(next[i], obsctl_loop_frac(OBSCTL_SIGNAL_X, (uint8_t)i));
  }
}

#endif

/* The float step's plant; in a fixed build only the float halves of the reference driver
   (hardware in the loop, never called by a campaign) link to it. */
void obsctl_host_plant(const obsctl_real x[OBSCTL_N], const obsctl_real u[OBSCTL_M], obsctl_real nf,
                       obsctl_real out[OBSCTL_N])
{
  double xd[OBSCTL_N], ud[OBSCTL_M], next[OBSCTL_N];
  unsigned i;
  for (i = 0; i < OBSCTL_N; i++) {
    xd[i] = (double)x[i];
  }
  for (i = 0; i < OBSCTL_M; i++) {
    ud[i] = (double)u[i];
  }
  euler_plant(xd, ud, (double)nf, next);
  for (i = 0; i < OBSCTL_N; i++) {
    out[i] = (obsctl_real)next[i];
  }
}

/* Saturations of the fixed step in the last run (0 for the others). */
OBSCTL_CAMPAIGN_EXPORT uint32_t obsctl_campaign_saturations(void)
{
#if OBSCTL_LOOP_FIXED
  return obsctl_fx_saturations;
#else
  return 0;
#endif
}

/* Steps 0 .. steps-1 of scenario s at noise amplitude a from x0, xhat0 (as the firmware
   after SET_SCENARIO s, RESET, START, with the start and amplitude of the run), every step
   reported with x, xhat, u, y. Returns 1 for a scenario the header does not have. */
OBSCTL_CAMPAIGN_EXPORT int32_t obsctl_campaign_run(uint8_t scenario, double amplitude, const double *x0,
                                                   const double *xhat0, uint32_t steps,
                                                   obsctl_campaign_row_fn row, void *ctx)
{
  obsctl_loop_t loop;
  double v[2 * OBSCTL_N + OBSCTL_M + OBSCTL_P];
  obsctl_loop_record_t *start;
  uint32_t k;
  unsigned i;
  obsctl_loop_init(&loop);
  if (obsctl_loop_set_scenario(&loop, scenario) != 0) {
    return 1;
  }
  obsctl_loop_reset(&loop);
  start = obsctl_loop_now(&loop);
#if OBSCTL_LOOP_FIXED
  obsctl_fx_host_noise_q15 = (int16_t)lrint(ldexp(amplitude, 15));
  for (i = 0; i < OBSCTL_N; i++) {
    start->x[i] = to_raw(x0[i], obsctl_loop_frac(OBSCTL_SIGNAL_X, (uint8_t)i));
    start->xhat[i] = to_raw(xhat0[i], obsctl_loop_frac(OBSCTL_SIGNAL_XHAT, (uint8_t)i));
  }
  obsctl_fx_saturations = 0;
#else
  loop.noise.p.amplitude = (obsctl_real)amplitude;
  for (i = 0; i < OBSCTL_N; i++) {
    start->x[i] = (obsctl_real)x0[i];
    start->xhat[i] = (obsctl_real)xhat0[i];
  }
#endif
  for (k = 0; k < steps; k++) {
    const obsctl_loop_record_t *r = obsctl_loop_step(&loop);
    obsctl_ref_values(r, v);
    row(ctx, r->step, v);
  }
  return 0;
}
