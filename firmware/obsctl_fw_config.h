/*
  obsctl_fw_config.h - what every firmware module builds from: the board header
  (OBSCTL_BOARD_HEADER, set by Makefile.avr), the generated obsctl_gains.h, the
  board checks, and the sizes derived from them. No number of the experiment is
  written here: they all come from those headers.
*/
#ifndef OBSCTL_FW_CONFIG_H
#define OBSCTL_FW_CONFIG_H

#include <stdint.h>

#ifndef OBSCTL_BOARD_HEADER
#error "OBSCTL_BOARD_HEADER must name the board header (Makefile.avr sets it)"
#endif
#include OBSCTL_BOARD_HEADER

#include "obsctl_gains.h"
#include "obsctl_board_check.h"
#include "protocol/obsctl_protocol.h"

#if !defined(F_CPU) || F_CPU != OBSCTL_BOARD_F_CPU
#error "F_CPU must be the board's clock"
#endif

_Static_assert(OBSCTL_SAMPLE_FITS(OBSCTL_N, OBSCTL_M, OBSCTL_P), "a SAMPLE of this plant does not fit one frame");

/* A TX slot holds the largest frame the firmware sends: a SAMPLE or a PING_REPLY. */
#define OBSCTL_FW_MAX2(a, b) ((a) > (b) ? (a) : (b))
#define OBSCTL_FW_SLOT_BYTES \
  OBSCTL_FW_MAX2(OBSCTL_SAMPLE_WIRE_BYTES(OBSCTL_N, OBSCTL_M, OBSCTL_P), \
                 OBSCTL_FW_MAX2(OBSCTL_PROTO_WIRE_BYTES(OBSCTL_PROTO_PING_REPLY_PAYLOAD_BYTES), \
                                OBSCTL_PROTO_WIRE_BYTES(OBSCTL_PROTO_STATUS_REPLY_PAYLOAD_BYTES)))

/* A SAMPLE's signals: x, xhat, u, y. */
#define OBSCTL_SAMPLE_SIGNALS (2u * OBSCTL_N + OBSCTL_M + OBSCTL_P)

/* Frames in flight: a sample and a reply or two while the line drains. Power of 2. */
#define OBSCTL_FW_TX_SLOTS 4u
/* Command bytes received but not decoded yet; commands are <= 10 wire bytes, so this
   holds six while a step runs. Power of 2. */
#define OBSCTL_FW_RX_RING_BYTES 64u

/* CPU cycles per UART byte, at 11 bits a byte: simavr's count (the real line has 10,
   so on a board this leaves 10 % spare). */
#define OBSCTL_FW_CYCLES_PER_BYTE ((11UL * OBSCTL_BOARD_F_CPU + OBSCTL_BAUD - 1) / OBSCTL_BAUD)

/* Worst cost of each background job under simavr, from `make -f Makefile.avr profile`
   on the 5 kHz, decimation 20 copy of specs/flexible_joint.toml (1 s a scenario,
   docs/benchmarks.md; each figure includes ~20 cycles of profiling), with a few dozen
   cycles of margin: a job starts only if its budget fits what is left of the tick before
   TAIL (main.c). Measured: SAMPLE_COPY, the record copied at its tick, 361; CMD, a command
   parsed (CRC, type, length), 277; CMD_APPLY, its effect and reply described, 187
   (APPLY_LONG: RESET's or SET_SCENARIO's restart of the loop or its noise, 483, its
   ACK a slice of CMD_APPLY after); PACK_ACK, an ACK or NAK packed whole, 360;
   PACK_STATUS / STATUS_BODY, a STATUS_REPLY's begin (its figures taken) and body, 379 /
   354; PACK_PING / PING_BODY, 183 / 609; HEAD, a slot claimed and a SAMPLE's header, 239;
   CONVERT, one SAMPLE signal to float32 in integers, 312; TELEMETRY, an output computed
   when read (y1 = sin(2 x2)), 381; FINISH, a SAMPLE's last fields, 238; STUFF, CRC and
   COBS, per byte and base; PWM, one channel in integers, 262; DIV, DIV_BITS bits of a
   division, 287. NOT YET 5 kHz: the SAMPLE stream still drops there (docs/benchmarks.md). */
