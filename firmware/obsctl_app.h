/*
  obsctl_app.h - the firmware's state, shared by the main loop (main.c), the command
  handler (obsctl_cmd.c) and the frame builders (obsctl_link.c). Main-loop context
  only: no interrupt touches it.
*/
#ifndef OBSCTL_APP_H
#define OBSCTL_APP_H

#include <stdint.h>

#include "loop/obsctl_loop.h"
#include "obsctl_div.h"
#include "protocol/obsctl_cobs.h"

typedef struct {
  obsctl_loop_t loop;
  uint8_t running;
  uint16_t decimation;
  uint16_t until_sample;  /* steps until the next sampled one, counting it: 1 = the next;
                             step k is sampled iff k % decimation == 0 (obsctl_cmd.c) */
  uint16_t tx_seq;
  /* Totals since power-up (RESET keeps them; the host extends the 16-bit copies in
     each SAMPLE by their differences). */
  uint32_t overruns;
  uint32_t drops;         /* frames of any type not sent: no free TX slot */
  uint32_t crc_errors;
  /* Since power-up or RESET, from a step's tick to its end: max_cycles over the steps
     during which no byte was received, max_cycles_rx over the others (STATUS_REPLY). */
  uint32_t min_cycles;
  uint32_t max_cycles;
  uint32_t max_cycles_rx;
  /* OBSCTL_FW_BUDGET_CYCLES_AT_1HZ / max_cycles, refreshed by a background job when
     max_cycles has changed (a 32-bit division, ~600 cycles in one piece, is too long for
     a 5 kHz tick's slack: it runs a few bits per tick, obsctl_div.h): rate_of_cycles is
     the max_cycles it was computed for. */
  uint32_t max_rate_hz;
  uint32_t rate_of_cycles;
  obsctl_div_t rate_div;
  uint8_t rate_dividing;
  obsctl_cobs_decoder_t rx;
} obsctl_app_t;

extern obsctl_app_t obsctl_app;

/* Worst cycles from a tick to the end of its background job, since power-up or RESET.
   Not on the wire: firmware/bench reads it from RAM (address from avr-nm). */
extern volatile uint32_t obsctl_fw_busy_max;

/* Whether max_rate_hz is behind max_cycles. */
uint8_t obsctl_app_rate_stale(void);
/* Up to `bits` quotient bits of max_rate_hz for the current max_cycles (a new division
   starts when the last one is done and max_cycles has moved). */
void obsctl_app_rate_job(uint8_t bits);

/* Loop back to x0, xhat0, step 0 (scenario kept), cycle extremes cleared. */
void obsctl_app_reset_loop(void);

#endif
