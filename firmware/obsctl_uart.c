/* obsctl_uart.c - see obsctl_uart.h */
#include "obsctl_uart.h"

#include <avr/interrupt.h>
#include <avr/io.h>
#include <stddef.h>
#include <util/atomic.h>

#include "obsctl_fw_config.h"

_Static_assert(OBSCTL_FW_SLOT_BYTES <= 255, "a TX slot length must fit a byte");

typedef struct {
  uint8_t buf[OBSCTL_FW_SLOT_BYTES];
  uint8_t len;
} slot_t;

static slot_t slots[OBSCTL_FW_TX_SLOTS];
/* Free-running counters, index = counter % slots: all slots usable, no sentinel. */
static volatile uint8_t tx_head; /* written by the main loop only */
static volatile uint8_t tx_tail; /* written by the interrupt only */
static volatile uint8_t tx_budget;
/* Interrupt-only state: the frame being sent. */
static const uint8_t *tx_p;
static const uint8_t *tx_end;

static uint8_t rx_ring[OBSCTL_FW_RX_RING_BYTES];
volatile uint8_t obsctl_uart_rx_head; /* interrupt */
static volatile uint8_t rx_tail; /* main loop */
/* 8 bits, wrapping: a wider counter makes the interrupt save twice the registers.
   Lost bytes also show as malformed or CRC-failed frames, which are counted in full. */
volatile uint8_t obsctl_uart_rx_lost_count;

#define SLOT_MASK (OBSCTL_FW_TX_SLOTS - 1u)
#define RX_MASK (OBSCTL_FW_RX_RING_BYTES - 1u)
_Static_assert((OBSCTL_FW_TX_SLOTS & SLOT_MASK) == 0, "TX slots: a power of 2");
_Static_assert((OBSCTL_FW_RX_RING_BYTES & RX_MASK) == 0, "RX ring: a power of 2");

void obsctl_uart_init(void)
{
  /* No UCSR0B = 0 first: simavr 1.6 clears UDRE0 on a UCSR0B write with TXEN0 clear and
     never sets it again when TXEN0 comes back, which would stall the polled TX. */
  UCSR0A = (uint8_t)(OBSCTL_UART_U2X ? (1u << U2X0) : 0u);
  UCSR0C = (uint8_t)((1u << UCSZ01) | (1u << UCSZ00)); /* 8N1 */
  UBRR0H = (uint8_t)(OBSCTL_UART_UBRR >> 8);
  UBRR0L = (uint8_t)(OBSCTL_UART_UBRR & 0xFFu);
  UCSR0B = (uint8_t)((1u << RXEN0) | (1u << TXEN0) | (1u << RXCIE0));
}

ISR(USART_UDRE_vect)
{
  if (tx_p == tx_end) {
    const uint8_t t = tx_tail;
    if (t == tx_head || tx_budget == 0) {
      UCSR0B &= (uint8_t)~(1u << UDRIE0);
      return;
    }
    tx_p = slots[t & SLOT_MASK].buf;
    tx_end = tx_p + slots[t & SLOT_MASK].len;
  } else if (tx_budget == 0) {
    UCSR0B &= (uint8_t)~(1u << UDRIE0);
    return;
  }
  UDR0 = *tx_p++;
  tx_budget--;
  if (tx_p == tx_end) {
    tx_tail++; /* the last byte is in the UART: the slot is free */
  }
}

/* At 1 Mbaud line-rate input this runs every 176 cycles, so every cycle of it is ~90
   cycles a tick at 1 kHz (~18 at 5 kHz) taken from the step. avr-gcc's version of the
   four lines below saves ten registers (~70 cycles with entry and reti); this one saves
   four and SREG (~46). Same logic: store the byte if the ring has room, else count it. */
ISR(USART_RX_vect, ISR_NAKED)
{
  __asm__ volatile(
      "push r24\n\t"
      "in   r24, __SREG__\n\t"
      "push r24\n\t"
      "push r25\n\t"
      "push r30\n\t"
      "push r31\n\t"
      "lds  r25, %[udr]\n\t"
      "lds  r30, %[head]\n\t"
      "lds  r24, %[tail]\n\t"
      "mov  r31, r30\n\t"
      "sub  r31, r24\n\t"
      "cpi  r31, %[size]\n\t"
      "brsh 1f\n\t"
      "mov  r24, r30\n\t"
      "andi r30, %[mask]\n\t"
      "ldi  r31, 0\n\t"
      "subi r30, lo8(-(%[ring]))\n\t"
      "sbci r31, hi8(-(%[ring]))\n\t"
      "st   Z, r25\n\t"
      "subi r24, 0xFF\n\t"
      "sts  %[head], r24\n\t"
      "rjmp 2f\n"
      "1:\n\t"
      "lds  r24, %[lost]\n\t"
      "subi r24, 0xFF\n\t"
      "sts  %[lost], r24\n"
      "2:\n\t"
      "pop  r31\n\t"
      "pop  r30\n\t"
      "pop  r25\n\t"
      "pop  r24\n\t"
      "out  __SREG__, r24\n\t"
      "pop  r24\n\t"
      "reti\n\t"
      :
      : [udr] "n"(_SFR_MEM_ADDR(UDR0)), [head] "i"(&obsctl_uart_rx_head), [tail] "i"(&rx_tail), [lost] "i"(&obsctl_uart_rx_lost_count),
        [ring] "i"(rx_ring), [size] "M"(OBSCTL_FW_RX_RING_BYTES), [mask] "M"(RX_MASK));
}

uint8_t *obsctl_uart_tx_claim(uint8_t reserve)
{
  const uint8_t h = tx_head;
  if ((uint8_t)(h - tx_tail) + reserve >= OBSCTL_FW_TX_SLOTS) {
    return NULL;
  }
  return slots[h & SLOT_MASK].buf;
}

void obsctl_uart_tx_commit(uint8_t len)
{
  const uint8_t h = tx_head;
  slots[h & SLOT_MASK].len = len;
  tx_head = (uint8_t)(h + 1u);
}

/* The UDRE interrupt's job without the interrupt: ~20 cycles a byte against the
   interrupt's ~70 (prologue, epilogue, budget), and never inside a loop step. */
void obsctl_uart_tx_poll(void)
{
  const uint8_t *p = tx_p;
  if (!(UCSR0A & (1u << UDRE0))) {
    return;
  }
  if (p == tx_end) {
    const uint8_t t = tx_tail;
    if (t == tx_head) {
      return;
    }
    p = slots[t & SLOT_MASK].buf;
    tx_end = p + slots[t & SLOT_MASK].len;
  }
  UDR0 = *p++;
  if (p == tx_end) {
    tx_tail++; /* the last byte is in the UART: the slot is free */
  }
  tx_p = p;
}

void obsctl_uart_tx_grant(uint8_t bytes)
{
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE)
  {
    tx_budget = bytes;
    if (bytes != 0 && (tx_head != tx_tail || tx_p != tx_end)) {
      UCSR0B |= (uint8_t)(1u << UDRIE0);
    }
  }
}

uint8_t obsctl_uart_rx_pop(uint8_t *b)
{
  const uint8_t t = rx_tail;
  if (t == obsctl_uart_rx_head) {
    return 0;
  }
  *b = rx_ring[t & RX_MASK];
  rx_tail = (uint8_t)(t + 1u);
  return 1;
}
