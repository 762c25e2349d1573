/*
  obsctl_loop.h - one step of the experiment: emulated plant, observer, control law

  The same code runs on the chip (float) and in the host reference (float and double,
  OBSCTL_REAL_DOUBLE), compiled against the generated obsctl_gains.h. Step k:

    u_k    = -K xhat_k
    y_k    = g(x_k, u_k) * (1 + a s_k)                 measured output, noisy
    e_k    = y_k - g(xhat_k, u_k)
    x_k+1  = plant step of xdot = A x + B u_k + nf_k f(x),  nf_k = 1 + a s_k if the
             scenario puts noise on f, else 1
    xhat_k+1 = observer step of A xhat + B u_k + f(xhat) + L e   (e at the held y_k)

  with s_k = sin(2 pi phase_k) of the noise scenario (obsctl_noise.h) and the spec's
  integrator: Euler through the header's unrolled products (dt folded in), or RK4 with
  u_k, y_k and nf_k held over the step. In the clean scenario (a = 0) y_k = g(x_k, u_k)
  exactly: the noise factor is not applied at all.
*/
#ifndef OBSCTL_LOOP_H
#define OBSCTL_LOOP_H

#include <stdint.h>

#include "obsctl_vocabulary.h"
#include "obsctl_gains.h"
#include "obsctl_loop_names.h"
#include "obsctl_noise.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A signal as the step keeps it: obsctl_real, or in the fixed-point step (OBSCTL_ARITHMETIC
   FIXED, FIXED_POINT.md) an int32 whose format is the header's OBSCTL_FX_*_FRAC. Code that
   reads a record without knowing which reads it through obsctl_loop_value(). */
#if OBSCTL_LOOP_FIXED
/* The firmware (built with a board header) read records as floats before the fixed step
   existed; a firmware that reads them through obsctl_loop_value() says so with
   OBSCTL_FW_RECORDS_VIA_VALUE, and any other would send and map raw integers. */
#if defined(OBSCTL_BOARD_HEADER) && !defined(OBSCTL_FW_RECORDS_VIA_VALUE)
#error "the header selects the fixed-point step but this firmware reads loop records as floats: read them through obsctl_loop_value() and define OBSCTL_FW_RECORDS_VIA_VALUE (common/loop/FIXED_POINT.md), or set [firmware] arithmetic = \"float\""
#endif
typedef obsctl_fx_t obsctl_loop_value_t;
#else
typedef obsctl_real obsctl_loop_value_t;
#endif

/* What step k saw and did: state at the start of the step and the u, y it used. */
typedef struct {
  uint32_t step;
  obsctl_loop_value_t x[OBSCTL_N];
  obsctl_loop_value_t xhat[OBSCTL_N];
  obsctl_loop_value_t u[OBSCTL_M];
  obsctl_loop_value_t y[OBSCTL_P];
#if OBSCTL_LOOP_FIXED
  /* The step's noise factor (a s_k in Q16, 0 without noise): an output the observer does
     not read is computed from x, u and this when it is read (obsctl_loop_field), so
     y[j] of such an output is not set (OBSCTL_FX_Y_IN_LOOP). */
  int16_t noise;
#endif
} obsctl_loop_record_t;

typedef struct {
  /* Three records, by index: a step reads rec[cur] (and stores its u and y there) and
     writes the next state into rec[next], then the two swap, so the record a step
     returned stays readable until the following step. The third, spare, lets a reader
     keep one for longer (obsctl_loop_hold): the firmware packs a SAMPLE from it over
     several ticks while the loop runs on, with no copy. */
  obsctl_loop_record_t rec[3];
  /* Byte offsets into rec, not indices: an index costs the step a multiply per record
     pointer (measured 60 cycles more than a select in the fixed step; an add is ~4). */
  uint16_t cur;
  uint16_t next;
  uint16_t spare; /* OBSCTL_LOOP_HELD while a record is held */
  uint16_t held;
  obsctl_noise_t noise;
} obsctl_loop_t;

#define OBSCTL_LOOP_HELD 0xFFFFu
#define OBSCTL_LOOP_REC_AT(loop, offset) ((obsctl_loop_record_t *)((uint8_t *)(loop)->rec + (offset)))

/* The record the next step starts from, and the one it writes the state after into. */
static inline obsctl_loop_record_t *obsctl_loop_now(obsctl_loop_t *loop)
{
  return OBSCTL_LOOP_REC_AT(loop, loop->cur);
}
static inline obsctl_loop_record_t *obsctl_loop_after(obsctl_loop_t *loop)
{
  return OBSCTL_LOOP_REC_AT(loop, loop->next);
}
/* The step's end: the state written becomes the one the next step starts from. */
static inline void obsctl_loop_advance(obsctl_loop_t *loop)
{
  const uint16_t c = loop->cur;
  loop->cur = loop->next;
  loop->next = c;
}

/* Keeps the record the last step returned (call it before the next step) from being
   written until obsctl_loop_release(); NULL when one is held already. */
static inline obsctl_loop_record_t *obsctl_loop_hold(obsctl_loop_t *loop)
{
  if (loop->spare == OBSCTL_LOOP_HELD) {
    return 0;
  }
  loop->held = loop->next;
  loop->next = loop->spare;
  loop->spare = OBSCTL_LOOP_HELD;
  return OBSCTL_LOOP_REC_AT(loop, loop->held);
}
/* From a context the step may interrupt (the firmware's main loop, with the step in the
   tick interrupt), with that interrupt off around it: spare is two bytes. */
static inline void obsctl_loop_release(obsctl_loop_t *loop)
{
  loop->spare = loop->held;
}

/* Scenario OBSCTL_SCENARIO, then reset. */
void obsctl_loop_init(obsctl_loop_t *loop);

/* Back to x0, xhat0, step 0, noise phase 0; the scenario stays, and so does a held record. */
void obsctl_loop_reset(obsctl_loop_t *loop);

/* 0 and restarts the noise at phase 0 (the state carries on), or 1 when s is not a
   scenario (nothing changes). */
uint8_t obsctl_loop_set_scenario(obsctl_loop_t *loop, uint8_t s);

/* Runs step k; returns its record (valid until the next call). */
const obsctl_loop_record_t *obsctl_loop_step(obsctl_loop_t *loop);

/* State the next step starts from (its u and y are not computed yet). */
const obsctl_loop_record_t *obsctl_loop_state(const obsctl_loop_t *loop);

/* Signal index of kind OBSCTL_SIGNAL_X, _XHAT, _U or _Y of a record, as a real: the field
   itself, or in the fixed-point step raw * 2^-frac (exact in double, one rounding to
   float). */
obsctl_real obsctl_loop_value(const obsctl_loop_record_t *r, uint8_t kind, uint8_t index);

/* The same signal as the step keeps it (raw, in the fixed-point step). */
obsctl_loop_value_t obsctl_loop_field(const obsctl_loop_record_t *r, uint8_t kind, uint8_t index);

#if OBSCTL_LOOP_FIXED
/* Fractional bits of that signal's format: value = raw 2^-frac. */
uint8_t obsctl_loop_frac(uint8_t kind, uint8_t index);
#endif

#ifdef __cplusplus
}
#endif

#endif
