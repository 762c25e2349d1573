/*
  main.c - the firmware's schedule: the step in the tick interrupt, everything else in
  the main loop

  Timer1's compare interrupt (OBSCTL_RATE_HZ) runs the loop's step and nothing that can
  wait: its statistics, the decision to sample it, and the two commands that rewrite the
  loop's state (RESET, SET_SCENARIO, posted by the main loop and done at a tick instead of
  a step). It re-enables interrupts first so that the RX interrupt still takes bytes
  during the step (one every 176 cycles at 1 Mbaud, the UART holds two), at most
  OBSCTL_FW_RX_STEP_BYTES of them (obsctl_uart.h: the loop's timing comes before the
  link's), with its own compare interrupt masked so that a step that overran cannot nest.

  The main loop does the rest, in any order and for as long as it likes, because the
  step preempts it: feeding received bytes to the COBS decoder, commands, packing and
  stuffing frames (a SAMPLE is built from the step's own record, held in the loop's
  spare record until its signals are packed: no copy), feeding the UART (polled: no TX
  interrupt ever lands in a step), the PWM channels, the highest rate's division.
  What it reads of the interrupt's state it reads within one tick count (obsctl_app.h,
  obsctl_app_tick8), so it needs no lock; what it writes that the interrupt reads in
  more than one byte (a SET_DECIMATION's counters, a record's release, a drop count) it
  writes with interrupts off for a few cycles.

  This is the firmware's one long interrupt, on purpose: it never blocks, its length is
  bounded by the build rule (Makefile.avr measures the step and refuses a rate it does
  not fit), and the RX interrupt nests in it, so received bytes wait no longer than
  before. Why not the step in the main loop, started when the tick interrupt has
  counted: the loop's jobs then have to fit the slack before the next tick or delay the
  step, and at 5 kHz (~700 cycles of slack) planning them against measured budgets
  still left steps starting up to ~500 cycles late (docs/benchmarks.md). The cost here is
  the interrupt's register saves and restores (~140 cycles a tick), measured into the
  build's latency allowance.

  An overrun is a step still running at the next tick: counted, and that tick skipped
  (the loop does not run twice to catch up; its step index counts steps actually run).

  No sleep in the idle loop: SLEEP would make simavr pace to wall-clock time.
*/
#include <avr/interrupt.h>
#include <stddef.h>

#include "obsctl_app.h"
#include "obsctl_cmd.h"
#include "obsctl_fw_config.h"
#include "obsctl_link.h"
#include "obsctl_pwm.h"
#include "obsctl_tick.h"
#include "obsctl_uart.h"

/* The step's tick: inlined into the interrupt (LTO), so no call saves twice. */
static inline __attribute__((always_inline)) void tick_step(void)
{
  obsctl_app_t *const app = &obsctl_app;
  const obsctl_loop_record_t *rec;
  obsctl_fw_cycles_t cycles;
  if (app->request != OBSCTL_APP_REQ_NONE) {
    obsctl_app_serve_request();
    return;
  }
  if (!app->running) {
    return;
  }
  rec = obsctl_loop_step(&app->loop);
  cycles = obsctl_tick_cycles_in_tick();
  app->last = rec;
  if (cycles < app->min_cycles) {
    app->min_cycles = cycles;
  }
  /* A step during which command bytes arrived carries their RX interrupts: kept apart,
     so max_cycles (and the rate it gives) is what streaming costs. Any byte taken in this
     tick interrupt counted its budget down. */
  if (!obsctl_uart_rx_step_received()) {
    if (cycles > app->max_cycles) {
      app->max_cycles = cycles;
    }
  } else if (cycles > app->max_cycles_rx) {
    app->max_cycles_rx = cycles;
  }
  if (--app->until_sample == 0) {
    app->until_sample = app->decimation;
    if (!app->sample_ready && (app->sample = obsctl_loop_hold(&app->loop)) != NULL) {
      app->sample_cycles = cycles;
      app->sample_overruns = (uint16_t)app->overruns;
      app->sample_drops = (uint16_t)app->drops;
      app->sample_ready = 1;
    } else {
      app->drops++;
      app->seq_skipped++; /* the host sees the gap */
    }
  }
}

/* The whole interrupt, compare match to RETI, is what firmware/bench/fw_bench measures
   in simavr (the step's figures above stop at the step's end). */
