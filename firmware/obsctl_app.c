/* obsctl_app.c - see obsctl_app.h */
#include "obsctl_app.h"

#include "obsctl_fw_config.h"

obsctl_app_t obsctl_app;
volatile uint32_t obsctl_fw_busy_max;

uint8_t obsctl_app_rate_stale(void)
{
  return obsctl_app.rate_dividing || obsctl_app.rate_of_cycles != obsctl_app.max_cycles;
}

void obsctl_app_rate_job(uint8_t bits)
{
  obsctl_div_t *d = &obsctl_app.rate_div;
  if (!obsctl_app.rate_dividing) {
    if (obsctl_app.max_cycles == 0) {
      obsctl_app.max_rate_hz = 0;
      obsctl_app.rate_of_cycles = 0;
  obsctl_app.rate_dividing = 0;
      return;
    }
    obsctl_div_start(d, OBSCTL_FW_BUDGET_CYCLES_AT_1HZ, obsctl_app.max_cycles);
    obsctl_app.rate_dividing = 1;
    return;
  }
  if (obsctl_div_run(d, bits)) {
    obsctl_app.max_rate_hz = d->num;
    obsctl_app.rate_of_cycles = d->den;
    obsctl_app.rate_dividing = 0;
  }
}

void obsctl_app_reset_loop(void)
{
  obsctl_loop_reset(&obsctl_app.loop);
  obsctl_app.until_sample = 1;
  obsctl_app.min_cycles = UINT32_MAX;
  obsctl_app.max_cycles = 0;
  obsctl_app.max_cycles_rx = 0;
  obsctl_app.max_rate_hz = 0;
  obsctl_app.rate_of_cycles = 0;
  obsctl_app.rate_dividing = 0;
  obsctl_fw_busy_max = 0;
}
