/*
  obsctl_tick.h - the loop's clock: Timer1 in CTC mode at OBSCTL_RATE_HZ

  The interrupt only counts. The main loop runs a step per count and measures how
  long after its tick the step ended, from the count and TCNT1 (which restarts at
  every tick), so the figure includes the wait for the loop to notice and every
  interrupt that ran meanwhile.
*/
#ifndef OBSCTL_TICK_H
#define OBSCTL_TICK_H

#include <avr/interrupt.h>
#include <avr/io.h>
#include <stdint.h>

#include "obsctl_fw_config.h"

void obsctl_tick_init(void);

/* Whether the next tick is less than OBSCTL_FW_IDLE_GUARD_CYCLES away: the idle loop then
   takes no more work (a byte to decode or send), so that the step starts within a few
   cycles of its tick instead of after whatever the loop had begun. Only the main loop
   touches Timer1's 16-bit registers, so TCNT1 needs no atomic read here. */
static inline uint8_t obsctl_tick_imminent(void)
{
  return TCNT1 >= (uint16_t)(OBSCTL_TICK_TOP - OBSCTL_FW_IDLE_GUARD_CYCLES / OBSCTL_TICK_PRESCALER);
}

/* Ticks since init, wrapping. */
uint16_t obsctl_tick_count(void);

/* CPU cycles from tick `since` to now (a tick not yet counted by the interrupt,
   because interrupts are off or it is just pending, is accounted for). */
uint32_t obsctl_tick_cycles_since(uint16_t since);

/* CPU cycles left before the tick after `since`, 0 once it has come, at most
   UINT16_MAX: what the schedule asks before its jobs, inline and in 16 bits (~20
   cycles; at 5 kHz every timer read costs the jobs' slack). The low byte of the count
   suffices: a caller asks within a tick or two of its own. */
extern volatile uint16_t obsctl_tick_ticks;
static inline uint16_t obsctl_tick_left(uint16_t since)
{
  const uint8_t sreg = SREG;
  uint16_t t;
  uint8_t late;
  cli();
  t = TCNT1;
  late = (uint8_t)(((uint8_t)obsctl_tick_ticks != (uint8_t)since) | (TIFR1 & (1u << OCF1A)));
  SREG = sreg;
  if (late) {
    return 0;
  }
#if OBSCTL_TICK_PRESCALER == 1
  return (uint16_t)(OBSCTL_TICK_TOP - t);
#else
  {
    const uint32_t left = (uint32_t)(uint16_t)(OBSCTL_TICK_TOP - t) * OBSCTL_TICK_PRESCALER;
    return left > UINT16_MAX ? UINT16_MAX : (uint16_t)left;
  }
#endif
}

#endif
