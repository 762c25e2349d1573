/*
  step_bench.c - one loop step on the AVR, timed by Timer1 and its results printed, for
  bench/step_bench (the host side, which compares them against the host double
  reference). Built twice by `make -f Makefile.avr step-bench`:

    default        the shipped step, obsctl_loop_step (common/loop);
    STEP_DENSE=1   the baseline: a plain dense float Euler step with avr-libc's sin
                   (OBSCTL_SIN_LIBM) and its own float record: u = -K xhat, y = g(x, u), full matrix-vector
                   products with A, B, L and f, g from the spec, as a generic code
                   generator would write it. Same noise generator as the shipped step
                   (common/loop/obsctl_noise), so both see the same disturbance.

  Per scenario, 10 s at the spec's rate (from x0, xhat0, noise phase 0), every step timed
  (no interrupts), and every 10th step's x, xhat, u, y as the hex of their float bits:
    S <scenario> <step> <hex>...     (printing is outside the timed region)
    T <scenario> <min> <max> <mean>
*/
#include <string.h>

#include "bench_io.h"

#include "loop/obsctl_loop.h"

#define DECIMATION 10u


#if STEP_DENSE
static const float A[OBSCTL_N][OBSCTL_N] = OBSCTL_A_INIT;
static const float B[OBSCTL_N][OBSCTL_M] = OBSCTL_B_INIT;
static const float K[OBSCTL_M][OBSCTL_N] = OBSCTL_K_INIT;
static const float L[OBSCTL_N][OBSCTL_P] = OBSCTL_L_INIT;

/* The baseline's own float record (the shipped loop's may hold fixed-point integers). */
typedef struct {
  uint32_t step;
  float x[OBSCTL_N];
  float xhat[OBSCTL_N];
  float u[OBSCTL_M];
  float y[OBSCTL_P];
} dense_record_t;

/* Two records swapped each step, as the shipped loop does: the one returned stays
   readable (for printing) without a copy inside the timed region. */
typedef struct {
  dense_record_t rec[2];
  uint8_t cur;
  obsctl_noise_t noise;
} dense_t;

static void dense_reset(dense_t *d, uint8_t scenario)
{
  static const float x0[OBSCTL_N] = OBSCTL_X0_INIT;
  static const float xhat0[OBSCTL_N] = OBSCTL_XHAT0_INIT;
  d->cur = 0;
  memcpy(d->rec[0].x, x0, sizeof x0);
  memcpy(d->rec[0].xhat, xhat0, sizeof xhat0);
  d->rec[0].step = 0;
  obsctl_noise_start(&d->noise, scenario);
}

static const dense_record_t *dense_step(dense_t *d)
{
  dense_record_t *r = &d->rec[d->cur];
  dense_record_t *next = &d->rec[d->cur ^ 1u];
  float f[OBSCTL_N], fhat[OBSCTL_N], ghat[OBSCTL_P], e[OBSCTL_P];
  float nf = 1.0f;
  const float a = obsctl_noise_amplitude(&d->noise);
  uint8_t i, j;
  for (i = 0; i < OBSCTL_M; i++) {
    float acc = 0.0f;
    for (j = 0; j < OBSCTL_N; j++) {
      acc -= K[i][j] * r->xhat[j];
    }
    r->u[i] = acc;
  }
  obsctl_model_g(r->x, r->u, r->y);
  if (a != 0.0f) {
    const float ny = 1.0f + a * obsctl_noise_sine(&d->noise);
    for (i = 0; i < OBSCTL_P; i++) {
      r->y[i] *= ny;
    }
    if (obsctl_noise_on_f(&d->noise)) {
      nf = ny;
    }
  }
  obsctl_model_g(r->xhat, r->u, ghat);
  for (i = 0; i < OBSCTL_P; i++) {
    e[i] = r->y[i] - ghat[i];
  }
  obsctl_model_f(r->x, f);
  obsctl_model_f(r->xhat, fhat);
  for (i = 0; i < OBSCTL_N; i++) {
    float dx = nf * f[i], dxh = fhat[i];
    for (j = 0; j < OBSCTL_N; j++) {
      dx += A[i][j] * r->x[j];
      dxh += A[i][j] * r->xhat[j];
    }
    for (j = 0; j < OBSCTL_M; j++) {
      dx += B[i][j] * r->u[j];
      dxh += B[i][j] * r->u[j];
    }
    for (j = 0; j < OBSCTL_P; j++) {
      dxh += L[i][j] * e[j];
    }
    next->x[i] = r->x[i] + OBSCTL_DT * dx;
    next->xhat[i] = r->xhat[i] + OBSCTL_DT * dxh;
  }
  next->step = r->step + 1u;
  obsctl_noise_advance(&d->noise);
  d->cur ^= 1u;
  return r;
}
#endif

#if STEP_DENSE
typedef dense_record_t record_t;
static float value(const record_t *r, uint8_t kind, uint8_t i)
{
  switch (kind) {
    case OBSCTL_SIGNAL_X: return r->x[i];
    case OBSCTL_SIGNAL_XHAT: return r->xhat[i];
    case OBSCTL_SIGNAL_U: return r->u[i];
    default: return r->y[i];
  }
}
#else
typedef obsctl_loop_record_t record_t;
/* The shipped record may be fixed-point: its accessor gives the float the firmware sends. */
static float value(const record_t *r, uint8_t kind, uint8_t i)
{
  return obsctl_loop_value(r, kind, i);
}
#endif

static void print_record(uint8_t s, const record_t *r)
{
  const uint8_t kinds[4] = {OBSCTL_SIGNAL_X, OBSCTL_SIGNAL_XHAT, OBSCTL_SIGNAL_U, OBSCTL_SIGNAL_Y};
  const uint8_t n[4] = {OBSCTL_N, OBSCTL_N, OBSCTL_M, OBSCTL_P};
  uint8_t g, i;
  printf("S %u %lu", s, (unsigned long)r->step);
  for (g = 0; g < 4; g++) {
    for (i = 0; i < n[g]; i++) {
      const float v = value(r, kinds[g], i);
      uint32_t bits;
      memcpy(&bits, &v, sizeof bits);
      printf(" %08lx", (unsigned long)bits);
    }
  }
  printf("\n");
}

int main(void)
{
  const uint32_t steps = 10UL * OBSCTL_RATE_HZ;
  uint8_t s;
  bench_start();
#if STEP_DENSE
  static dense_t loop;
#else
  static obsctl_loop_t loop;
  obsctl_loop_init(&loop);
#endif
  for (s = 0; s < OBSCTL_SCENARIO_COUNT; s++) {
    uint16_t mn = 65535, mx = 0;
    uint32_t sum = 0, k;
#if STEP_DENSE
    dense_reset(&loop, s);
#else
    obsctl_loop_set_scenario(&loop, s);
    obsctl_loop_reset(&loop);
#endif
    for (k = 0; k < steps; k++) {
      uint16_t t;
      const record_t *r;
      TCNT1 = 0;
#if STEP_DENSE
      r = dense_step(&loop);
#else
      r = obsctl_loop_step(&loop);
#endif
      t = TCNT1;
      if (t < mn) mn = t;
      if (t > mx) mx = t;
      sum += t;
      if (k % DECIMATION == 0) {
        print_record(s, r);
      }
    }
    printf("T %u %u %u %lu\n", s, mn, mx, (unsigned long)(sum / steps));
  }
  printf("end\n");
  bench_end();
}