ISR(TIMER1_COMPA_vect)
{
  TIMSK1 = 0;
  sei();
  obsctl_tick_ticks++;
  tick_step();
  cli();
  obsctl_uart_rx_step_end();
  if (TIFR1 & (1u << OCF1A)) {
    TIFR1 = (uint8_t)(1u << OCF1A);
    obsctl_app.overruns++;
  }
  TIMSK1 = (uint8_t)(1u << OCIE1A);
}

static uint8_t rx_buf[OBSCTL_PROTO_MAX_CMD_FRAME_BYTES];

/* Decoder event waiting for the command handler; the decoder is not fed meanwhile, so a
   decoded frame stays in rx_buf. */
static uint8_t rx_event;
/* A decoded frame parsed, waiting to be applied (rx_buf untouched meanwhile). */
static uint8_t cmd_parsed;
/* The frame being decoded lost bytes on the way in; the one of rx_event did. */
static uint8_t rx_damaged;
static uint8_t rx_event_damaged;

/* Every waiting byte up to the next decoder event: after a burst (or a flood) the ring
   is decoded in one go, not a byte per pass behind the frames being packed, so a command
   that follows it is answered within milliseconds (docs/benchmarks.md, "Serial flood"). */
static void feed_bytes(void)
{
  uint8_t b;
  uint8_t lost;
  while (rx_event == OBSCTL_COBS_DEC_NONE) {
    if (rx_damaged || obsctl_cobs_decoder_skipping(&obsctl_app.rx)) {
      /* The frame lost bytes, or is already too long: the rest of it up to its delimiter
         is not decoded, only taken (obsctl_uart.h), which after a flood is most of the
         ring; the delimiter ends it below as the decoder would have. */
      obsctl_uart_rx_skip_frame();
    }
    if (!obsctl_uart_rx_pop_checked(&b, &lost)) {
      break;
    }
    rx_damaged |= lost;
    rx_event = obsctl_cobs_decoder_feed(&obsctl_app.rx, b);
    if (rx_event != OBSCTL_COBS_DEC_NONE) {
      rx_event_damaged = rx_damaged;
    }
    if (b == 0) {
      /* A delimiter ends the frame a loss was in, whether or not it made an event (an
         empty frame makes none): the next frame starts whole. */
      rx_damaged = 0;
    }
  }
}

/* Whether command_job can act on what was decoded now. A command waits while the last
   reply is still being built (the handler sends exactly one frame per command), and what
   frees the reply is the stuffing loop of the main loop: so that loop gives way to the
   handler only when it can act, never to a command that waits for the reply it would be
   building (the host that sends a burst of commands would otherwise get none answered). */
static uint8_t command_ready(void)
{
  if (cmd_parsed) {
    return 1;
  }
  return rx_event != OBSCTL_COBS_DEC_NONE &&
         (rx_event_damaged || rx_event != OBSCTL_COBS_DEC_FRAME || obsctl_link_reply_free());
}

static void command_job(void)
{
  if (cmd_parsed) {
    if (obsctl_cmd_apply()) {
      cmd_parsed = 0;
      rx_event = OBSCTL_COBS_DEC_NONE;
    }
  } else if (rx_event != OBSCTL_COBS_DEC_NONE && rx_event_damaged) {
    /* A frame that lost bytes on the way in (the UART overran or the ring was full: the
       firmware knows): counted in STATUS rx_errors and not NAKed, like the decoder's own
       drops. It is the debris of a flood, not a command the host can correct, and its NAK
       would go ahead of the answer to the host's next real command (and let a sample
       onto the line before it). The decoder counted the other events itself. */
    if (rx_event == OBSCTL_COBS_DEC_FRAME) {
      obsctl_app.rx.malformed++;
    }
    rx_event = OBSCTL_COBS_DEC_NONE;
  } else if (rx_event != OBSCTL_COBS_DEC_NONE && rx_event != OBSCTL_COBS_DEC_FRAME && !obsctl_link_reply_free()) {
    /* A frame the decoder dropped (counted there: STATUS rx_errors) while a reply is still
       on its way: no NAK for it, so that garbage does not queue NAKs ahead of the answer
       to the next real command (a line-rate flood ends with a ring of it). */
    rx_event = OBSCTL_COBS_DEC_NONE;
  } else if (rx_event != OBSCTL_COBS_DEC_NONE && obsctl_link_reply_free()) {
    if (rx_event == OBSCTL_COBS_DEC_FRAME) {
      cmd_parsed = obsctl_cmd_parse(rx_buf, obsctl_app.rx.len);
    } else {
      obsctl_cmd_dropped(rx_event);
    }
    if (!cmd_parsed) {
      rx_event = OBSCTL_COBS_DEC_NONE;
    }
  }
}

