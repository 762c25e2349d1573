/*
  obsctl_uart.h - UART0, interrupt-driven both ways, never blocking

  TX is a ring of whole-frame slots (one writer, the main loop; one reader, the
  transmitter) and one reply buffer, which the transmitter starts ahead of any slot not
  yet started. A frame is encoded straight into a claimed slot (the protocol's writer
  stuffs in place), so a slot stays busy until its last byte is in the UART. With no free
  slot the caller drops the frame and counts it.

  Two ways to empty them; a firmware uses one of them, never both:
  - obsctl_uart_tx_service() from the main loop (the main firmware): the data-register-
    empty interrupt granted only the bytes whose interrupts end before the next tick
    (OBSCTL_FW_TX_INTERRUPT), or, where a tick leaves too few cycles for ~70 a byte
    (5 kHz), obsctl_uart_tx_poll(): one byte into UDR0 when it is free. Either way nothing
    of TX runs during a loop step;
  - obsctl_uart_tx_grant(): the interrupt sends as many bytes as the main loop grants,
    e.g. what fits in the rest of the tick after its work (the HIL firmware).

  RX: the receive interrupt only pushes bytes into a ring; the main loop pops them. A
  loop step pays for at most OBSCTL_FW_RX_STEP_BYTES of its receive interrupts
  (obsctl_uart_rx_step_end): the loop's timing comes before the link's.
*/
#ifndef OBSCTL_UART_H
#define OBSCTL_UART_H

#include <avr/io.h>
#include <stdint.h>

#include "obsctl_fw_config.h"

void obsctl_uart_init(void);

/* A free TX slot of OBSCTL_FW_SLOT_BYTES, or NULL unless more than `reserve` slots
   are free. Fill it, then commit; claiming again without committing returns the same
   slot. (Replies have a buffer of their own, obsctl_uart_tx_claim_reply.) */
uint8_t *obsctl_uart_tx_claim(uint8_t reserve);
void obsctl_uart_tx_commit(uint8_t len);

/* The reply buffer (OBSCTL_FW_SLOT_BYTES), or NULL while the last reply is still going
   out. A committed reply is the next frame the transmitter starts, ahead of any slot that
   has not started: it waits for the frame on the line at most. */
uint8_t *obsctl_uart_tx_claim_reply(void);
void obsctl_uart_tx_commit_reply(uint8_t len);
/* Set by the main loop when a reply is on its way (produced, not yet committed): the
   transmitter then starts no TX slot, so that the reply does not wait behind a sample
   that started meanwhile (at 5 kHz one takes ~4 ms of the line); committing the reply
   clears it. */
extern volatile uint8_t obsctl_uart_tx_reply_coming;

/* The link's quiet window, in ticks (0, the default: none). While the host is talking
   (received bytes wait in the RX ring, or the last was popped under this many ticks ago)
   and for as long after a reply's last byte, no TX slot starts: a sample that started
   then would hold the line for its whole length ahead of the answer to the command the
   host is sending (a SAMPLE is ~4 ms of the line at 5 kHz, where TX moves only while
   the main loop runs). The main firmware sets it (obsctl_fw_config.h,
   OBSCTL_FW_LINK_QUIET_TICKS); samples that wait meanwhile may be dropped, counted. */
extern uint8_t obsctl_uart_quiet_ticks;

/* The polled firmware (OBSCTL_FW_TX_INTERRUPT 0) while a reply waits or goes out: the
   data-register-empty interrupt sends instead of the poll, until the reply's last byte
   is in the UART, and also during loop steps, each byte there taken from the step's link
   budget (obsctl_uart_rx_step_budget, shared with the receiver, which keeps
   OBSCTL_FW_RX_STEP_RESERVE_BYTES of it): a reply (and the frame on the line ahead of
   it) goes at the line's rate instead of the main loop's ~4 bytes a tick. Called by the
   link when a reply is produced and when it is committed. */
