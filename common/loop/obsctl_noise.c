/* obsctl_noise.c - see obsctl_noise.h */
#include "obsctl_noise.h"

static const obsctl_noise_params_t scenarios[OBSCTL_SCENARIO_COUNT] = OBSCTL_NOISE_SCENARIOS;

void obsctl_noise_start(obsctl_noise_t *nz, uint8_t s)
{
  nz->p = scenarios[s];
  nz->scenario = s;
  nz->phase = 0;
  nz->inc = nz->p.inc0;
  nz->inc_frac = 0;
  nz->left = nz->p.steps;
}

obsctl_real obsctl_noise_amplitude(const obsctl_noise_t *nz)
{
  return nz->p.amplitude;
}

uint8_t obsctl_noise_on_f(const obsctl_noise_t *nz)
{
  return nz->p.on_f;
}

obsctl_real obsctl_noise_sine(const obsctl_noise_t *nz)
{
#if defined(OBSCTL_REAL_DOUBLE)
  return sin((double)nz->phase * (6.283185307179586 / 4294967296.0));
#elif defined(OBSCTL_SIN_LIBM)
  /* Signed, so the argument stays in [-pi, pi) where float keeps its precision. */
  return sinf((float)(int32_t)nz->phase * (6.28318531f / 4294967296.0f));
#else
  return obsctl_sin_turns24(nz->phase >> 8);
#endif
}

void obsctl_noise_advance(obsctl_noise_t *nz)
{
  nz->phase += nz->inc;
  if (nz->p.steps == 0) {
    return;
  }
  /* Counted down: the test for the sweep's end is then the decrement's own zero flag. */
  if (--nz->left == 0) {
    nz->left = nz->p.steps;
    nz->inc = nz->p.inc0;
    nz->inc_frac = 0;
  } else {
    const uint32_t f = nz->inc_frac + nz->p.dinc_frac;
    nz->inc += nz->p.dinc + (f < nz->inc_frac ? 1u : 0u);
    nz->inc_frac = f;
  }
}
