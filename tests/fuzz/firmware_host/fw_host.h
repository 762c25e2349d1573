/*
  fw_host.h - the firmware's command path (obsctl_cmd.c, obsctl_app.c, obsctl_link.c, the
  loop and the protocol, built from the same sources as the chip's) on the host, for its
  fuzz target. The UART is replaced by a buffer that takes every frame the link commits.
  Received bytes go through the COBS decoder into the command handler as the main
  firmware's main loop hands them over; a RESET or SET_SCENARIO is served at once (there
  is no tick), as the HIL firmware does.
*/
#ifndef OBSCTL_FW_HOST_H
#define OBSCTL_FW_HOST_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  uint8_t running;
  uint8_t scenario;
  uint8_t request;
  uint16_t decimation;
  uint32_t crc_errors;
} fw_host_state_t;

/* The state main() sets up at power-up (stopped, the spec's decimation and scenario). */
void fw_host_power_up(void);
/* One received byte: the decoder's event (OBSCTL_COBS_DEC_*), handled and its reply
   packed and sent before this returns. */
uint8_t fw_host_receive(uint8_t byte);
fw_host_state_t fw_host_state(void);
/* The bytes sent since the last call (at most cap; the rest is kept). */
size_t fw_host_take_sent(uint8_t *out, size_t cap);

/* The build's constants. */
uint8_t fw_host_scenario_count(void);
uint8_t fw_host_n(void);
uint8_t fw_host_m(void);
uint8_t fw_host_p(void);

#ifdef __cplusplus
}
#endif

#endif