void obsctl_uart_tx_hurry(void);
/* (1 << UDRIE0) while the hurry's interrupt is armed, else 0: what obsctl_uart_rx_step_end
   sets back in UCSR0B. */
extern volatile uint8_t obsctl_uart_tx_step_udrie;

/* Whether a TX slot that has not started may start now (0) or is held (1): a reply is on
   its way, or the link is not quiet (obsctl_uart_quiet_ticks). */
uint8_t obsctl_uart_tx_slots_held(void);

/* One byte into UDR0 if it is empty and a committed frame has bytes left. */
void obsctl_uart_tx_poll(void);

/* The main firmware's TX, called from the main loop as often as it can: with
   OBSCTL_FW_TX_INTERRUPT, grants the interrupt the bytes that fit before the next tick
   (none when a tick is due), else obsctl_uart_tx_poll(). */
void obsctl_uart_tx_service(void);

/* Lets the interrupt send up to `bytes` from now on (replacing any unused grant). */
void obsctl_uart_tx_grant(uint8_t bytes);

/* Whether a received byte is waiting (a single-byte read: no lock). */
uint8_t obsctl_uart_rx_waiting(void);

/* 1 and *b when a received byte is waiting. */
uint8_t obsctl_uart_rx_pop(uint8_t *b);
/* The same, and *after_loss = 1 when bytes were lost just before this one: the full ring
   dropped the bytes that came after its predecessor, or the UART overran (DOR0) before
   it. Where the last byte the ring dropped was a delimiter, a 0 stands in its place
   first (after_loss = 1, not counted as a byte taken): the frame the loss cut ends there
   and the next one decodes whole. Of the overruns only the latest one's place is kept,
   so one whose place a later one took before its byte was popped goes unnoticed here
   (still counted below; the frame it cut then fails its CRC). */
uint8_t obsctl_uart_rx_pop_checked(uint8_t *b, uint8_t *after_loss);

/* Takes the waiting bytes up to the next delimiter or loss, whichever comes first (that
   one stays, for the next pop), without handing them over: the rest of a frame already
   known to have lost bytes, which would be decoded only to be thrown away (~8 cycles a
   byte against ~70: after a flood the ring is full of such debris, and the host's command
   comes after it). Counted as bytes taken; a ring's worth at most a call. */
void obsctl_uart_rx_skip_frame(void);

/* Totals since init: bytes popped, bytes the full ring dropped (those that came while it
   was full) and the UART's data overruns (DOR0: one or more bytes lost each); consistent reads. */
void obsctl_uart_rx_counts(uint32_t *taken, uint32_t *dropped, uint32_t *overruns);

/* A loop step's bound on receiving. The tick interrupt clears TIMSK1 (its own vector)
   while its step runs, and that is what the receive interrupt takes for "in a step": there
   it takes OBSCTL_FW_RX_STEP_BYTES bytes at most, then masks itself until
   obsctl_uart_rx_step_end() (the UART holds the next three; later ones overrun and are
   counted). end() is called by the tick interrupt with interrupts off, after the step: it
   re-enables the receive interrupt and refills the budget for the next step. A firmware
   whose tick keeps TIMSK1 set receives without a limit. */
extern volatile uint8_t obsctl_uart_rx_step_budget;
/* Whether the receive interrupt took a byte in this step. */
static inline uint8_t obsctl_uart_rx_step_received(void)
{
  return obsctl_uart_rx_step_budget != OBSCTL_FW_RX_STEP_BYTES;
}
static inline void obsctl_uart_rx_step_end(void)
{
  obsctl_uart_rx_step_budget = OBSCTL_FW_RX_STEP_BYTES;
#if OBSCTL_FW_TX_INTERRUPT
  UCSR0B |= (uint8_t)(1u << RXCIE0);
#else
  UCSR0B |= (uint8_t)((1u << RXCIE0) | obsctl_uart_tx_step_udrie);
#endif
}

#endif
