/*
  obsctl_tick.h - the loop's clock: Timer1 in CTC mode at OBSCTL_RATE_HZ

  The compare interrupt is the firmware's (main.c runs the step in it; the HIL firmware
  only counts). How long after its tick something ended is read from TCNT1, which
  restarts at every tick, so a figure includes the interrupt's entry and every
  interrupt that ran meanwhile.
*/
#ifndef OBSCTL_TICK_H
#define OBSCTL_TICK_H

#include <avr/interrupt.h>
#include <avr/io.h>
#include <stdint.h>

#include "obsctl_fw_config.h"

void obsctl_tick_init(void);

/* Ticks since init, wrapping. */
uint16_t obsctl_tick_count(void);

/* CPU cycles from tick `since` to now (a tick not yet counted by the interrupt,
   because interrupts are off or it is just pending, is accounted for). */
uint32_t obsctl_tick_cycles_since(uint16_t since);

/* Incremented by the tick interrupt: main.c's, which runs the step, or the HIL
   firmware's, which only counts (firmware/hil/hil_tick.c). */
extern volatile uint16_t obsctl_tick_ticks;

/* Inside the tick interrupt: CPU cycles since its tick, one more tick when the next one
   is pending already (an overrun). Timer1 restarts at every tick, so this is TCNT1. */
static inline obsctl_fw_cycles_t obsctl_tick_cycles_in_tick(void)
{
  obsctl_fw_cycles_t c = (obsctl_fw_cycles_t)((obsctl_fw_cycles_t)TCNT1 * OBSCTL_TICK_PRESCALER);
  if (TIFR1 & (1u << OCF1A)) {
    c = (obsctl_fw_cycles_t)(c + OBSCTL_TICK_CYCLES);
  }
  return c;
}

#endif
