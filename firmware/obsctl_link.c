/* obsctl_link.c - see obsctl_link.h */
#include "obsctl_link.h"

#include <stddef.h>

#include "obsctl_app.h"
#include "obsctl_fw_config.h"
#include "obsctl_uart.h"

static const obsctl_proto_dims_t dims = {OBSCTL_N, OBSCTL_M, OBSCTL_P};

static uint16_t next_seq(void)
{
  return obsctl_app.tx_seq++;
}

/* Queues a frame encoded into its slot, or counts the drop when there was no slot. */
static void send(uint8_t rc, uint8_t *slot, size_t len)
{
  if (slot == NULL) {
    obsctl_app.drops++;
  } else if (rc == OBSCTL_PROTO_OK) {
    obsctl_uart_tx_commit((uint8_t)len);
  }
}

void obsctl_link_drop(void)
{
  (void)next_seq();
  obsctl_app.drops++;
}

uint8_t obsctl_link_sample(const obsctl_loop_record_t *r, uint32_t cycles)
{
  uint8_t *slot = obsctl_uart_tx_claim(1);
  const uint16_t seq = next_seq();
  size_t len = 0;
  uint8_t rc = OBSCTL_PROTO_ERR_ARG;
  if (slot != NULL) {
    obsctl_proto_sample_t s;
    s.step = r->step;
    /* obsctl_real is float on the AVR: the record's arrays are the wire's f32. */
    s.x = (float *)r->x;
    s.xhat = (float *)r->xhat;
    s.u = (float *)r->u;
    s.y = (float *)r->y;
    s.cycles = cycles;
    s.overruns = (uint16_t)obsctl_app.overruns;
    s.drops = (uint16_t)obsctl_app.drops;
    rc = obsctl_proto_encode_sample(seq, &dims, &s, slot, OBSCTL_FW_SLOT_BYTES, &len);
  }
  send(rc, slot, len);
  return slot != NULL;
}

void obsctl_link_ack(uint8_t cmd_type, uint16_t cmd_seq)
{
  uint8_t *slot = obsctl_uart_tx_claim(0);
  const uint16_t seq = next_seq();
  const obsctl_proto_ack_t a = {cmd_type, cmd_seq};
  size_t len = 0;
  uint8_t rc = OBSCTL_PROTO_ERR_ARG;
  if (slot != NULL) {
    rc = obsctl_proto_encode_ack(seq, &a, slot, OBSCTL_FW_SLOT_BYTES, &len);
  }
  send(rc, slot, len);
}

void obsctl_link_nak(uint8_t cmd_type, uint16_t cmd_seq, uint8_t reason)
{
  uint8_t *slot = obsctl_uart_tx_claim(0);
  const uint16_t seq = next_seq();
  const obsctl_proto_nak_t n = {cmd_type, cmd_seq, reason};
  size_t len = 0;
  uint8_t rc = OBSCTL_PROTO_ERR_ARG;
  if (slot != NULL) {
    rc = obsctl_proto_encode_nak(seq, &n, slot, OBSCTL_FW_SLOT_BYTES, &len);
  }
  send(rc, slot, len);
}

void obsctl_link_ping_reply(uint16_t cmd_seq)
{
  static const uint8_t hash[OBSCTL_PROTO_SPEC_HASH_BYTES] = OBSCTL_SPEC_HASH_BYTES;
  uint8_t *slot = obsctl_uart_tx_claim(0);
  const uint16_t seq = next_seq();
  size_t len = 0;
  uint8_t rc = OBSCTL_PROTO_ERR_ARG;
  if (slot != NULL) {
    obsctl_proto_ping_reply_t p;
    uint8_t i;
    p.cmd_seq = cmd_seq;
    p.version = OBSCTL_PROTO_VERSION;
    p.n = OBSCTL_N;
    p.m = OBSCTL_M;
    p.p = OBSCTL_P;
    for (i = 0; i < OBSCTL_PROTO_SPEC_HASH_BYTES; i++) {
      p.spec_hash[i] = hash[i];
    }
    rc = obsctl_proto_encode_ping_reply(seq, &p, slot, OBSCTL_FW_SLOT_BYTES, &len);
  }
  send(rc, slot, len);
}

void obsctl_link_status_reply(uint16_t cmd_seq)
{
  uint8_t *slot = obsctl_uart_tx_claim(0);
  const uint16_t seq = next_seq();
  size_t len = 0;
  uint8_t rc = OBSCTL_PROTO_ERR_ARG;
  if (slot != NULL) {
    obsctl_proto_status_reply_t s;
    s.cmd_seq = cmd_seq;
    s.flags = (uint8_t)(obsctl_app.running ? OBSCTL_PROTO_STATUS_RUNNING : 0u);
    s.scenario = obsctl_app.loop.noise.scenario;
    s.decimation = obsctl_app.decimation;
    s.step = obsctl_loop_state(&obsctl_app.loop)->step;
    s.overruns = obsctl_app.overruns;
    s.drops = obsctl_app.drops;
    s.crc_errors = obsctl_app.crc_errors;
    s.rx_errors = obsctl_app.rx.overlong + obsctl_app.rx.malformed;
    s.min_cycles = obsctl_app.min_cycles;
    s.max_cycles = obsctl_app.max_cycles;
    rc = obsctl_proto_encode_status_reply(seq, &s, slot, OBSCTL_FW_SLOT_BYTES, &len);
  }
  send(rc, slot, len);
}
