/* hil_tick.c - the HIL firmware's tick interrupt: it only counts; hil_main.c's loop
   runs a step per count (the normal firmware runs its step in this interrupt, main.c). */
#include <avr/interrupt.h>

#include "obsctl_tick.h"

ISR(TIMER1_COMPA_vect)
{
  obsctl_tick_ticks++;
}
