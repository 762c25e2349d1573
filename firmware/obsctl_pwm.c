/* obsctl_pwm.c - see obsctl_pwm.h */
#include "obsctl_pwm.h"

#include <avr/io.h>
#include <math.h>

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
#if OBSCTL_LOOP_FIXED
  /* obsctl_duty() on the raw value, in integers (~100 cycles against ~800 for the float
     conversion and map, a third of what a 5 kHz tick leaves the main loop): with r16 the top 16
     bits of the raw value, duty = (r16 * k + c) >> shift, clamped to 0..255, where
     k = scale 2^(16 - frac + shift) and c = (1/2 - lo scale) 2^shift. Dropping the low
     16 bits of a Q30 signal is 2^-14 of it, 1/128 of a duty step at the spec's
     [-1, 1]: the duty is obsctl_duty()'s except within that of a rounding boundary. */
  int16_t k;
  int32_t c;
  uint8_t shift;
#else
  float lo;
  float scale;
#endif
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
#if OBSCTL_LOOP_FIXED
    {
      /* The largest shift (precision) with k in 16 bits and r16 k + c in 31. */
      const float scale = 255.0f / (s->hi - s->lo);
      const int frac = (int)obsctl_loop_frac(s->kind, s->index);
      uint8_t shift = 24; /* >= 16 below: the update shifts whole bytes first */
      float k = ldexpf(scale, 16 - frac + shift);
      float cc = ldexpf(0.5f - s->lo * scale, shift);
      while (shift > 16 && (fabsf(k) > 32767.0f || fabsf(cc) > 1073741824.0f)) {
        shift--;
        k = ldexpf(scale, 16 - frac + shift);
        cc = ldexpf(0.5f - s->lo * scale, shift);
      }
      c->k = (int16_t)lroundf(k);
      c->c = lroundf(cc);
      c->shift = shift;
    }
#else
    c->lo = s->lo;
    c->scale = 255.0f / (s->hi - s->lo);
#endif
    c->kind = s->kind;
    c->index = s->index;
    *c->ocr = 0;
  }
}

uint8_t obsctl_pwm_duty(uint8_t ch, const obsctl_loop_record_t *r)
{
  const channel_t *c = &channels[ch];
#if OBSCTL_LOOP_FIXED
  const obsctl_loop_value_t raw = c->kind == OBSCTL_SIGNAL_X      ? r->x[c->index]
                                  : c->kind == OBSCTL_SIGNAL_XHAT ? r->xhat[c->index]
                                  : c->kind == OBSCTL_SIGNAL_U    ? r->u[c->index]
                                                                  : obsctl_loop_field(r, c->kind, c->index);
  const int16_t r16 = (int16_t)(raw >> 16);
  /* >> 16 is whole bytes; the rest (shift - 16 <= 8) a 16-bit shift. */
  const int16_t t = (int16_t)(((int32_t)r16 * c->k + c->c) >> 16) >> (uint8_t)(c->shift - 16u);
  return t <= 0 ? 0u : t >= 255 ? 255u : (uint8_t)t;
#else
  /* Through the loop's accessor: the float step's field. */
  return obsctl_duty(obsctl_loop_value(r, c->kind, c->index), c->lo, c->scale);
#endif
}

void obsctl_pwm_set(uint8_t ch, uint8_t duty)
{
  const channel_t *c = &channels[ch];
  *c->ocr = duty;
  if (duty == 0) {
    *c->tccra &= (uint8_t)~c->com;
  } else {
    *c->tccra |= c->com;
  }
}

#else

void obsctl_pwm_init(void) {}
uint8_t obsctl_pwm_duty(uint8_t ch, const obsctl_loop_record_t *r) { (void)ch; (void)r; return 0; }
void obsctl_pwm_set(uint8_t ch, uint8_t duty) { (void)ch; (void)duty; }

#endif
