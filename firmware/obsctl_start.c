/* obsctl_start.c - see obsctl_start.h */
#include "obsctl_start.h"

#if defined(OBSCTL_FW_START_BLOCK)

OBSCTL_START_EXPORT volatile uint8_t obsctl_start_set;
OBSCTL_START_EXPORT volatile obsctl_loop_value_t obsctl_start_x0[OBSCTL_N];
OBSCTL_START_EXPORT volatile obsctl_loop_value_t obsctl_start_xhat0[OBSCTL_N];
#if OBSCTL_LOOP_FIXED
OBSCTL_START_EXPORT volatile int16_t obsctl_start_amplitude;
/* The fixed step's amplitudes, in RAM in this build (common/loop/obsctl_loop_fixed.c). */
extern int16_t obsctl_fx_noise_a_q15[OBSCTL_SCENARIO_COUNT];
#else
OBSCTL_START_EXPORT volatile obsctl_real obsctl_start_amplitude;
#endif

void obsctl_start_apply(obsctl_loop_t *loop, uint8_t state)
{
  uint8_t i;
  if (!obsctl_start_set) {
    return;
  }
#if OBSCTL_LOOP_FIXED
  for (i = 0; i < OBSCTL_SCENARIO_COUNT; i++) {
    obsctl_fx_noise_a_q15[i] = obsctl_start_amplitude;
  }
#else
  loop->noise.p.amplitude = obsctl_start_amplitude;
#endif
  if (state) {
    obsctl_loop_record_t *r = obsctl_loop_now(loop);
    for (i = 0; i < OBSCTL_N; i++) {
      r->x[i] = obsctl_start_x0[i];
      r->xhat[i] = obsctl_start_xhat0[i];
    }
  }
}

#else
/* ISO C wants a translation unit to declare something. */
typedef int obsctl_start_unused_t;
#endif
