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

#include "obsctl_vocabulary.h"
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
/* Bytes the receive interrupt takes during one loop step at most; then it masks itself
   until the step ends, and the UART holds the next OBSCTL_FW_UART_RX_HELD (two in its
   buffer, one in its shift register; the ATmega328P's), so a burst of this plus those
   arriving during a step loses nothing. A command and the delimiter a host sends before it
   fit. What it costs a step, at the interrupt's cycles a byte, is the build rule's
   OBSCTL_FW_STEP_RX_BURST_CYCLES below. */
#define OBSCTL_FW_RX_STEP_BYTES 7u
#define OBSCTL_FW_UART_RX_HELD 3u
/* Of the step's budget, what the polled firmware's reply interrupt (obsctl_uart.h,
   obsctl_uart_tx_hurry) leaves to the receiver: with it, a step's link interrupts (up to
   four TX and three RX, or seven RX) stay within OBSCTL_FW_STEP_RX_BURST_CYCLES (measured
   under the flood with replies going out: the step with the link minus the step without,
   593 cycles at 5 kHz, against 646 when the receiver kept only two). While a reply goes
   out a step takes at least these plus what the UART holds, six bytes: the host waits for
   a reply before its next command (whose bytes therefore arrive after the reply's last
   one, which the poll sends, not this interrupt), and a command sent meanwhile may lose
   bytes (counted) and go unanswered. */
#define OBSCTL_FW_RX_STEP_RESERVE_BYTES 3u
_Static_assert(OBSCTL_FW_RX_STEP_RESERVE_BYTES >= 1u && OBSCTL_FW_RX_STEP_RESERVE_BYTES < OBSCTL_FW_RX_STEP_BYTES,
               "the receiver keeps part of the step's budget");
_Static_assert(OBSCTL_FW_RX_STEP_BYTES + OBSCTL_FW_UART_RX_HELD >= OBSCTL_PROTO_MAX_CMD_WIRE_BYTES + 1u,
               "a step must be able to receive a whole command and its leading delimiter");
_Static_assert(OBSCTL_FW_RX_STEP_BYTES >= 1u && OBSCTL_FW_RX_STEP_BYTES <= 255u, "the step's RX budget is a byte, 0 = none");


/* A step's cycles from its tick: 16 bits when two ticks fit them (an overrun's figure
   is at most one tick more), saving the tick interrupt's 32-bit compares. */
#if OBSCTL_TICK_CYCLES * 2UL <= 65535UL
typedef uint16_t obsctl_fw_cycles_t;
#else
typedef uint32_t obsctl_fw_cycles_t;
#endif

/* How the main firmware empties its TX slots (obsctl_uart.h, obsctl_uart_tx_service):
   1, the data-register-empty interrupt, granted only the bytes whose interrupts all end
   before the next tick, so none lands in a loop step; 0, polled by the main loop. The
   interrupt keeps the line busy (a poll finds the UART empty up to a pass of the main loop
   late, and the UART takes a byte only once the last is on the line: every cycle of that
   is line time lost) but costs ~70 cycles a byte against ~20 polled: where the main loop
   has ~10,000 cycles a tick to spare (1 kHz) the line is the limit and this wins; at 5 kHz
   (~700) the CPU is, and polling stays. */
#ifndef OBSCTL_FW_TX_INTERRUPT
#define OBSCTL_FW_TX_INTERRUPT (OBSCTL_TICK_CYCLES >= 8000UL)
#endif
/* Cycles a byte takes on the line, counted with the 11 bits a byte simavr charges (one
   more than 8N1 sends: a board's line is faster, never slower). */
#define OBSCTL_FW_UART_BYTE_CYCLES \
  (11UL * (OBSCTL_UART_UBRR + 1UL) * (OBSCTL_UART_U2X ? 8UL : 16UL))
/* Cycles before a tick that no TX interrupt may reach into: the interrupt's own length,
   with room for the main loop to be between reading the timer and granting. */
#define OBSCTL_FW_TX_TICK_MARGIN_CYCLES 300UL

/* The link's quiet window (obsctl_uart.h, obsctl_uart_quiet_ticks): about 1 ms, the time
   a host that answers at once needs to send its next command after a reply (a command is
   at most 10 byte times, 1.8k cycles), plus the main loop's pass that pops its bytes;
   two ticks at least, since the current tick may have just begun. */
#define OBSCTL_FW_LINK_QUIET_TICKS (OBSCTL_RATE_HZ / 1000UL + 1UL < 2UL ? 2UL : OBSCTL_RATE_HZ / 1000UL + 1UL)
_Static_assert(OBSCTL_FW_LINK_QUIET_TICKS < 128u, "the quiet window is compared in a byte of ticks");

