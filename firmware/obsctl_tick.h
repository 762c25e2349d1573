/*
  obsctl_tick.h - the loop's clock: Timer1 in CTC mode at OBSCTL_RATE_HZ

  The interrupt only counts. The main loop runs a step per count and measures how
  long after its tick the step ended, from the count and TCNT1 (which restarts at
  every tick), so the figure includes the wait for the loop to notice and every
  interrupt that ran meanwhile.
*/
#ifndef OBSCTL_TICK_H
#define OBSCTL_TICK_H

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

#endif
