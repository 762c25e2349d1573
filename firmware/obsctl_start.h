/*
  obsctl_start.h - a run's start set from outside the firmware, in the campaign build only

  `obsctl campaign` runs each drawn run of a campaign on this firmware under simavr
  (docs/campaigns.md, "The firmware under simavr"). A run's plant is compiled in (the
  header's [plant.true]), but its start and noise amplitude change from run to run, and a
  build per run would cost more than the run. So the campaign build (Makefile.avr
  CAMPAIGN=1, which defines OBSCTL_FW_START_BLOCK) keeps them in the RAM tables below, which
  the host writes through the simulator as a debugger would, before it sends RESET: the
  loop then starts from x0, xhat0 instead of the header's, and every scenario's noise
  amplitude is `amplitude`. Values are in the loop's own representation (obsctl_loop_value_t:
  a float, or the fixed step's raw int32 in OBSCTL_FX_X_FRAC; the amplitude a float, or Q15).
  The tables are volatile because nothing in the firmware writes them. Any other build
  compiles this to nothing and reads the header's start, as before.
*/
#ifndef OBSCTL_START_H
#define OBSCTL_START_H

#include <stdint.h>

#include "loop/obsctl_loop.h"

#if defined(OBSCTL_FW_START_BLOCK)

#define OBSCTL_START_EXPORT __attribute__((used, externally_visible))

extern volatile uint8_t obsctl_start_set; /* nonzero: the tables below hold a run's start */
extern volatile obsctl_loop_value_t obsctl_start_x0[OBSCTL_N];
extern volatile obsctl_loop_value_t obsctl_start_xhat0[OBSCTL_N];
#if OBSCTL_LOOP_FIXED
extern volatile int16_t obsctl_start_amplitude; /* Q15 */
#else
extern volatile obsctl_real obsctl_start_amplitude;
#endif

/* After the loop's reset (state: x0, xhat0 too) or a scenario change (the amplitude only):
   the run's values over the header's, when obsctl_start_set. */
void obsctl_start_apply(obsctl_loop_t *loop, uint8_t state);

#else

static inline void obsctl_start_apply(obsctl_loop_t *loop, uint8_t state)
{
  (void)loop;
  (void)state;
}

#endif

#endif
