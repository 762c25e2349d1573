/*
  obsctl_uart.h - UART0, interrupt-driven both ways, never blocking

  TX is a ring of whole-frame slots (one writer, the main loop; one reader, the
  data-register-empty interrupt). A frame is encoded straight into a claimed slot
  (the protocol's writer stuffs in place), so a slot stays busy until its last byte
  is in the UART. With no free slot the caller drops the frame and counts it.

  Two ways to empty the slots; a firmware uses one of them, never both:
  - obsctl_uart_tx_poll(), called from the main loop, puts one byte in UDR0 when it is
    free: no interrupt at all, so nothing of TX runs during a loop step
    (the main firmware, at 5 kHz: a tick is 18 byte times and the data-register-empty
    interrupt's ~70 cycles a byte would not fit);
  - obsctl_uart_tx_grant(): the data-register-empty interrupt sends as many bytes as
    the main loop grants, e.g. what fits in the rest of the tick after its work.

  RX: the receive interrupt only pushes bytes into a ring; the main loop pops them.
*/
#ifndef OBSCTL_UART_H
#define OBSCTL_UART_H

#include <stdint.h>

void obsctl_uart_init(void);

/* A free TX slot of OBSCTL_FW_SLOT_BYTES, or NULL unless more than `reserve` slots
   are free (samples keep one back for replies, so a host can always talk to a loop
   that streams faster than the line). Fill it, then commit; claiming again without
   committing returns the same slot. */
uint8_t *obsctl_uart_tx_claim(uint8_t reserve);
void obsctl_uart_tx_commit(uint8_t len);

/* One byte into UDR0 if it is empty and a committed frame has bytes left. */
void obsctl_uart_tx_poll(void);

/* Lets the interrupt send up to `bytes` from now on (replacing any unused grant). */
void obsctl_uart_tx_grant(uint8_t bytes);

/* 1 and *b when a received byte is waiting. */
uint8_t obsctl_uart_rx_pop(uint8_t *b);

/* Bytes received since init, kept or lost, wrapping: a change says bytes arrived (the
   tick interrupt keeps the steps they hit apart), where bytes merely waiting in the ring
   do not. Lost bytes (the ring full) break frames, which STATUS counts. */
extern volatile uint8_t obsctl_uart_rx_head;
extern volatile uint8_t obsctl_uart_rx_lost_count;
static inline uint8_t obsctl_uart_rx_arrived(void)
{
  return (uint8_t)(obsctl_uart_rx_head + obsctl_uart_rx_lost_count);
}

#endif
