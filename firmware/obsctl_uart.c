/* obsctl_uart.c - see obsctl_uart.h */
#include "obsctl_uart.h"

#include <avr/interrupt.h>
#include <avr/io.h>
#include <stddef.h>
#include <util/atomic.h>

#include "obsctl_app.h"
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
/* The reply buffer: one frame, sent before any slot not yet started. reply_len is set by
   the main loop (commit) and cleared by the transmitter once the reply's last byte is in
   the UART; 0 = free. */
static uint8_t reply_buf[OBSCTL_FW_SLOT_BYTES];
static volatile uint8_t reply_len;
volatile uint8_t obsctl_uart_tx_reply_coming;
/* The link's quiet window (obsctl_uart.h): 0 = none (the HIL firmware); the tick count's low
   byte at the link's last activity, written by the main loop (a byte popped) and by the
   transmitter (a reply's last byte in the UART): single bytes, last writer wins. */
uint8_t obsctl_uart_quiet_ticks;
static volatile uint8_t link_busy_at;
/* Set with link_busy_at, cleared once the window has passed (so that the byte of ticks
   cannot wrap back into it). */
static volatile uint8_t link_busy;
/* Set by the polled transmitter when it found nothing it may start; cleared when a frame
   is committed and by every obsctl_uart_tx_service() (the main loop's, which notices the
   quiet window's end), so that the stuffer's poll between two bytes skips the frame
   search while the slots are held (obsctl_uart_poll.h). */
volatile uint8_t obsctl_uart_tx_parked;
/* The polled firmware's hurry: set while a reply waits or goes out (the interrupt sends
   then, the poll does nothing); what the step's end sets in UCSR0B for it. */
static volatile uint8_t tx_hurry;
volatile uint8_t obsctl_uart_tx_step_udrie;
/* Transmitter state: the frame being sent, and whether it is the reply. */
static const uint8_t *tx_p;
static const uint8_t *tx_end;
static uint8_t tx_is_reply;

/* The ring holds OBSCTL_FW_RX_RING_BYTES - 1 bytes: the slot at the head is always free,
   and its loss mark (rx_lost) is the full ring's to write. */
static uint8_t rx_ring[OBSCTL_FW_RX_RING_BYTES];
static volatile uint8_t obsctl_uart_rx_head; /* interrupt */
static volatile uint8_t rx_tail;             /* main loop */
/* Per slot, what was lost just before the byte stored there, by the full ring: 0 nothing,
   RX_LOST_BYTES bytes, RX_LOST_FRAME_END bytes of which the last was a delimiter (the
   frame they cut ended there, and this byte starts a whole one). Written by the interrupt
   into the free slot at the head while the ring is full, cleared by the main loop as it
   pops the slot. */
#define RX_LOST_BYTES 1u
#define RX_LOST_FRAME_END 2u
static volatile uint8_t rx_lost[OBSCTL_FW_RX_RING_BYTES];
/* Bytes the interrupt may still take in the loop step running or the next one (counted
   only while TIMSK1 is clear, i.e. in a step; refilled at each step's end). */
volatile uint8_t obsctl_uart_rx_step_budget = OBSCTL_FW_RX_STEP_BYTES;
/* The interrupt's counts, 32 bits: only their rare paths pay for the carries. */
volatile uint32_t obsctl_uart_rx_dropped;
volatile uint32_t obsctl_uart_rx_overruns;
/* Main loop only. */
static uint32_t rx_taken;
/* Where the UART last lost bytes (DOR0): the ring index (head count) of the byte read
   with the flag, written on that rare path only; the low byte of the overrun count tells
   the main loop that it is a new loss. (A full ring's drops are marked per slot,
   rx_lost.) */
static volatile uint8_t rx_loss_at;
static uint8_t rx_loss_seen_overruns;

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

/* Whether no TX slot may start now: a reply is on its way, or the link is not quiet
   (obsctl_uart.h: bytes wait in the RX ring, or the last activity was under
   obsctl_uart_quiet_ticks ticks ago). */
