/*
  obsctl_loop_halves.h - the step of obsctl_loop.c cut where hardware in the loop cuts
  it (private to common/loop users that run one half: obsctl_loop.c, the HIL firmware,
  the host reference driver)

  The sensor half (y = g(x, u) with the scenario's noise, returning the noise factor on
  f) and the observer half (xhat_k+1 from xhat_k, u_k, y_k) are static inline so that
  obsctl_loop_step, which runs them in sequence, compiles to the same code as before the
  cut: its results are bit for bit the same (tests/firmware/firmware_reference_test).
  The plant half is obsctl_integrate_plant, the control law obsctl_hot_control.
*/
#ifndef OBSCTL_LOOP_HALVES_H
#define OBSCTL_LOOP_HALVES_H

#include "obsctl_vocabulary.h"
#include "obsctl_gains.h"
#include "obsctl_integrate.h"
#include "obsctl_noise.h"

/* y = g(x, u) * (1 + a s) for the noise's current step; returns the factor the plant
   applies to f (1 unless the scenario puts noise on f). */
static inline obsctl_real obsctl_loop_measure(const obsctl_noise_t *nz, const obsctl_real x[OBSCTL_N],
                                              const obsctl_real u[OBSCTL_M], obsctl_real y[OBSCTL_P])
{
  obsctl_real nf = 1.0f;
  const obsctl_real a = obsctl_noise_amplitude(nz);
  uint8_t i;
  obsctl_model_g(x, u, y);
  /* Skipped, not multiplied by 1, when clean: the step is tight on the AVR. */
  if (a != 0.0f) {
    const obsctl_real ny = 1.0f + a * obsctl_noise_sine(nz);
    for (i = 0; i < OBSCTL_P; i++) {
      y[i] *= ny;
    }
    if (obsctl_noise_on_f(nz)) {
      nf = ny;
    }
  }
  return nf;
}

/* xhat_k+1 from xhat_k, u_k, bu = dt B u_k (obsctl_hot_dt_bu) and y_k. */
static inline void obsctl_loop_observe(const obsctl_real xhat[OBSCTL_N], const obsctl_real u[OBSCTL_M],
                                       const obsctl_real bu[OBSCTL_N], const obsctl_real y[OBSCTL_P],
                                       obsctl_real out[OBSCTL_N])
{
  obsctl_real ghat[OBSCTL_P];
  obsctl_real e[OBSCTL_P];
  uint8_t i;
  obsctl_model_g(xhat, u, ghat);
  for (i = 0; i < OBSCTL_P; i++) {
    e[i] = y[i] - ghat[i];
  }
  /* An innovation the observer does not use (its L column is below float
     resolution) is never read, so g(xhat) of that output is dead code: the table
     sin is declared pure for that. */
  obsctl_integrate_observer(xhat, u, bu, y, e, out);
}

#endif
