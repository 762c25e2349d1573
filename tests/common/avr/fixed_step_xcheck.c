/*
  fixed_step_xcheck.c - the whole fixed-point step, chip against host: 10,000 steps of
  every scenario from reset, the raw int32 records folded into one checksum per 1,000
  steps (rotate-add: any one differing value changes it), plus the last record in full
  and the saturation count. Built with avr-gcc (run under simavr) and on the host
  against the same generated header; tests/common/avr_fixed_step_check.sh diffs them.
*/
#include <stdint.h>

#include "loop/obsctl_loop.h"
#include "xcheck_out.h"

#if !OBSCTL_LOOP_FIXED
#error "fixed_step_xcheck needs a header with the fixed-point step selected"
#endif

static obsctl_loop_t loop;

static uint32_t fold(uint32_t sum, int32_t v) { return ((sum << 5) | (sum >> 27)) + (uint32_t)v; }

int main(void)
{
  static const uint8_t in_loop[OBSCTL_P] = OBSCTL_FX_Y_IN_LOOP;
  /* Outputs the step computes against the formula that computes the others when read:
     the same arithmetic, so none may differ (avr_fixed_step_check.sh wants 0). */
  uint16_t telemetry_differs = 0;
  uint8_t s, i;
  uint16_t k, block;
  out_init();
  out_str("obsctl fixed step xcheck\n");
  obsctl_loop_init(&loop);
  for (s = 0; s < OBSCTL_SCENARIO_COUNT; s++) {
    const obsctl_loop_record_t *r = 0;
    obsctl_loop_set_scenario(&loop, s);
    obsctl_loop_reset(&loop);
    for (block = 0; block < 10; block++) {
      uint32_t sum = 0;
      for (k = 0; k < 1000; k++) {
        r = obsctl_loop_step(&loop);
        for (i = 0; i < OBSCTL_N; i++) {
          sum = fold(sum, r->x[i]);
          sum = fold(sum, r->xhat[i]);
        }
        for (i = 0; i < OBSCTL_M; i++) {
          sum = fold(sum, r->u[i]);
        }
        /* Through the accessor: an output the observer does not read is computed there. */
        for (i = 0; i < OBSCTL_P; i++) {
          sum = fold(sum, obsctl_loop_field(r, OBSCTL_SIGNAL_Y, i));
          if (in_loop[i] && obsctl_fx_telemetry_y(r->x, r->u, r->noise, i) != r->y[i]) {
            telemetry_differs++;
          }
        }
        sum = fold(sum, r->noise);
      }
      out_hex8(s);
      out_hex8((uint8_t)block);
      out_char(' ');
      out_hex32(sum);
      out_char('\n');
    }
    for (i = 0; i < OBSCTL_N; i++) {
      out_hex32((uint32_t)r->x[i]);
      out_char(' ');
      out_hex32((uint32_t)r->xhat[i]);
      out_char('\n');
    }
    out_str("saturations ");
    out_hex16(obsctl_fx_saturations);
    out_char('\n');
  }
  out_str("telemetry ");
  out_hex16(telemetry_differs);
  out_char('\n');
  out_str("end\n");
  out_done();
  return 0;
}
