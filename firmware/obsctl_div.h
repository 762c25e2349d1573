/*
  obsctl_div.h - a 32-bit unsigned division in slices

  avr-gcc's 32-bit division (__udivmodsi4) takes ~600 cycles in one piece. This is the
  same restoring division, a few quotient bits per call (the highest sustainable rate, a
  SET_DECIMATION's step % decimation): the main loop, which the step preempts, runs it 8
  bits a call between its other work; the HIL firmware, whose main loop also steps,
  spreads it over its ticks.
*/
#ifndef OBSCTL_DIV_H
#define OBSCTL_DIV_H

#include <stdint.h>

typedef struct {
  uint32_t num;  /* shifts left into rem; takes the quotient bits from the right */
  uint32_t den;
  uint32_t rem;
  uint8_t bits_left;
} obsctl_div_t;

/* den != 0. */
void obsctl_div_start(obsctl_div_t *d, uint32_t num, uint32_t den);
/* Up to `bits` more quotient bits; 1 when done: d->num is the quotient, d->rem the
   remainder. */
uint8_t obsctl_div_run(obsctl_div_t *d, uint8_t bits);

#endif
