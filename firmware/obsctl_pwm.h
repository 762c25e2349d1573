/*
  obsctl_pwm.h - the spec's PWM outputs (OBSCTL_PWM_CHANNELS) on Timer0 and Timer2,
  fast PWM, for the paper's RC filters

  Each channel maps one signal of the loop linearly from the spec's [min, max] to duty
  0..255, saturating. Duty 0 disconnects the pin from the timer (driven low): fast PWM
  with OCR = 0 still gives a one-count pulse each period.
*/
#ifndef OBSCTL_PWM_H
#define OBSCTL_PWM_H

#include <stdint.h>

#include "loop/obsctl_loop.h"

void obsctl_pwm_init(void);

/* Recomputes the duty of channel ch (< OBSCTL_PWM_COUNT) from a loop record. */
void obsctl_pwm_update(uint8_t ch, const obsctl_loop_record_t *r);

#endif
