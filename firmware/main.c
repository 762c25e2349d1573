/*
  main.c - the firmware's schedule

  The tick interrupt only counts and the RX interrupt only stores a byte
  (obsctl_tick.c, obsctl_uart.c); TX has no interrupt: the main loop feeds UDR0 from
  its slack. All the work is here, in one fixed order per tick:

    1. wait for the tick, feeding received bytes to the COBS decoder one at a time and
       the UART one byte whenever it is free (so a step starts at most one byte's work
       after its tick);
    2. the loop step (when running), timed from its tick;
    3. the SAMPLE of this step if it is due: its record copied now (it is only valid
       until the next step), packed and stuffed later; dropped and counted when the previous one is still
       waiting or when packing would not end before the next tick;
    4. one pending command (when the previous reply has left its buffer);
    5. when the worst step has grown, the highest sustainable rate (a division);
    6. packing, CRC and COBS of the waiting frames, a slice at a time with the UART fed
       between, for as long as that fits before the next tick;
    7. when no frame waits, one PWM channel (round robin: at 5 kHz and decimation 10
       each channel is still refreshed every few ms, against the RC filter's 129 ms).
  Every job starts only when its measured worst cost fits before the next tick, so
  heavy RX traffic cannot turn jobs into overruns.

  A tick that arrives while 2-7 of the previous tick are still running is an overrun:
  counted, and skipped (the loop does not run twice to catch up; its step index keeps
  counting steps actually run, so the loop's time stays step * dt).

  Why the step runs here and not in the timer interrupt: with the jobs after the step,
  a step always starts right at its tick (no background work can be under way then),
  the interrupts stay a few dozen cycles, and commands change the loop's state between
  steps without locking. Why TX is polled: nothing of it can then run inside a step,
  and a byte costs the main loop ~20 cycles instead of an interrupt's ~70. The figures
  are in docs/benchmarks.md.

  No sleep in the idle wait: SLEEP would make simavr pace to wall-clock time.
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

static uint8_t rx_buf[OBSCTL_PROTO_MAX_CMD_FRAME_BYTES];

/* make -f Makefile.avr profile: the worst cycles of each job, read from RAM by
   fw_bench, are the measured budgets of obsctl_fw_config.h. Off in the shipped build
   (each measurement costs a Timer1 read). */
#if OBSCTL_FW_PROFILE
volatile uint32_t obsctl_fw_job_max[OBSCTL_FW_JOBS];
#define PROFILE_START(tick) const uint32_t profile_t0 = obsctl_tick_cycles_since(tick)
#define PROFILE_END(tick, job) \
  do { \
    const uint32_t d = obsctl_tick_cycles_since(tick) - profile_t0; \
    if (d > obsctl_fw_job_max[job]) { \
      obsctl_fw_job_max[job] = d; \
    } \
  } while (0)
#else
#define PROFILE_START(tick) (void)0
#define PROFILE_END(tick, job) (void)0
#endif
/* Decoder event waiting for a job slot; the decoder is not fed meanwhile, so a
   decoded frame stays in rx_buf. */
static uint8_t rx_event;

static void feed_one_byte(void)
{
  uint8_t b;
  if (rx_event == OBSCTL_COBS_DEC_NONE && obsctl_uart_rx_pop(&b)) {
    rx_event = obsctl_cobs_decoder_feed(&obsctl_app.rx, b);
  }
}

static void run_command(void)
{
  if (rx_event == OBSCTL_COBS_DEC_FRAME) {
    obsctl_cmd_frame(rx_buf, obsctl_app.rx.len);
  } else {
    obsctl_cmd_dropped(rx_event);
  }
  rx_event = OBSCTL_COBS_DEC_NONE;
}

/* Whether a job of `cost` cycles, and the bookkeeping after it, ends before the next tick.
   Received bytes waiting mean the RX interrupt is busy (up to ~23 % of the CPU at line
   rate, and the COBS decoding of each in the idle loop): the job will take up to half
   as long again (measured: a quarter was not enough under line-rate garbage). */
static uint8_t fits(uint16_t tick, uint32_t cost)
{
  if (obsctl_uart_rx_waiting()) {
    cost += cost / 2u;
  }
  return obsctl_tick_cycles_since(tick) + cost + OBSCTL_FW_TAIL_CYCLES <= OBSCTL_TICK_CYCLES;
}

