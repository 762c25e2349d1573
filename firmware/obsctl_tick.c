/* obsctl_tick.c - see obsctl_tick.h */
#include "obsctl_tick.h"

#include <avr/interrupt.h>
#include <avr/io.h>
#include <util/atomic.h>

#include "obsctl_fw_config.h"

volatile uint16_t obsctl_tick_ticks;

void obsctl_tick_init(void)
{
  TCCR1A = 0;
  TCCR1B = 0;
  TCNT1 = 0;
  OCR1A = (uint16_t)OBSCTL_TICK_TOP;
  TIFR1 = (uint8_t)(1u << OCF1A);
  TIMSK1 = (uint8_t)(1u << OCIE1A);
  /* WGM12: CTC on OCR1A; starting the clock last makes tick 0 a full period. */
  TCCR1B = (uint8_t)((1u << WGM12) | OBSCTL_TICK_CS_BITS);
}

uint16_t obsctl_tick_count(void)
{
  uint16_t n;
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE)
  {
    n = obsctl_tick_ticks;
  }
  return n;
}

uint32_t obsctl_tick_cycles_since(uint16_t since)
{
  {
    /* Within the tick, as the HIL loop mostly asks: TCNT1 alone (~30 cycles of the ~100). */
    uint16_t t;
    uint8_t same;
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE)
    {
      t = TCNT1;
      same = (uint8_t)((uint8_t)obsctl_tick_ticks == (uint8_t)since && !(TIFR1 & (1u << OCF1A)));
    }
    if (same) {
      return (uint32_t)t * OBSCTL_TICK_PRESCALER;
    }
  }
  uint16_t n;
  uint16_t t;
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE)
  {
    t = TCNT1;
    n = obsctl_tick_ticks;
    if (TIFR1 & (1u << OCF1A)) {
      /* The counter wrapped but the interrupt has not run: count that tick and take
         TCNT1 again, after the wrap. */
      n++;
      t = TCNT1;
    }
  }
  {
    /* Whole ticks by addition: the caller asks about its own tick or one just past, and
       a 32-bit multiply would cost ~100 cycles on every call. The prescaler is a power
       of 2: a shift. */
    uint16_t whole = (uint16_t)(n - since);
    uint32_t c = (uint32_t)t * OBSCTL_TICK_PRESCALER;
    while (whole != 0) {
      c += OBSCTL_TICK_CYCLES;
      whole--;
    }
    return c;
  }
}

