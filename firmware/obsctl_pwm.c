/* obsctl_pwm.c - see obsctl_pwm.h */
#include "obsctl_pwm.h"

#include <avr/io.h>

#include "loop/obsctl_duty.h"
#include "obsctl_fw_config.h"

#if OBSCTL_PWM_COUNT > 0

typedef struct {
  uint8_t pin;
  uint8_t kind;
  uint8_t index;
  float lo;
  float hi;
} channel_spec_t;

/* Per-channel registers and the precomputed linear map. */
typedef struct {
  volatile uint8_t *ocr;
  volatile uint8_t *tccra;
  uint8_t com;   /* non-inverting COMxy1 bit */
  float lo;
  float scale;
  uint8_t kind;  /* OBSCTL_SIGNAL_*: which signal of a loop record */
  uint8_t index;
} channel_t;

static const channel_spec_t specs[OBSCTL_PWM_COUNT] = OBSCTL_PWM_CHANNELS;
static channel_t channels[OBSCTL_PWM_COUNT];

void obsctl_pwm_init(void)
{
  uint8_t i;
  /* Fast PWM (WGM x1:x0 = 11, TOP = 0xFF) on both timers, outputs connected per channel. */
  TCCR0A = (uint8_t)((1u << WGM01) | (1u << WGM00));
  TCCR0B = (uint8_t)OBSCTL_PWM_CS_BITS;
  TCCR2A = (uint8_t)((1u << WGM21) | (1u << WGM20));
  TCCR2B = (uint8_t)OBSCTL_PWM_CS_BITS;
  for (i = 0; i < OBSCTL_PWM_COUNT; i++) {
    channel_t *c = &channels[i];
    const channel_spec_t *s = &specs[i];
    switch (s->pin) {
      case OBSCTL_PIN_D6: c->ocr = &OCR0A; c->tccra = &TCCR0A; c->com = (uint8_t)(1u << COM0A1); DDRD |= (uint8_t)(1u << DDD6); PORTD &= (uint8_t)~(1u << PORTD6); break;
      case OBSCTL_PIN_D5: c->ocr = &OCR0B; c->tccra = &TCCR0A; c->com = (uint8_t)(1u << COM0B1); DDRD |= (uint8_t)(1u << DDD5); PORTD &= (uint8_t)~(1u << PORTD5); break;
      case OBSCTL_PIN_D11: c->ocr = &OCR2A; c->tccra = &TCCR2A; c->com = (uint8_t)(1u << COM2A1); DDRB |= (uint8_t)(1u << DDB3); PORTB &= (uint8_t)~(1u << PORTB3); break;
      default: c->ocr = &OCR2B; c->tccra = &TCCR2A; c->com = (uint8_t)(1u << COM2B1); DDRD |= (uint8_t)(1u << DDD3); PORTD &= (uint8_t)~(1u << PORTD3); break;
    }
    c->lo = s->lo;
    c->scale = 255.0f / (s->hi - s->lo);
    c->kind = s->kind;
    c->index = s->index;
    *c->ocr = 0;
  }
}

void obsctl_pwm_update(uint8_t ch, const obsctl_loop_record_t *r)
{
  const channel_t *c = &channels[ch];
  /* Through the loop's accessor: a float step's field, or a fixed-point one scaled. */
  const float v = obsctl_loop_value(r, c->kind, c->index);
  const uint8_t duty = obsctl_duty(v, c->lo, c->scale);
  *c->ocr = duty;
  if (duty == 0) {
    *c->tccra &= (uint8_t)~c->com;
  } else {
    *c->tccra |= c->com;
  }
}

#else

void obsctl_pwm_init(void) {}
void obsctl_pwm_update(uint8_t ch, const obsctl_loop_record_t *r) { (void)ch; (void)r; }

#endif