static inline uint8_t slots_held(void)
{
  const uint8_t q = obsctl_uart_quiet_ticks;
  if (obsctl_uart_tx_reply_coming) {
    return 1;
  }
  if (q == 0) {
    return 0;
  }
  if (rx_tail != obsctl_uart_rx_head) {
    return 1;
  }
  if (link_busy) {
    if ((uint8_t)(obsctl_app_tick8() - link_busy_at) < q) {
      return 1;
    }
    link_busy = 0;
  }
  return 0;
}

/* The link was active just now (a byte popped, a reply's last byte in the UART). */
static inline void link_activity(void)
{
  link_busy_at = obsctl_app_tick8();
  link_busy = 1;
}

uint8_t obsctl_uart_tx_slots_held(void)
{
  return slots_held();
}

/* At a frame boundary: the next frame to send, the reply first; 0 when there is none.
   Transmitter context only (the interrupt, or the main loop that polls). */
static inline uint8_t next_frame(void)
{
  const uint8_t t = tx_tail;
  if (reply_len != 0) {
    tx_p = reply_buf;
    tx_end = reply_buf + reply_len;
    tx_is_reply = 1;
    return 1;
  }
  if (t == tx_head || slots_held()) {
    return 0;
  }
  tx_p = slots[t & SLOT_MASK].buf;
  tx_end = tx_p + slots[t & SLOT_MASK].len;
  tx_is_reply = 0;
  return 1;
}

/* The frame's last byte is in the UART: its buffer is free. */
static inline void frame_sent(void)
{
  if (tx_is_reply) {
    reply_len = 0;
    link_activity();
  } else {
    tx_tail++;
  }
}

#if OBSCTL_FW_TX_INTERRUPT
ISR(USART_UDRE_vect)
{
  if (tx_budget == 0 || (tx_p == tx_end && !next_frame())) {
    UCSR0B &= (uint8_t)~(1u << UDRIE0);
    return;
  }
  UDR0 = *tx_p++;
  tx_budget--;
  if (tx_p == tx_end) {
    frame_sent();
  }
}
#else
/* The polled firmware's hurry (obsctl_uart.h): the interrupt sends while a reply waits
   or goes out, also during a loop step (TIMSK1 clear), there from the receive
   interrupt's budget for the step, of which it leaves OBSCTL_FW_RX_STEP_RESERVE_BYTES to
   the receiver: the two together stay within the step's link allowance. */
ISR(USART_UDRE_vect)
{
  if (tx_p == tx_end && !next_frame()) {
    /* Nothing it may start yet (the reply being stuffed): committing it re-arms this. */
    UCSR0B &= (uint8_t)~(1u << UDRIE0);
    obsctl_uart_tx_step_udrie = 0;
    return;
  }
  if (TIMSK1 == 0) {
    const uint8_t b = obsctl_uart_rx_step_budget;
    if (b <= OBSCTL_FW_RX_STEP_RESERVE_BYTES) {
      UCSR0B &= (uint8_t)~(1u << UDRIE0); /* back at the step's end */
      return;
    }
    obsctl_uart_rx_step_budget = (uint8_t)(b - 1u);
  }
  if (tx_is_reply && tx_p + 1 == tx_end) {
    /* The reply's last byte is the main loop's to send (the poll again): the host's next
       command can only start once it has left, so it never arrives in a step whose budget
       this interrupt has drawn on. */
    UCSR0B &= (uint8_t)~(1u << UDRIE0);
    obsctl_uart_tx_step_udrie = 0;
    tx_hurry = 0;
    return;
  }
  UDR0 = *tx_p++;
  if (tx_p == tx_end) {
    frame_sent();
  }
}

void obsctl_uart_tx_hurry(void)
{
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE)
  {
    tx_hurry = 1;
    obsctl_uart_tx_step_udrie = (uint8_t)(1u << UDRIE0);
    UCSR0B |= (uint8_t)(1u << UDRIE0);
  }
}
#endif

