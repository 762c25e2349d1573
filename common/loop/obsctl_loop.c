/* obsctl_loop.c - see obsctl_loop.h */
#include "obsctl_loop.h"

#include "obsctl_loop_halves.h"

void obsctl_loop_init(obsctl_loop_t *loop)
{
  loop->cur = 0;
  loop->next = (uint16_t)sizeof(obsctl_loop_record_t);
  loop->spare = (uint16_t)(2u * sizeof(obsctl_loop_record_t));
  loop->held = loop->spare;
  obsctl_noise_start(&loop->noise, OBSCTL_SCENARIO);
  obsctl_loop_reset(loop);
}

void obsctl_loop_reset(obsctl_loop_t *loop)
{
#if OBSCTL_LOOP_FIXED
  static const obsctl_loop_value_t x0[OBSCTL_N] = OBSCTL_FX_X0_INIT;
  static const obsctl_loop_value_t xhat0[OBSCTL_N] = OBSCTL_FX_XHAT0_INIT;
  obsctl_fx_saturations = 0;
#else
  static const obsctl_loop_value_t x0[OBSCTL_N] = OBSCTL_X0_INIT;
  static const obsctl_loop_value_t xhat0[OBSCTL_N] = OBSCTL_XHAT0_INIT;
#endif
  obsctl_loop_record_t *r = obsctl_loop_now(loop);
  uint8_t i;
  r->step = 0;
  for (i = 0; i < OBSCTL_N; i++) {
    r->x[i] = x0[i];
    r->xhat[i] = xhat0[i];
  }
  obsctl_noise_start(&loop->noise, loop->noise.scenario);
}

uint8_t obsctl_loop_set_scenario(obsctl_loop_t *loop, uint8_t s)
{
  if (s >= OBSCTL_SCENARIO_COUNT) {
    return 1;
  }
  obsctl_noise_start(&loop->noise, s);
  return 0;
}

const obsctl_loop_record_t *obsctl_loop_state(const obsctl_loop_t *loop)
{
  return (const obsctl_loop_record_t *)((const uint8_t *)loop->rec + loop->cur);
}

obsctl_loop_value_t obsctl_loop_field(const obsctl_loop_record_t *r, uint8_t kind, uint8_t index)
{
  switch (kind) {
    case OBSCTL_SIGNAL_X: return r->x[index];
    case OBSCTL_SIGNAL_XHAT: return r->xhat[index];
    case OBSCTL_SIGNAL_U: return r->u[index];
    default: break;
  }
#if OBSCTL_LOOP_FIXED
  {
    static const uint8_t in_loop[OBSCTL_P] = OBSCTL_FX_Y_IN_LOOP;
    if (!in_loop[index]) {
      return obsctl_fx_telemetry_y(r->x, r->u, r->noise, index);
    }
  }
#endif
  return r->y[index];
}

#if OBSCTL_LOOP_FIXED
uint8_t obsctl_loop_frac(uint8_t kind, uint8_t index)
{
  static const uint8_t x_frac[OBSCTL_N] = OBSCTL_FX_X_FRAC;
  static const uint8_t u_frac[OBSCTL_M] = OBSCTL_FX_U_FRAC;
  static const uint8_t y_frac[OBSCTL_P] = OBSCTL_FX_Y_FRAC;
  switch (kind) {
    case OBSCTL_SIGNAL_X:
    case OBSCTL_SIGNAL_XHAT: return x_frac[index];
    case OBSCTL_SIGNAL_U: return u_frac[index];
    default: return y_frac[index];
  }
}
#endif

obsctl_real obsctl_loop_value(const obsctl_loop_record_t *r, uint8_t kind, uint8_t index)
{
#if OBSCTL_LOOP_FIXED
  return ldexpf((float)obsctl_loop_field(r, kind, index), -(int)obsctl_loop_frac(kind, index));
#else
  return obsctl_loop_field(r, kind, index);
#endif
}

/* The fixed-point step is obsctl_loop_fixed.c's. */
#if !OBSCTL_LOOP_FIXED
const obsctl_loop_record_t *obsctl_loop_step(obsctl_loop_t *loop)
{
  obsctl_loop_record_t *r = obsctl_loop_now(loop);
  obsctl_loop_record_t *next = obsctl_loop_after(loop);
  obsctl_real bu[OBSCTL_N];
  obsctl_real nf;

  obsctl_hot_control(r->xhat, r->u);
  nf = obsctl_loop_measure(&loop->noise, r->x, r->u, r->y);
  obsctl_hot_dt_bu(r->u, bu);
  obsctl_integrate_plant(r->x, r->u, bu, nf, next->x);
  obsctl_loop_observe(r->xhat, r->u, bu, r->y, next->xhat);

  next->step = r->step + 1u;
  obsctl_noise_advance(&loop->noise);
  obsctl_loop_advance(loop);
  return r;
}
#endif
