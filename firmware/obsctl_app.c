/* obsctl_app.c - see obsctl_app.h */
#include "obsctl_app.h"

#include "obsctl_fw_config.h"

obsctl_app_t obsctl_app;
volatile uint32_t obsctl_fw_busy_max;

uint16_t obsctl_app_until_sample(uint32_t k, uint16_t decimation)
{
  const uint16_t r = (uint16_t)(k % decimation);
  return (uint16_t)((r == 0 ? 0u : (uint16_t)(decimation - r)) + 1u);
}

void obsctl_app_refresh_max_rate(void)
{
  const uint32_t worst = obsctl_app.max_cycles;
  obsctl_app.max_rate_hz = worst == 0 ? 0u : OBSCTL_FW_BUDGET_CYCLES_AT_1HZ / worst;
  obsctl_app.rate_of_cycles = worst;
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
  obsctl_fw_busy_max = 0;
}