/* At 1 Mbaud line-rate input this runs every 176 cycles, so every cycle of it is ~90
   cycles a tick at 1 kHz (~18 at 5 kHz). avr-gcc's version saves ten registers (~70
   cycles with entry and reti); this one saves four and SREG. What it does:
   - DOR0 (read before UDR0, which it describes) set: the UART lost bytes since the last
     read, counted in obsctl_uart_rx_overruns;
   - in a loop step (TIMSK1 clear: the tick interrupt masks its own vector while its step
     runs) the budget is counted down, and when it is spent the interrupt masks itself
     (RXCIE0) until the tick interrupt ends the step: the bytes of
     the rest of the step wait in the UART's two-byte buffer and shift register, and the
     ones after those are lost by the UART (DOR0). So a step pays for at most
     OBSCTL_FW_RX_STEP_BYTES of these, whatever the line carries;
   - the byte goes into the ring; a full ring drops it instead (counted in
     obsctl_uart_rx_dropped) and marks the free slot at the head, where the next byte
     will be stored, with the loss and whether the byte dropped was a delimiter: nothing
     that reached the ring is lost, so a burst that overflows it loses only the frames
     with a byte that did not fit;
   - DOR0 also notes where it is in the stream (rx_loss_at, 6 cycles on that path), so
     that the main loop knows which frame lost bytes. */
ISR(USART_RX_vect, ISR_NAKED)
{
  __asm__ volatile(
      "push r24\n\t"
      "in   r24, __SREG__\n\t"
      "push r24\n\t"
      "push r25\n\t"
      "push r30\n\t"
      "push r31\n\t"
      "lds  r24, %[ucsra]\n\t"
      "lds  r25, %[udr]\n\t"
      "sbrc r24, %[dor]\n\t"
      "rjmp 5f\n"
      "1:\n\t"
      "lds  r24, %[timsk]\n\t"
      "tst  r24\n\t"
      "brne 2f\n\t"
      "lds  r24, %[budget]\n\t"
      "dec  r24\n\t"
      "sts  %[budget], r24\n\t"
      "brne 2f\n\t"
      "lds  r24, %[ucsrb]\n\t"
      "andi r24, %[norxcie]\n\t"
      "sts  %[ucsrb], r24\n"
      "2:\n\t"
      "lds  r30, %[head]\n\t"
      "lds  r24, %[tail]\n\t"
      "mov  r31, r30\n\t"
      "sub  r31, r24\n\t"
      "cpi  r31, %[size] - 1\n\t"
      "brsh 6f\n"
      "3:\n\t"
      "mov  r24, r30\n\t"
      "andi r30, %[mask]\n\t"
      "ldi  r31, 0\n\t"
      "subi r30, lo8(-(%[ring]))\n\t"
      "sbci r31, hi8(-(%[ring]))\n\t"
      "st   Z, r25\n\t"
      "subi r24, 0xFF\n\t"
      "sts  %[head], r24\n"
      "4:\n\t"
      "pop  r31\n\t"
      "pop  r30\n\t"
      "pop  r25\n\t"
      "pop  r24\n\t"
      "out  __SREG__, r24\n\t"
      "pop  r24\n\t"
      "reti\n"
      /* Ring full: the byte is dropped, the free slot at the head marked (RX_LOST_BYTES,
         or RX_LOST_FRAME_END when the byte was a delimiter), the drop counted. */
      "6:\n\t"
      "ldi  r24, %[lostbytes]\n\t"
      "cpse r25, __zero_reg__\n\t"
      "rjmp 7f\n\t"
      "ldi  r24, %[lostend]\n"
      "7:\n\t"
      "andi r30, %[mask]\n\t"
      "ldi  r31, 0\n\t"
      "subi r30, lo8(-(%[lost]))\n\t"
      "sbci r31, hi8(-(%[lost]))\n\t"
      "st   Z, r24\n\t"
      "lds  r24, %[drop]\n\t"
      "inc  r24\n\t"
      "sts  %[drop], r24\n\t"
      "brne 4b\n\t"
      "lds  r24, %[drop]+1\n\t"
      "inc  r24\n\t"
      "sts  %[drop]+1, r24\n\t"
      "brne 4b\n\t"
      "lds  r24, %[drop]+2\n\t"
      "inc  r24\n\t"
      "sts  %[drop]+2, r24\n\t"
      "brne 4b\n\t"
      "lds  r24, %[drop]+3\n\t"
      "inc  r24\n\t"
      "sts  %[drop]+3, r24\n\t"
      "rjmp 4b\n"
      /* DOR0: the byte read follows the ones lost; one more overrun (32 bits, the carry
         by hand), then on as usual (after the full ring's path, which is the flood's:
         its branches stay short, these go through 9). */
      "5:\n\t"
      "lds  r24, %[head]\n\t"
      "sts  %[lossat], r24\n\t"
      "lds  r24, %[ovr]\n\t"
      "inc  r24\n\t"
      "sts  %[ovr], r24\n\t"
      "brne 9f\n\t"
      "lds  r24, %[ovr]+1\n\t"
      "inc  r24\n\t"
      "sts  %[ovr]+1, r24\n\t"
      "brne 9f\n\t"
      "lds  r24, %[ovr]+2\n\t"
      "inc  r24\n\t"
      "sts  %[ovr]+2, r24\n\t"
      "brne 9f\n\t"
      "lds  r24, %[ovr]+3\n\t"
      "inc  r24\n\t"
      "sts  %[ovr]+3, r24\n\t"
      "9:\n\t"
      "rjmp 1b\n\t"
      :
      : [ucsra] "n"(_SFR_MEM_ADDR(UCSR0A)), [udr] "n"(_SFR_MEM_ADDR(UDR0)), [dor] "I"(DOR0),
        [ucsrb] "n"(_SFR_MEM_ADDR(UCSR0B)), [timsk] "n"(_SFR_MEM_ADDR(TIMSK1)), [norxcie] "M"((uint8_t)~(1u << RXCIE0)),
        [budget] "i"(&obsctl_uart_rx_step_budget), [head] "i"(&obsctl_uart_rx_head), [tail] "i"(&rx_tail),
        [ovr] "i"(&obsctl_uart_rx_overruns), [drop] "i"(&obsctl_uart_rx_dropped), [ring] "i"(rx_ring),
        [lossat] "i"(&rx_loss_at), [lost] "i"(rx_lost), [lostbytes] "M"(RX_LOST_BYTES),
        [lostend] "M"(RX_LOST_FRAME_END),
        [size] "M"(OBSCTL_FW_RX_RING_BYTES), [mask] "M"(RX_MASK));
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
  obsctl_uart_tx_parked = 0;
}

