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
    4. one pending command (when the previous reply has left its buffer), or a slice of
       the division a SET_DECIMATION needs (obsctl_cmd.h);
    5. when the worst step has grown, a slice of the highest sustainable rate's
       division (obsctl_div.h);
    6. the waiting frames a slice at a time with the UART fed between (a SAMPLE's
       signals to float one per slice, packing, then CRC and COBS), for as long as
       that fits before the next tick;
    7. one PWM channel, round robin, if it still fits.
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
   fw_bench, are the measured budgets of obsctl_fw_config.h. Off in the shipped build.
   Timed with obsctl_tick_left(), so a figure includes about one of its calls (~30
   cycles); a job that ran past the next tick records UINT32_MAX. */
#if OBSCTL_FW_PROFILE
volatile uint32_t obsctl_fw_job_max[OBSCTL_FW_JOBS];
#define PROFILE_START(tick) const uint16_t profile_left = obsctl_tick_left(tick)
#define PROFILE_END(tick, job) \
  do { \
    const uint16_t left = obsctl_tick_left(tick); \
    const uint32_t d = left == 0 ? UINT32_MAX : (uint32_t)(profile_left - left); \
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

/* A decoded frame parsed, waiting for its apply slice (rx_buf untouched meanwhile). */
static uint8_t cmd_parsed;

static void parse_command(void)
{
  if (rx_event == OBSCTL_COBS_DEC_FRAME) {
    cmd_parsed = obsctl_cmd_parse(rx_buf, obsctl_app.rx.len);
  } else {
    obsctl_cmd_dropped(rx_event);
  }
  if (!cmd_parsed) {
    rx_event = OBSCTL_COBS_DEC_NONE;
  }
}

static void apply_command(void)
{
  if (obsctl_cmd_apply()) {
    cmd_parsed = 0;
    rx_event = OBSCTL_COBS_DEC_NONE;
  }
}

/* Whether the line brought bytes in during the last tick or brings them now: the RX
   interrupt (~46 cycles a byte, up to ~26 % of the CPU at line rate) will lengthen the
   jobs. Bytes merely waiting in the ring are no sign of it: they wait for as long as a
   decoded frame waits for its job, and taking them for traffic then makes every job
   look too long to fit, so the frame never runs and the ring never drains (what
   stopped the firmware answering at 4 kHz). */
static uint8_t rx_arrived_at_tick;
static uint8_t rx_busy_last_tick;

static uint8_t rx_busy(void)
{
  return rx_busy_last_tick || obsctl_uart_rx_arrived() != rx_arrived_at_tick;
}

/* The cycles this tick's jobs may still use: read from Timer1 when the jobs start and
   before each frame slice (which also counts what interrupts took meanwhile), and
   between those less each job's budget, so that asking whether a job fits is a
   comparison, not a timer read: at 5 kHz a few timer reads per tick would take a
   third of the slack. */
static uint16_t avail;
static uint8_t inflate;

static inline __attribute__((always_inline)) void sync_avail(uint16_t tick)
{
  const uint16_t left = obsctl_tick_left(tick);
  const uint16_t usable = left > OBSCTL_FW_TAIL_CYCLES ? (uint16_t)(left - OBSCTL_FW_TAIL_CYCLES) : 0u;
  if (usable < avail) {
    avail = usable;
  }
  inflate = rx_busy();
}

/* Whether a job of `cost` cycles fits what is left (half as long again while the line
   is busy: measured, a quarter was not enough under line-rate garbage); if it does, it
   is taken from what is left. */
static uint8_t fits(uint16_t cost)
{
  if (inflate) {
    cost = (uint16_t)(cost + cost / 2u);
  }
  if (cost > avail) {
    return 0;
  }
  avail = (uint16_t)(avail - cost);
  return 1;
}

/* Slices of the oldest frame's packing, CRC and COBS, each when its cost fits, the UART
   fed between them. */
static void link_slices(uint16_t now)
{
  for (;;) {
    const uint8_t next = obsctl_link_next();
    uint8_t bytes = 0;
    uint8_t job;
    if (next == OBSCTL_LINK_NONE) {
      return;
    }
    if (avail == UINT16_MAX) { /* a slice ran since the last reading */
      sync_avail(now);
    }
    if (next == OBSCTL_LINK_STUFF) {
      /* As many bytes as fit, at OBSCTL_FW_STUFF_BYTE_CYCLES each (a shift and a
         multiply, not a division: this runs every slice). */
      uint16_t n = avail > OBSCTL_FW_STUFF_BASE_CYCLES
                       ? (uint16_t)(((uint32_t)((avail - OBSCTL_FW_STUFF_BASE_CYCLES) >> 5) *
                                     OBSCTL_FW_STUFF_BYTES_PER_32_CYCLES_Q8) >> 8)
                       : 0u;
      if (inflate) {
        n -= n / 2u;
      }
      if (n < OBSCTL_FW_STUFF_CHUNK_BYTES) {
        return;
      }
      bytes = (uint8_t)(n > 255u ? 255u : n);
      avail = 0; /* the slice takes what is left; the next slice syncs again */
      job = OBSCTL_FW_JOB_STUFF;
    } else if (next == OBSCTL_LINK_CONVERT) {
      if (!fits(OBSCTL_FW_CONVERT_JOB_CYCLES)) {
        return;
      }
      job = OBSCTL_FW_JOB_CONVERT;
    } else if (next == OBSCTL_LINK_HEAD) {
      if (!fits(OBSCTL_FW_HEAD_JOB_CYCLES)) {
        return;
      }
      job = OBSCTL_FW_JOB_HEAD;
    } else if (next == OBSCTL_LINK_TELEMETRY) {
      if (!fits(OBSCTL_FW_TELEMETRY_JOB_CYCLES)) {
        return;
      }
      job = OBSCTL_FW_JOB_TELEMETRY;
    } else if (next == OBSCTL_LINK_FINISH) {
      if (!fits(OBSCTL_FW_FINISH_JOB_CYCLES)) {
        return;
      }
      job = OBSCTL_FW_JOB_FINISH;
    } else {
      if (!fits(obsctl_link_pack_cycles())) {
        return;
      }
      job = next == OBSCTL_LINK_BODY ? (obsctl_link_oldest_type() == OBSCTL_PROTO_MSG_STATUS_REPLY
                                            ? OBSCTL_FW_JOB_STATUS_BODY
                                            : OBSCTL_FW_JOB_PING_BODY)
            : obsctl_link_oldest_type() == OBSCTL_PROTO_MSG_STATUS_REPLY ? OBSCTL_FW_JOB_PACK_STATUS
            : obsctl_link_oldest_type() == OBSCTL_PROTO_MSG_PING_REPLY   ? OBSCTL_FW_JOB_PACK_PING
                                                                         : OBSCTL_FW_JOB_PACK;
    }
    avail = UINT16_MAX; /* what the next sync reads */
    {
      PROFILE_START(now);
      const uint8_t progress = obsctl_link_stuff(bytes);
      obsctl_uart_tx_poll();
      PROFILE_END(now, job);
      (void)job;
      if (!progress) {
        return;
      }
    }
  }
}

/* Everything after the step, in the order of the header comment. Not inlined: main()
   then stays small enough that LTO inlines the whole step into it as before (with these
   jobs in main, avr-gcc outlined the observer and the step grew by ~250 cycles). */
static __attribute__((noinline)) void background(uint16_t now, const obsctl_loop_record_t *rec, uint8_t sample_due,
                                                 uint32_t cycles)
{
  static uint8_t pwm_next;
  {
    const uint8_t arrived = obsctl_uart_rx_arrived();
    rx_busy_last_tick = (uint8_t)(arrived != rx_arrived_at_tick);
    rx_arrived_at_tick = arrived;
  }
  avail = UINT16_MAX;
  sync_avail(now);

  if (sample_due) {
    PROFILE_START(now);
    if (!fits(OBSCTL_FW_SAMPLE_COPY_CYCLES) || !obsctl_link_sample(rec, cycles)) {
      obsctl_link_drop();
    }
    PROFILE_END(now, OBSCTL_FW_JOB_COPY);
  }
  if (obsctl_cmd_busy()) {
    if (fits(OBSCTL_FW_DIV_JOB_CYCLES)) {
      PROFILE_START(now);
      obsctl_cmd_run(OBSCTL_FW_DIV_BITS);
      PROFILE_END(now, OBSCTL_FW_JOB_DIV);
    }
  } else if (cmd_parsed) {
    const uint8_t job = obsctl_cmd_apply_long() ? OBSCTL_FW_JOB_CMD_APPLY_LONG : OBSCTL_FW_JOB_CMD_APPLY;
    if (fits(obsctl_cmd_apply_cycles())) {
      PROFILE_START(now);
      apply_command();
      PROFILE_END(now, job);
    }
    (void)job;
  } else if (rx_event != OBSCTL_COBS_DEC_NONE && obsctl_link_reply_free() && fits(OBSCTL_FW_CMD_JOB_CYCLES)) {
    PROFILE_START(now);
    parse_command();
    PROFILE_END(now, OBSCTL_FW_JOB_CMD);
  }
  /* One slice a tick while the loop runs (several in a row overshot the tick at 1 kHz, not
     understood yet), all that fit once it is stopped: a STATUS after STOP then reads the
     rate of the last worst step. */
  if (obsctl_app_rate_stale() && fits(OBSCTL_FW_DIV_JOB_CYCLES)) {
    do {
      PROFILE_START(now);
      obsctl_app_rate_job(OBSCTL_FW_DIV_BITS);
      PROFILE_END(now, OBSCTL_FW_JOB_DIV);
    } while (!obsctl_app.running && obsctl_app_rate_stale() && fits(OBSCTL_FW_DIV_JOB_CYCLES));
  }
  link_slices(now);
  if (avail == UINT16_MAX) {
    sync_avail(now);
  }
  if (obsctl_app.running && OBSCTL_PWM_COUNT > 0 && fits(OBSCTL_FW_PWM_JOB_CYCLES)) {
    PROFILE_START(now);
    obsctl_pwm_update(pwm_next, rec);
    if (++pwm_next >= OBSCTL_PWM_COUNT) {
      pwm_next = 0;
    }
    PROFILE_END(now, OBSCTL_FW_JOB_PWM);
  }
}

int main(void)
{
  const obsctl_loop_record_t *rec;
  uint16_t last;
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
      const uint8_t rx_mark = obsctl_uart_rx_arrived();
      rec = obsctl_loop_step(&obsctl_app.loop);
      cycles = obsctl_tick_cycles_since(now);
      if (cycles < obsctl_app.min_cycles) {
        obsctl_app.min_cycles = cycles;
      }
      /* A step during which command bytes arrived carries their RX interrupts: kept
         apart, so max_cycles (and the rate it gives) is what streaming costs. */
      if (obsctl_uart_rx_arrived() == rx_mark) {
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
    background(now, rec, sample_due, cycles);

    cycles = obsctl_tick_cycles_since(now);
    if (cycles > obsctl_fw_busy_max) {
      obsctl_fw_busy_max = cycles;
    }
  }
}
