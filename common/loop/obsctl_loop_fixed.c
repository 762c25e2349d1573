/* obsctl_loop_fixed.c - the fixed-point step (FIXED_POINT.md): obsctl_loop_step of
   obsctl_loop.h in the integer arithmetic of obsctl_fixed.h, through the header's
   obsctl_fx_hot_* products. Compiled to nothing unless the header selects it. */
#include "obsctl_loop.h"

#if OBSCTL_LOOP_FIXED

#if defined(OBSCTL_HOST_PLANT)
/* Host campaigns only (host/src/campaign): the plant's model and the noise amplitude are
   set at run time, so one build serves every drawn run; the chip runs the header's. */
extern int16_t obsctl_fx_host_noise_q15;
void obsctl_fx_host_plant(const obsctl_fx_t x[OBSCTL_N], const obsctl_fx_t u[OBSCTL_M], int16_t fnoise,
                          obsctl_fx_t out[OBSCTL_N]);
#define OBSCTL_FX_NOISE_A(loop) obsctl_fx_host_noise_q15
#define OBSCTL_FX_PLANT obsctl_fx_host_plant
#elif defined(OBSCTL_FW_START_BLOCK)
/* The firmware's campaign build (firmware/obsctl_start.h): the amplitudes in RAM, where a
   run's amplitude is written without a rebuild. */
int16_t obsctl_fx_noise_a_q15[OBSCTL_SCENARIO_COUNT] = OBSCTL_FX_NOISE_A_Q15;
#define OBSCTL_FX_NOISE_A(loop) obsctl_fx_noise_a_q15[(loop)->noise.scenario]
#define OBSCTL_FX_PLANT obsctl_fx_hot_euler_plant
#else
static const int16_t noise_amplitude_q15[OBSCTL_SCENARIO_COUNT] = OBSCTL_FX_NOISE_A_Q15;
#define OBSCTL_FX_NOISE_A(loop) noise_amplitude_q15[(loop)->noise.scenario]
#define OBSCTL_FX_PLANT obsctl_fx_hot_euler_plant
#endif

const obsctl_loop_record_t *obsctl_loop_step(obsctl_loop_t *loop)
{
  obsctl_loop_record_t *r = obsctl_loop_now(loop);
  obsctl_loop_record_t *next = obsctl_loop_after(loop);
  obsctl_fx_t ghat[OBSCTL_P];
  obsctl_fx_t e[OBSCTL_P];
  /* A local copy: the plant's stores to next->x cannot alias it, so the B u products the
     plant and the observer share are computed once. */
  obsctl_fx_t u[OBSCTL_M];
  int16_t fnoise = 0;
  int16_t as = 0;
  const int16_t a = OBSCTL_FX_NOISE_A(loop);
  uint8_t i;

  obsctl_fx_hot_control(r->xhat, u);
  for (i = 0; i < OBSCTL_M; i++) {
    r->u[i] = u[i];
  }
  /* The multiply-adds read their operands from memory in volatile asm that avr-gcc does
     not see reading it: this barrier puts u in memory before them. */
  OBSCTL_FX_MEMORY_BARRIER();
  obsctl_fx_hot_g(r->x, u, r->y);
  if (a != 0) {
    /* a sin(2 pi phase): the sine's top 16 bits (Q15) times the Q15 amplitude is Q30, then
       Q16 (|a| < 0.5); the bits dropped are below 2^-15 a, within the Q16 result's last place. */
    as = (int16_t)obsctl_fx_shr(obsctl_fx_mul16(obsctl_fx_sin_inline(loop->noise.phase), a), 14);
    obsctl_fx_hot_noise_y(r->y, as);
    if (loop->noise.p.on_f) {
      fnoise = as;
    }
  }
  r->noise = as;
  /* The header's y formats leave room for (1 + a) y - g(xhat): no overflow here. An
     output the observer does not use is dead code (the sine is pure). */
  obsctl_fx_hot_ghat(r->xhat, u, ghat);
  for (i = 0; i < OBSCTL_P; i++) {
    e[i] = r->y[i] - ghat[i];
  }
  OBSCTL_FX_PLANT(r->x, u, fnoise, next->x);
  obsctl_fx_hot_euler_observer(r->xhat, u, e, next->xhat);

  next->step = r->step + 1u;
  obsctl_noise_advance(&loop->noise);
  obsctl_loop_advance(loop);
  return r;
}

#else
/* ISO C wants a translation unit to declare something. */
typedef int obsctl_loop_fixed_unused_t;
#endif