uint8_t *obsctl_uart_tx_claim_reply(void)
{
  return reply_len == 0 ? reply_buf : NULL;
}

void obsctl_uart_tx_commit_reply(uint8_t len)
{
  reply_len = len;
  obsctl_uart_tx_reply_coming = 0;
  obsctl_uart_tx_parked = 0;
}

/* The UDRE interrupt's job without the interrupt: ~20 cycles a byte against the
   interrupt's ~70 (prologue, epilogue, budget), and never inside a loop step. */
void obsctl_uart_tx_poll(void)
{
  if (!(UCSR0A & (1u << UDRE0))) {
    return;
  }
  if (tx_hurry) {
    obsctl_uart_tx_parked = 1; /* the interrupt sends: the stuffer need not look */
    return;
  }
  if (tx_p == tx_end && !next_frame()) {
    obsctl_uart_tx_parked = 1;
    return;
  }
  UDR0 = *tx_p++;
  if (tx_p == tx_end) {
    frame_sent();
  }
}

#if OBSCTL_FW_TX_INTERRUPT
/* A grant of b bytes ends with the interrupt that finds the budget spent, b byte times
   after the grant: so b byte times plus the margin must fit before the next tick. Timer1
   is read with interrupts off (the tick interrupt reads it too), the grant computed with
   them on, and made only if no tick came or is due meanwhile (OCF1A: its step runs as soon
   as interrupts are back on). The quotient by a reciprocal rounded down, never above the
   true one: no division. */
#define TX_BYTES_PER_CYCLE_Q16 (65536UL / OBSCTL_FW_UART_BYTE_CYCLES)
void obsctl_uart_tx_service(void)
{
  uint16_t count;
  uint8_t t;
  uint32_t left;
  uint8_t n;
  if ((UCSR0B & (1u << UDRIE0)) ||
      (tx_p == tx_end && reply_len == 0 && (tx_head == tx_tail || slots_held()))) {
    return;
  }
  t = obsctl_app_tick8();
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE)
  {
    count = TCNT1;
  }
  left = ((uint32_t)OBSCTL_TICK_TOP - count) * OBSCTL_TICK_PRESCALER;
  if (left <= OBSCTL_FW_TX_TICK_MARGIN_CYCLES + OBSCTL_FW_UART_BYTE_CYCLES) {
    return;
  }
  left = ((left - OBSCTL_FW_TX_TICK_MARGIN_CYCLES) * TX_BYTES_PER_CYCLE_Q16) >> 16;
  n = (uint8_t)(left > 255u ? 255u : left);
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE)
  {
    if (t == obsctl_app_tick8() && !(TIFR1 & (1u << OCF1A))) {
      tx_budget = n;
      UCSR0B |= (uint8_t)(1u << UDRIE0);
    }
  }
}
#else
void obsctl_uart_tx_service(void)
{
  obsctl_uart_tx_parked = 0;
  obsctl_uart_tx_poll();
}
#endif

