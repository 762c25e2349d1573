/* obsctl_app.c - see obsctl_app.h */
#include "obsctl_app.h"

#include <util/atomic.h>

#include "obsctl_fw_config.h"
#include "obsctl_start.h"

obsctl_app_t obsctl_app;

/* max_cycles, read within one tick. */
static obsctl_fw_cycles_t max_cycles_now(void)
{
  uint8_t t;
  obsctl_fw_cycles_t c;
  OBSCTL_APP_READ_IN_ONE_TICK(t, c = obsctl_app.max_cycles);
  return c;
}

uint32_t obsctl_app_next_step(void)
{
  uint8_t t;
  uint32_t k;
  OBSCTL_APP_READ_IN_ONE_TICK(t, k = obsctl_loop_state(&obsctl_app.loop)->step);
  return k;
}

void obsctl_app_count_drop(void)
{
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE)
  {
    obsctl_app.drops++;
  }
}

void obsctl_app_refresh_rate(void)
{
  const obsctl_fw_cycles_t c = max_cycles_now();
  if (c == obsctl_app.rate_of_cycles) {
    return;
  }
  obsctl_app.max_rate_hz = c == 0 ? 0u : OBSCTL_FW_BUDGET_CYCLES_AT_1HZ / ((uint32_t)c + OBSCTL_FW_TICK_EXIT_CYCLES);
  obsctl_app.rate_of_cycles = c;
}

void obsctl_app_reset_loop(void)
{
  obsctl_loop_reset(&obsctl_app.loop);
  obsctl_start_apply(&obsctl_app.loop, 1);
  obsctl_app.last = NULL;
  obsctl_app.until_sample = 1;
  obsctl_app.min_cycles = (obsctl_fw_cycles_t)-1;
  obsctl_app.max_cycles = 0;
  obsctl_app.max_cycles_rx = 0;
  /* max_rate_hz follows max_cycles through the main loop's division (it sees 0). */
}

void obsctl_app_serve_request(void)
{
  if (obsctl_app.request == OBSCTL_APP_REQ_RESET) {
    obsctl_app_reset_loop();
  } else if (obsctl_app.request == OBSCTL_APP_REQ_SCENARIO) {
    (void)obsctl_loop_set_scenario(&obsctl_app.loop, obsctl_app.request_scenario);
    obsctl_start_apply(&obsctl_app.loop, 0);
  }
  obsctl_app.request = OBSCTL_APP_REQ_NONE;
}
