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

/* The duty of channel ch (< OBSCTL_PWM_COUNT) for a loop record, and setting it: apart,
   so that the main loop can redo the first when a step interrupted its read. */
uint8_t obsctl_pwm_duty(uint8_t ch, const obsctl_loop_record_t *r);
void obsctl_pwm_set(uint8_t ch, uint8_t duty);

#endif