void obsctl_uart_tx_grant(uint8_t bytes)
{
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE)
  {
    tx_budget = bytes;
    if (bytes != 0 && (tx_head != tx_tail || tx_p != tx_end || reply_len != 0)) {
      UCSR0B |= (uint8_t)(1u << UDRIE0);
    }
  }
}

uint8_t obsctl_uart_rx_waiting(void)
{
  return rx_tail != obsctl_uart_rx_head;
}

uint8_t obsctl_uart_rx_pop_checked(uint8_t *b, uint8_t *after_loss)
{
  uint8_t got = 0;
  uint8_t lost = 0;
  /* Interrupts off for these few cycles, so that the overrun mark and its count are read
     together (the counter's low byte: a byte, read as such, little-endian). A slot's loss
     mark is not the interrupt's to write while the slot holds a byte. */
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE)
  {
    const uint8_t t = rx_tail;
    if (t != obsctl_uart_rx_head) {
      const uint8_t mark = rx_lost[t & RX_MASK];
      rx_lost[t & RX_MASK] = 0;
      if (mark == RX_LOST_FRAME_END) {
        /* The delimiter the ring dropped last, in its place: it ends the frame the loss
           cut, and the byte stored after it, popped next, starts a whole frame. */
        *b = 0;
        lost = 1;
      } else {
        *b = rx_ring[t & RX_MASK];
        rx_tail = (uint8_t)(t + 1u);
        got = 1;
        lost = mark;
      }
      if (t == rx_loss_at && got) {
        const uint8_t o = *(const volatile uint8_t *)&obsctl_uart_rx_overruns;
        if (o != rx_loss_seen_overruns) {
          rx_loss_seen_overruns = o;
          lost = 1;
        }
      }
    }
  }
  if (got | lost) {
    link_activity();
  }
  rx_taken += got;
  *after_loss = lost;
  return got | lost;
}

void obsctl_uart_rx_skip_frame(void)
{
  uint8_t t = rx_tail;
  uint8_t n = 0;
  /* No lock: the interrupt writes only the slot at the head (its byte, then the head; a
     full ring's mark into the free one), never one this reads; the tail is a byte, so it
     sees the slot freed at once. Only the overrun mark and its count go together. */
  /* At most a ring's worth a call (the count is a byte; the ring refills as it goes). */
  while (t != obsctl_uart_rx_head && n < OBSCTL_FW_RX_RING_BYTES) {
    const uint8_t i = (uint8_t)(t & RX_MASK);
    if (rx_ring[i] == 0 || rx_lost[i] == RX_LOST_FRAME_END) {
      break;
    }
    rx_lost[i] = 0;
    if (t == rx_loss_at) {
      ATOMIC_BLOCK(ATOMIC_RESTORESTATE)
      {
        if (t == rx_loss_at) {
          rx_loss_seen_overruns = *(const volatile uint8_t *)&obsctl_uart_rx_overruns;
        }
      }
    }
    t++;
    rx_tail = t;
    n++;
  }
  if (n != 0) {
    rx_taken += n;
    link_activity();
  }
}

uint8_t obsctl_uart_rx_pop(uint8_t *b)
{
  uint8_t lost;
  return obsctl_uart_rx_pop_checked(b, &lost);
}

void obsctl_uart_rx_counts(uint32_t *taken, uint32_t *dropped, uint32_t *overruns)
{
  *taken = rx_taken;
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE)
  {
    *dropped = obsctl_uart_rx_dropped;
    *overruns = obsctl_uart_rx_overruns;
  }
}