/* Bytes stuffed in one call of the stuffer (obsctl_link.c). Polled, half a SAMPLE: the
   stuffer polls the UART between two bytes itself (obsctl_uart_poll.h), so the line is
   fed without the call's state saved and restored every few bytes (2-byte chunks cost
   ~83 cycles a byte sent at 5 kHz, a whole frame in one call ~39: `make -f Makefile.avr
   profile`), and between two chunks a sample gives way to a reply (a chunk is then the
   longest a reply waits for the stuffer, ~1,300 cycles). With the interrupt, 16 (the calls
   between chunks are overhead). main.c asks for four chunks a call (the count is a byte). */
#define OBSCTL_FW_STUFF_CHUNK_BYTES (OBSCTL_FW_TX_INTERRUPT ? 16u : 63u)
/* Ticks between two PWM channel updates (one channel at a time, round robin): updates
   at about 1 kHz whatever the loop's rate. The RC filters average over 129 ms; at 5 kHz
   a channel every tick (~260 cycles, the profile build of 11e31a5) took a third of the
   main loop's time. */
#define OBSCTL_FW_PWM_TICKS (OBSCTL_RATE_HZ >= 2000UL ? OBSCTL_RATE_HZ / 1000UL : 1UL)
_Static_assert(OBSCTL_FW_PWM_TICKS < 256u, "PWM ticks are counted in a byte");


/* The loop may use 80 % of a tick for its step and the interrupts that hit it; the
   rest is the main loop's. The highest rate a measured worst tick of c cycles sustains is
   this / c (STATUS_REPLY max_rate_hz). Makefile.avr refuses a build whose bare step
   (step-cycles under simavr) does not meet both:
   - step + LATENCY <= 80 % of the tick: LATENCY is what a whole tick interrupt takes
     above the bare step while the firmware streams and receives nothing: the entry and
     register saves, the step inlined into the interrupt against step-cycles' harness, the
     bookkeeping, the restores and RETI. Measured as simavr's compare match to RETI
     (CTests firmware_reference_test and firmware_reference_test_at_5khz) minus
     step-cycles' max, per scenario: 296-314 at 1 kHz, 279-321 at 5 kHz
     (docs/benchmarks.md; `make -f Makefile.avr ... bench` against step-cycles); 340;
   - step + LATENCY + RX_BURST <= the tick: the RX interrupts a step may take
     (OBSCTL_FW_RX_STEP_BYTES of them, nested in the tick's, and one already running at
     the tick) may eat into the main loop's 20 %, but the tick still ends before the next
     one, so it is never an overrun, whatever arrives. Measured under 10 s of line-rate
     random bytes (tests/firmware FirmwareFloodTest): the step with RX minus the step
     without, 587-614 cycles at 5 kHz, 622-640 at 1 kHz (the DOR0 path marks where the
     bytes were lost, 6 cycles once a step); 640.
   Makefile.avr reads these lines with sed: keep each "#define NAME value". */
#define OBSCTL_FW_STEP_LATENCY_CYCLES 340UL
#define OBSCTL_FW_STEP_RX_BURST_CYCLES 640UL
/* What the tick interrupt spends after the step's figure is taken (its bookkeeping, the
   sample handoff, the register restores and RETI): the firmware measures a step from its
   tick to the step's end and cannot time its own RETI, so the highest rate it reports
   (STATUS max_rate_hz) is OBSCTL_FW_BUDGET_CYCLES_AT_1HZ / (max_cycles + this). Measured
   by simavr, compare match to RETI minus the firmware's max_cycles: 207-208 in every
   scenario at 5 kHz, 206-211 at 1 kHz (CTests firmware_reference_test_at_5khz and
   firmware_reference_test print both; 189-191 and up to 211 before the receive path's
   step budget); 220. firmware_reference_test fails if the rate this gives is above what
   simavr's count allows, or more than 5 % below it. */
#define OBSCTL_FW_TICK_EXIT_CYCLES 220UL
#define OBSCTL_FW_STEP_SHARE_PERCENT 80UL
#define OBSCTL_FW_BUDGET_CYCLES_AT_1HZ (OBSCTL_BOARD_F_CPU / 100UL * OBSCTL_FW_STEP_SHARE_PERCENT)

/* Start the loop at power-up instead of waiting for START (for a board with no host). */
#ifndef OBSCTL_FW_AUTOSTART
#define OBSCTL_FW_AUTOSTART 0
#endif

#endif
