/* obsctl_duty.h - a signal value to an 8-bit PWM duty, linear and saturating */
#ifndef OBSCTL_DUTY_H
#define OBSCTL_DUTY_H

#include <stdint.h>

/* lo maps to 0 and lo + 255 / scale to 255 (scale = 255 / (hi - lo), computed once,
   so the per-update cost is a subtraction and a multiply; hi < lo inverts). NaN gives
   0. Rounds to nearest. */
static inline uint8_t obsctl_duty(float v, float lo, float scale)
{
  const float t = (v - lo) * scale;
  if (!(t > 0.0f)) {
    return 0;
  }
  if (t >= 254.5f) {
    return 255;
  }
  return (uint8_t)(t + 0.5f);
}

#endif
