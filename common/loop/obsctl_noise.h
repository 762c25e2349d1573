/*
  obsctl_noise.h - the paper's noise scenarios as the loop applies them

  Scenario s multiplies y (and f, for the ones marked so) by 1 + a sin(2 pi phase_k),
  with a, the phase increments and the sweep length from OBSCTL_NOISE_SCENARIOS in the
  generated header (its comment lists the frequencies actually applied after aliasing).
  The phase is a u32 fraction of a turn: the host reference and the chip advance it by
  the same integer arithmetic, so they agree on the phase exactly, for any run length.
*/
#ifndef OBSCTL_NOISE_H
#define OBSCTL_NOISE_H

#include <stdint.h>

#include "obsctl_vocabulary.h"
#include "obsctl_gains.h"
#include "obsctl_loop_names.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  obsctl_real amplitude;
  uint8_t on_f;
  uint32_t inc0;
  uint32_t dinc;      /* added to inc each step, */
  uint32_t dinc_frac; /* plus this many 2^-32 of a unit */
  uint32_t steps; /* 0: the increment never restarts */
} obsctl_noise_params_t;

typedef struct {
  obsctl_noise_params_t p; /* a copy, so a step reads no table */
  uint32_t phase;  /* of the current step, in 2^-32 turns */
  uint32_t inc;    /* phase increment to the next step */
  uint32_t inc_frac; /* and its fraction, in 2^-32 of a unit */
  uint32_t left;   /* steps until the sweep restarts (unused when p.steps is 0) */
  uint8_t scenario;
} obsctl_noise_t;

/* Restarts scenario s at phase 0; s must be < OBSCTL_SCENARIO_COUNT. */
void obsctl_noise_start(obsctl_noise_t *nz, uint8_t s);

obsctl_real obsctl_noise_amplitude(const obsctl_noise_t *nz);
uint8_t obsctl_noise_on_f(const obsctl_noise_t *nz);

/* sin(2 pi phase) of the current step. */
obsctl_real obsctl_noise_sine(const obsctl_noise_t *nz);

/* On to the next step. */
void obsctl_noise_advance(obsctl_noise_t *nz);

#ifdef __cplusplus
}
#endif

#endif
