/*
  obsctl_integrate.h - the spec's integrator for the plant and the observer
  (private to obsctl_loop.c)

  Euler goes through the generated unrolled products, the only form that fits the
  AVR at 1 kHz. RK4 is dense and generic: four derivative evaluations with u, y and
  the noise factor held over the step (zero-order hold, as the chip samples); it is
  there so a spec asking for it gets it, at about four times the cost.
*/
#ifndef OBSCTL_INTEGRATE_H
#define OBSCTL_INTEGRATE_H

#include "obsctl_vocabulary.h"
#include "obsctl_gains.h"

#if OBSCTL_INTEGRATOR == OBSCTL_INTEGRATOR_EULER

#if defined(OBSCTL_HOST_PLANT)
/* Host campaigns only (host/src/campaign): the plant's model is set at run time, so one
   build serves every drawn plant; the chip always runs the header's products. */
void obsctl_host_plant(const obsctl_real x[OBSCTL_N], const obsctl_real u[OBSCTL_M], obsctl_real nf,
                       obsctl_real out[OBSCTL_N]);
#endif

static inline void obsctl_integrate_plant(const obsctl_real x[OBSCTL_N], const obsctl_real u[OBSCTL_M],
                                          const obsctl_real bu[OBSCTL_N], obsctl_real nf, obsctl_real out[OBSCTL_N])
{
#if defined(OBSCTL_HOST_PLANT)
  (void)bu;
  obsctl_host_plant(x, u, nf, out);
#else
  (void)u;
  obsctl_hot_euler_plant(x, bu, nf, out);
#endif
}

static inline void obsctl_integrate_observer(const obsctl_real xhat[OBSCTL_N], const obsctl_real u[OBSCTL_M],
                                             const obsctl_real bu[OBSCTL_N], const obsctl_real y[OBSCTL_P],
                                             const obsctl_real e[OBSCTL_P], obsctl_real out[OBSCTL_N])
{
  (void)u;
  (void)y;
  obsctl_hot_euler_observer(xhat, bu, e, out);
}

#elif OBSCTL_INTEGRATOR == OBSCTL_INTEGRATOR_RK4

static const obsctl_real obsctl_rk4_A[OBSCTL_N][OBSCTL_N] = OBSCTL_A_INIT;
static const obsctl_real obsctl_rk4_B[OBSCTL_N][OBSCTL_M] = OBSCTL_B_INIT;
static const obsctl_real obsctl_rk4_L[OBSCTL_N][OBSCTL_P] = OBSCTL_L_INIT;

/* d = A v + B u + s f(v) (+ L (y - g(v, u)) when y is given). */
static void obsctl_rk4_deriv(const obsctl_real v[OBSCTL_N], const obsctl_real u[OBSCTL_M], obsctl_real s,
                             const obsctl_real *y, obsctl_real d[OBSCTL_N])
{
  obsctl_real f[OBSCTL_N];
  obsctl_real g[OBSCTL_P];
  uint8_t i, j;
  obsctl_model_f(v, f);
  if (y != 0) {
    obsctl_model_g(v, u, g);
    for (j = 0; j < OBSCTL_P; j++) {
      g[j] = y[j] - g[j];
    }
  }
  for (i = 0; i < OBSCTL_N; i++) {
    obsctl_real acc = s * f[i];
    for (j = 0; j < OBSCTL_N; j++) {
      acc += obsctl_rk4_A[i][j] * v[j];
    }
    for (j = 0; j < OBSCTL_M; j++) {
      acc += obsctl_rk4_B[i][j] * u[j];
    }
    if (y != 0) {
      for (j = 0; j < OBSCTL_P; j++) {
        acc += obsctl_rk4_L[i][j] * g[j];
      }
    }
    d[i] = acc;
  }
}

static void obsctl_rk4(const obsctl_real v[OBSCTL_N], const obsctl_real u[OBSCTL_M], obsctl_real s,
                       const obsctl_real *y, obsctl_real out[OBSCTL_N])
{
  const obsctl_real h = OBSCTL_DT;
  obsctl_real k[OBSCTL_N], w[OBSCTL_N], acc[OBSCTL_N];
  uint8_t i;
  obsctl_rk4_deriv(v, u, s, y, k);
  for (i = 0; i < OBSCTL_N; i++) {
    acc[i] = k[i];
    w[i] = v[i] + 0.5f * h * k[i];
  }
  obsctl_rk4_deriv(w, u, s, y, k);
  for (i = 0; i < OBSCTL_N; i++) {
    acc[i] += 2.0f * k[i];
    w[i] = v[i] + 0.5f * h * k[i];
  }
  obsctl_rk4_deriv(w, u, s, y, k);
  for (i = 0; i < OBSCTL_N; i++) {
    acc[i] += 2.0f * k[i];
    w[i] = v[i] + h * k[i];
  }
  obsctl_rk4_deriv(w, u, s, y, k);
  for (i = 0; i < OBSCTL_N; i++) {
    out[i] = v[i] + (h / 6.0f) * (acc[i] + k[i]);
  }
}

static inline void obsctl_integrate_plant(const obsctl_real x[OBSCTL_N], const obsctl_real u[OBSCTL_M],
                                          const obsctl_real bu[OBSCTL_N], obsctl_real nf, obsctl_real out[OBSCTL_N])
{
  (void)bu;
  obsctl_rk4(x, u, nf, 0, out);
}

static inline void obsctl_integrate_observer(const obsctl_real xhat[OBSCTL_N], const obsctl_real u[OBSCTL_M],
                                             const obsctl_real bu[OBSCTL_N], const obsctl_real y[OBSCTL_P],
                                             const obsctl_real e[OBSCTL_P], obsctl_real out[OBSCTL_N])
{
  (void)bu;
  (void)e;
  obsctl_rk4(xhat, u, 1.0f, y, out);
}

#else
#error "obsctl_gains.h names an integrator this loop does not know"
#endif

#endif