#define OBSCTL_FW_SAMPLE_COPY_CYCLES 380UL
#define OBSCTL_FW_CMD_JOB_CYCLES 300UL
#define OBSCTL_FW_CMD_APPLY_CYCLES 220UL
#define OBSCTL_FW_CMD_APPLY_LONG_CYCLES 500UL
#define OBSCTL_FW_PACK_ACK_CYCLES 370UL
#define OBSCTL_FW_PACK_STATUS_CYCLES 390UL
#define OBSCTL_FW_PACK_PING_CYCLES 210UL
#define OBSCTL_FW_STATUS_BODY_CYCLES 370UL
#define OBSCTL_FW_PING_BODY_CYCLES 640UL
#define OBSCTL_FW_TELEMETRY_JOB_CYCLES 400UL
#define OBSCTL_FW_CONVERT_JOB_CYCLES 350UL
#define OBSCTL_FW_FINISH_JOB_CYCLES 250UL
#define OBSCTL_FW_HEAD_JOB_CYCLES 250UL
#define OBSCTL_FW_STUFF_CHUNK_BYTES 2u
#define OBSCTL_FW_STUFF_BASE_CYCLES 60UL
/* Measured ~84 cycles a byte in the firmware (CRC and COBS ~40 in a bench of their own,
   plus a UART poll and the loop per 4-byte chunk): budgeted at 96, i.e. 32/96 bytes per
   32 cycles in Q8 (main.c). */
#define OBSCTL_FW_STUFF_BYTE_CYCLES 96UL
#define OBSCTL_FW_STUFF_BYTES_PER_32_CYCLES_Q8 (32UL * 256UL / OBSCTL_FW_STUFF_BYTE_CYCLES)
#define OBSCTL_FW_PWM_JOB_CYCLES 330UL
/* Quotient bits of a division (obsctl_div.h) per slice: the highest rate, a
   SET_DECIMATION's step % decimation. */
#define OBSCTL_FW_DIV_BITS 2u
#define OBSCTL_FW_DIV_JOB_CYCLES 370UL
#define OBSCTL_FW_TAIL_CYCLES 150UL

/* Jobs as the profile build numbers them (obsctl_fw_job_max[], main.c). */
#ifndef OBSCTL_FW_PROFILE
#define OBSCTL_FW_PROFILE 0
#endif
#define OBSCTL_FW_JOB_COPY 0
#define OBSCTL_FW_JOB_CMD 1
#define OBSCTL_FW_JOB_PWM 2
#define OBSCTL_FW_JOB_STUFF 3
#define OBSCTL_FW_JOB_DIV 4
#define OBSCTL_FW_JOB_PACK 5
#define OBSCTL_FW_JOB_CONVERT 6
#define OBSCTL_FW_JOB_FINISH 7
#define OBSCTL_FW_JOB_CMD_APPLY 8
#define OBSCTL_FW_JOB_HEAD 9
#define OBSCTL_FW_JOB_PACK_STATUS 10
#define OBSCTL_FW_JOB_PACK_PING 11
#define OBSCTL_FW_JOB_CMD_APPLY_LONG 12
#define OBSCTL_FW_JOB_STATUS_BODY 13
#define OBSCTL_FW_JOB_PING_BODY 14
#define OBSCTL_FW_JOB_TELEMETRY 15
#define OBSCTL_FW_JOBS 16

/* The loop may use 80 % of a tick for its step and the interrupts that hit it; the
   rest is the jobs'. The highest rate a measured worst step of c cycles sustains is
   this / c (STATUS_REPLY max_rate_hz). Makefile.avr refuses a build whose bare step
   (step-cycles under simavr) does not meet both:
   - step + LATENCY <= 80 % of the tick: LATENCY is what the firmware measures above the
     bare step while it streams and receives nothing: the tick interrupt, the idle loop
     noticing the tick, the bookkeeping before and after the step, and the step inlined
     into main() against step-cycles' harness. Measured at 1 kHz, where no background job
     runs late: STATUS max_cycles minus step-cycles' max, per scenario, 202-204
     (docs/benchmarks.md, "The shipped firmware"); 220 with a margin;
   - step + LATENCY + RX_BURST <= the tick: a command arriving during a step (10 wire
     bytes at most, ~46 cycles of RX interrupt each) may eat into the jobs' 20 %, but the
     step still ends before the next tick, so it is never an overrun (that tick's jobs
     wait for the next one's slack).
   Makefile.avr reads these lines with sed: keep each "#define NAME value". */
#define OBSCTL_FW_STEP_LATENCY_CYCLES 220UL
/* The idle loop's longest piece of work (a byte decoded, a byte sent, the tick polled):
   within this of the tick it only polls (obsctl_tick_imminent). */
#define OBSCTL_FW_IDLE_GUARD_CYCLES 160UL
#define OBSCTL_FW_STEP_RX_BURST_CYCLES 460UL
#define OBSCTL_FW_STEP_SHARE_PERCENT 80UL
#define OBSCTL_FW_BUDGET_CYCLES_AT_1HZ (OBSCTL_BOARD_F_CPU / 100UL * OBSCTL_FW_STEP_SHARE_PERCENT)

/* Start the loop at power-up instead of waiting for START (for a board with no host). */
#ifndef OBSCTL_FW_AUTOSTART
#define OBSCTL_FW_AUTOSTART 0
#endif

#endif
