/*
  obsctl_app.h - the firmware's state, shared by the tick interrupt that runs the step
  (main.c), the main loop, the command handler (obsctl_cmd.c) and the frame builders
  (obsctl_link.c).

  The interrupt writes the loop, the cycle figures, overruns and the sample handoff; the
  main loop reads them within one tick count (obsctl_app_tick8) and never writes them,
  except through the handoff flags below and the two-byte writes named at their field,
  which it does with interrupts off.
*/
#ifndef OBSCTL_APP_H
#define OBSCTL_APP_H

#include <stdint.h>

#include "loop/obsctl_loop.h"
#include "obsctl_fw_config.h"
#include "protocol/obsctl_cobs.h"

/* What the main loop asks the interrupt to do at the next tick instead of a step. */
#define OBSCTL_APP_REQ_NONE 0u
#define OBSCTL_APP_REQ_RESET 1u
#define OBSCTL_APP_REQ_SCENARIO 2u

typedef struct {
  obsctl_loop_t loop;
  volatile uint8_t running;
  /* Set by the main loop (request_scenario first), cleared by the interrupt once done. */
  volatile uint8_t request;
  uint8_t request_scenario;
  /* The record of the last step, NULL before the first after a reset (the PWM's). */
  const obsctl_loop_record_t *volatile last;
  /* A step to sample, held in the loop's spare record: the interrupt sets the figures and
     then sample_ready; the main loop hands it to the link and clears sample_ready; the
     link releases the record (obsctl_loop_release, interrupts off) once it is packed. */
  obsctl_loop_record_t *sample;
  obsctl_fw_cycles_t sample_cycles;
  uint16_t sample_overruns;
  uint16_t sample_drops;
  volatile uint8_t sample_ready;
  /* Samples the interrupt dropped (no record to hold, or the last not taken yet): the
     frame seqs they would have taken, which the main loop skips (wrapping). */
  volatile uint8_t seq_skipped;
  /* Both written by the main loop with interrupts off (obsctl_cmd.c). */
  uint16_t decimation;
  uint16_t until_sample;  /* steps until the next sampled one, counting it: 1 = the next;
                             step k is sampled iff k % decimation == 0 (obsctl_cmd.c) */
  /* The two sequences the firmware sends in (protocol: seq): the stream's (SAMPLE, HIL_U)
     and the replies'. */
  uint16_t tx_seq;
  uint16_t reply_seq;
  /* Totals since power-up (RESET keeps them; the host extends the 16-bit copies in
     each SAMPLE by their differences). */
  uint32_t overruns;
  uint32_t drops;         /* frames of any type not sent; the main loop's counts go
                             through obsctl_app_count_drop() */
  uint32_t crc_errors;
  /* Since power-up or RESET, from a step's tick to its end: max_cycles over the steps
     during which no byte was received, max_cycles_rx over the others (STATUS_REPLY). */
  obsctl_fw_cycles_t min_cycles;
  obsctl_fw_cycles_t max_cycles;
  obsctl_fw_cycles_t max_cycles_rx;
  /* OBSCTL_FW_BUDGET_CYCLES_AT_1HZ / (max_cycles + OBSCTL_FW_TICK_EXIT_CYCLES), the
     highest rate the worst tick so far sustains, refreshed by the main loop when
     max_cycles has changed (obsctl_app_refresh_rate): rate_of_cycles is the max_cycles
     it was computed for. Main loop only. */
  uint32_t max_rate_hz;
  obsctl_fw_cycles_t rate_of_cycles;
  obsctl_cobs_decoder_t rx;
} obsctl_app_t;

extern obsctl_app_t obsctl_app;

/* The tick count's low byte, which the interrupt advances before it changes anything
   else: a read of its state that starts and ends on the same count is consistent. The
   barrier keeps the compiler from moving that read across it. */
extern volatile uint16_t obsctl_tick_ticks;
static inline uint8_t obsctl_app_tick8(void)
{
  uint8_t t;
  __asm__ volatile("" ::: "memory");
  t = *(volatile const uint8_t *)&obsctl_tick_ticks;
  __asm__ volatile("" ::: "memory");
  return t;
}

/* Runs `read` (statements reading what the tick interrupt writes) until no tick fell
   between its start and its end, leaving in `tick` the count its values belong to. */
#define OBSCTL_APP_READ_IN_ONE_TICK(tick, read) \
  do {                                          \
    (tick) = obsctl_app_tick8();                \
    read;                                       \
  } while ((tick) != obsctl_app_tick8())

/* The step the next tick runs (a consistent read of the loop's step index). */
uint32_t obsctl_app_next_step(void);

/* A frame the main loop gives up: counted with interrupts off (the interrupt counts its
   own drops in the same counter). */
void obsctl_app_count_drop(void);

/* The request posted in obsctl_app.request, done: by the tick interrupt in the main
   firmware, in place by a firmware that runs its loop from the main loop (HIL). */
void obsctl_app_serve_request(void);

/* max_rate_hz for the current max_cycles, when that has moved (a 32-bit division, ~600
   cycles, in the main loop, which the tick interrupt preempts). */
void obsctl_app_refresh_rate(void);

/* Loop back to x0, xhat0, step 0 (scenario kept), cycle extremes cleared: in the
   context that steps the loop (obsctl_app_serve_request). */
void obsctl_app_reset_loop(void);

#endif