/* The sample the interrupt held, to the link (which releases the record once its
   signals are packed); it stays ready while the link has no room for it. */
static void sample_job(void)
{
  if (!obsctl_app.sample_ready) {
    return;
  }
  /* The sample's pointer and figures only after the flag: the compiler must not load them
     ahead of it. */
  __asm__ volatile("" ::: "memory");
  if (obsctl_link_sample(obsctl_app.sample)) {
    obsctl_app.sample_ready = 0;
  }
}

/* One PWM channel every OBSCTL_FW_PWM_TICKS ticks, round robin, from the last step's
   record. */
static void pwm_job(void)
{
  static uint8_t pwm_next;
  static uint8_t pwm_tick;
  uint8_t t;
  uint8_t duty;
  if (OBSCTL_PWM_COUNT == 0 || !obsctl_app.running || obsctl_app.last == NULL) {
    return;
  }
  t = obsctl_app_tick8();
  if ((uint8_t)(t - pwm_tick) < OBSCTL_FW_PWM_TICKS) {
    return;
  }
  OBSCTL_APP_READ_IN_ONE_TICK(t, duty = obsctl_pwm_duty(pwm_next, obsctl_app.last));
  obsctl_pwm_set(pwm_next, duty);
  pwm_tick = t;
  if (++pwm_next >= OBSCTL_PWM_COUNT) {
    pwm_next = 0;
  }
}

/* Nothing to pack and nothing received: the line alone, polled as tightly as the loop can,
   until the tick interrupt has run (a sample, a PWM update may be due) or a byte comes.
   The UART takes the next byte only once the last one is on the line, so every cycle
   between that and the next poll is line time lost: at 1 Mbaud a SAMPLE is 63 of those
   176-cycle byte times, and at the densest streams the line, not the CPU, is the limit. */
static void idle_job(void)
{
  const uint8_t t = obsctl_app_tick8();
  if (obsctl_link_pending() || obsctl_app.sample_ready) {
    return;
  }
  while (t == obsctl_app_tick8() && !obsctl_uart_rx_waiting()) {
    obsctl_uart_tx_service();
  }
}

int main(void)
{
  uint8_t i;

  obsctl_loop_init(&obsctl_app.loop);
  obsctl_app.decimation = OBSCTL_DECIMATION;
  obsctl_app_reset_loop();
  obsctl_app.running = OBSCTL_FW_AUTOSTART;
  obsctl_cobs_decoder_init(&obsctl_app.rx, rx_buf, sizeof rx_buf);

  obsctl_pwm_init();
  for (i = 0; i < OBSCTL_PWM_COUNT; i++) {
    obsctl_pwm_set(i, obsctl_pwm_duty(i, obsctl_loop_state(&obsctl_app.loop)));
  }
  obsctl_uart_init();
  obsctl_uart_quiet_ticks = (uint8_t)OBSCTL_FW_LINK_QUIET_TICKS;
  obsctl_tick_init();
  sei();

  for (;;) {
    feed_bytes();
    obsctl_uart_tx_service();
    sample_job();
    obsctl_uart_tx_service();
    command_job();
    obsctl_uart_tx_service();
    obsctl_app_refresh_rate();
    obsctl_uart_tx_service();
    /* The waiting frames through to the UART, slice after slice while they make progress
       (a reply waiting for a free TX slot does not), the line fed and received bytes
       taken between slices: the rest of this pass can wait that long, unless the command
       handler can act on a frame decoded meanwhile (its reply goes ahead of the samples). */
    while (!command_ready() && obsctl_link_stuff(OBSCTL_FW_STUFF_CHUNK_BYTES * 4u)) {
      obsctl_uart_tx_service();
      feed_bytes();
    }
    obsctl_uart_tx_service();
    pwm_job();
    idle_job();
  }
}
