/*
  obsctl_tick.h - the loop's clock: Timer1 in CTC mode at OBSCTL_RATE_HZ

  The interrupt only counts. The main loop runs a step per count and measures how
  long after its tick the step ended, from the count and TCNT1 (which restarts at
  every tick), so the figure includes the wait for the loop to notice and every
  interrupt that ran meanwhile.
*/
#ifndef OBSCTL_TICK_H
#define OBSCTL_TICK_H

#include <stdint.h>

void obsctl_tick_init(void);

/* Ticks since init, wrapping. */
uint16_t obsctl_tick_count(void);

/* CPU cycles from tick `since` to now (a tick not yet counted by the interrupt,
   because interrupts are off or it is just pending, is accounted for). */
uint32_t obsctl_tick_cycles_since(uint16_t since);

/* CPU cycles left before the tick after `since`, 0 once it has come: what the schedule
   asks before each job, a few dozen cycles instead of cycles_since()'s ~100 (no whole
   ticks to add, no 32-bit arithmetic at prescaler 1). */
uint32_t obsctl_tick_left(uint16_t since);

#endif