int main(void)
{
  const obsctl_loop_record_t *rec;
  uint16_t last;
  uint8_t pwm_next = 0;
  uint8_t i;

  obsctl_loop_init(&obsctl_app.loop);
  obsctl_app.decimation = OBSCTL_DECIMATION;
  obsctl_app_reset_loop();
  obsctl_app.running = OBSCTL_FW_AUTOSTART;
  obsctl_cobs_decoder_init(&obsctl_app.rx, rx_buf, sizeof rx_buf);

  obsctl_pwm_init();
  rec = obsctl_loop_state(&obsctl_app.loop);
  for (i = 0; i < OBSCTL_PWM_COUNT; i++) {
    obsctl_pwm_update(i, rec);
  }
  obsctl_uart_init();
  obsctl_tick_init();
  last = obsctl_tick_count();
  sei();

  for (;;) {
    uint16_t now;
    uint8_t sample_due = 0;
    uint32_t cycles = 0;

    while ((now = obsctl_tick_count()) == last) {
      if (!obsctl_tick_imminent()) {
        feed_one_byte();
        obsctl_uart_tx_poll();
      }
    }
    obsctl_app.overruns += (uint16_t)(now - last - 1u);
    last = now;

    if (obsctl_app.running) {
      const uint16_t rx_mark = obsctl_uart_rx_mark();
      rec = obsctl_loop_step(&obsctl_app.loop);
      cycles = obsctl_tick_cycles_since(now);
      if (cycles < obsctl_app.min_cycles) {
        obsctl_app.min_cycles = cycles;
      }
      /* A step during which command bytes arrived carries their RX interrupts: kept
         apart, so max_cycles (and the rate it gives) is what streaming costs. */
      if (obsctl_uart_rx_mark() == rx_mark) {
        if (cycles > obsctl_app.max_cycles) {
          obsctl_app.max_cycles = cycles;
        }
      } else if (cycles > obsctl_app.max_cycles_rx) {
        obsctl_app.max_cycles_rx = cycles;
      }
      if (--obsctl_app.until_sample == 0) {
        obsctl_app.until_sample = obsctl_app.decimation;
        sample_due = 1;
      }
    }

    if (sample_due) {
      PROFILE_START(now);
      if (!fits(now, OBSCTL_FW_SAMPLE_PACK_CYCLES) || !obsctl_link_sample(rec, cycles)) {
        obsctl_link_drop();
      }
      PROFILE_END(now, OBSCTL_FW_JOB_PACK);
    }
    if (rx_event != OBSCTL_COBS_DEC_NONE && obsctl_link_reply_free() && fits(now, OBSCTL_FW_CMD_JOB_CYCLES)) {
      PROFILE_START(now);
      run_command();
      PROFILE_END(now, OBSCTL_FW_JOB_CMD);
    }
    if (obsctl_app.rate_of_cycles != obsctl_app.max_cycles && fits(now, OBSCTL_FW_RATE_JOB_CYCLES)) {
      PROFILE_START(now);
      obsctl_app_refresh_max_rate();
      PROFILE_END(now, OBSCTL_FW_JOB_RATE);
    }
    while (obsctl_link_pending()) {
      uint8_t bytes = 0;
      if (obsctl_link_packed()) {
        /* As many bytes as fit (a shift, not a division: this runs every slice). */
        const uint32_t used = obsctl_tick_cycles_since(now) + OBSCTL_FW_TAIL_CYCLES + OBSCTL_FW_STUFF_BASE_CYCLES;
        uint32_t n = used < OBSCTL_TICK_CYCLES ? (OBSCTL_TICK_CYCLES - used) >> OBSCTL_FW_STUFF_BYTE_SHIFT : 0u;
        n -= n >> 2; /* 64 * 4 / 3 = ~85 cycles a byte */
        if (obsctl_uart_rx_waiting()) {
          n -= n / 2u;
        }
        if (n < OBSCTL_FW_STUFF_CHUNK_BYTES) {
          break;
        }
        bytes = (uint8_t)(n > 255u ? 255u : n);
      } else if (!fits(now, OBSCTL_FW_PACK_JOB_CYCLES)) {
        break;
      }
      PROFILE_START(now);
      const uint8_t progress = obsctl_link_stuff(bytes);
      obsctl_uart_tx_poll();
      PROFILE_END(now, bytes == 0 ? OBSCTL_FW_JOB_PACK_SLICE : OBSCTL_FW_JOB_STUFF);
      if (!progress) {
        break;
      }
    }
    if (!obsctl_link_pending() && obsctl_app.running && OBSCTL_PWM_COUNT > 0 &&
        fits(now, OBSCTL_FW_PWM_JOB_CYCLES)) {
      PROFILE_START(now);
      obsctl_pwm_update(pwm_next, rec);
      if (++pwm_next >= OBSCTL_PWM_COUNT) {
        pwm_next = 0;
      }
      PROFILE_END(now, OBSCTL_FW_JOB_PWM);
    }

    cycles = obsctl_tick_cycles_since(now);
    if (cycles > obsctl_fw_busy_max) {
      obsctl_fw_busy_max = cycles;
    }
  }
}
