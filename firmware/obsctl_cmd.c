/* obsctl_cmd.c - see obsctl_cmd.h */
#include "obsctl_cmd.h"

#include "obsctl_app.h"
#include "obsctl_fw_config.h"
#include "obsctl_div.h"
#include "obsctl_link.h"

/* A SET_DECIMATION being applied: k0 % d in slices (obsctl_div.h), then the ACK. */
static struct {
  obsctl_div_t div;
  uint32_t k0;
  uint16_t seq;
  uint8_t busy;
} decimation;

uint8_t obsctl_cmd_busy(void)
{
  return decimation.busy;
}

/* The division is of a step a little ahead (k0), so that it is still ahead when the
   slices are done: the steps until then, and from k0 to its next multiple of d, less
   whole decimations, are the steps until the next sampled one. */
#define DECIMATION_LEAD_STEPS 32u

static void decimation_start(void)
{
  decimation.k0 = obsctl_loop_state(&obsctl_app.loop)->step + DECIMATION_LEAD_STEPS;
  obsctl_div_start(&decimation.div, decimation.k0, decimation.div.den);
}

void obsctl_cmd_run(uint8_t bits)
{
  uint32_t k1;
  uint16_t d;
  uint16_t r;
  uint16_t until;
  if (!decimation.busy || !obsctl_div_run(&decimation.div, bits)) {
    return;
  }
  k1 = obsctl_loop_state(&obsctl_app.loop)->step;
  if (k1 > decimation.k0) {
    decimation_start(); /* the slices took longer than the lead */
    return;
  }
  d = (uint16_t)decimation.div.den;
  r = (uint16_t)decimation.div.rem;
  until = (uint16_t)((uint16_t)(decimation.k0 - k1) + (r == 0 ? 0u : (uint16_t)(d - r)));
  while (until >= d) { /* at most DECIMATION_LEAD_STEPS / d + 1 times */
    until = (uint16_t)(until - d);
  }
  obsctl_app.decimation = d;
  obsctl_app.until_sample = (uint16_t)(until + 1u);
  decimation.busy = 0;
  obsctl_link_ack(OBSCTL_PROTO_MSG_SET_DECIMATION, decimation.seq);
}

void obsctl_cmd_finish(void)
{
  while (decimation.busy) {
    obsctl_cmd_run(32);
  }
}

void obsctl_cmd_dropped(uint8_t event)
{
  obsctl_link_nak(0, 0,
                  event == OBSCTL_COBS_DEC_OVERLONG ? OBSCTL_PROTO_NAK_BAD_LENGTH : OBSCTL_PROTO_NAK_BAD_CRC);
}

static void nak(const obsctl_proto_frame_t *f, uint8_t rc)
{
  obsctl_link_nak(f->type, f->seq, obsctl_proto_nak_reason(rc));
}

/* A command parsed and checked, waiting for obsctl_cmd_apply(). */
static obsctl_proto_frame_t pending;
/* RESET and SET_SCENARIO restart the loop or its noise (~300 cycles) in one slice and
   ACK in the next: both in one would not fit a 5 kHz tick's slack. */
static uint8_t acked_next;


uint8_t obsctl_cmd_parse(const uint8_t *frame, size_t len)
{
  obsctl_proto_frame_t f;
  uint8_t rc = obsctl_proto_parse(frame, len, &f);
  if (rc != OBSCTL_PROTO_OK) {
    /* Echo type and seq as received, when there are any: a hint for the host. */
    const uint8_t type = len >= 1 ? frame[0] : 0u;
    const uint16_t seq = len >= 3 ? (uint16_t)(frame[1] | ((uint16_t)frame[2] << 8)) : 0u;
    if (rc == OBSCTL_PROTO_ERR_CRC) {
      obsctl_app.crc_errors++;
    }
    obsctl_link_nak(type, seq, obsctl_proto_nak_reason(rc));
    return 0;
  }
  if (f.type & OBSCTL_PROTO_DIR_TO_HOST_BIT) {
    /* A firmware-to-host type sent to the firmware is not a command. */
    obsctl_link_nak(f.type, f.seq, OBSCTL_PROTO_NAK_UNKNOWN_TYPE);
    return 0;
  }
  rc = obsctl_proto_check_length(&f, NULL);
  if (rc != OBSCTL_PROTO_OK) {
    nak(&f, rc);
    return 0;
  }
  pending = f;
  return 1;
}

uint8_t obsctl_cmd_apply_long(void)
{
  return !acked_next && (pending.type == OBSCTL_PROTO_MSG_RESET || pending.type == OBSCTL_PROTO_MSG_SET_SCENARIO);
}

uint16_t obsctl_cmd_apply_cycles(void)
{
  return obsctl_cmd_apply_long() ? OBSCTL_FW_CMD_APPLY_LONG_CYCLES : OBSCTL_FW_CMD_APPLY_CYCLES;
}

uint8_t obsctl_cmd_apply(void)
{
  const obsctl_proto_frame_t f = pending;
  if (acked_next) {
    acked_next = 0;
    obsctl_link_ack(f.type, f.seq);
    return 1;
  }
  switch (f.type) {
    case OBSCTL_PROTO_MSG_PING:
      obsctl_link_ping_reply(f.seq);
      return 1;
    case OBSCTL_PROTO_MSG_START:
      obsctl_app.running = 1;
      break;
    case OBSCTL_PROTO_MSG_STOP:
      obsctl_app.running = 0;
      break;
    case OBSCTL_PROTO_MSG_RESET:
      obsctl_app_reset_loop();
      acked_next = 1;
      return 0;
    case OBSCTL_PROTO_MSG_SET_SCENARIO: {
      uint8_t s = 0;
      (void)obsctl_proto_decode_set_scenario(&f, &s);
      if (obsctl_loop_set_scenario(&obsctl_app.loop, s) != 0) {
        obsctl_link_nak(f.type, f.seq, OBSCTL_PROTO_NAK_BAD_ARGUMENT);
        return 1;
      }
      acked_next = 1;
      return 0;
    }
    case OBSCTL_PROTO_MSG_SET_DECIMATION: {
      uint16_t d = 0;
      (void)obsctl_proto_decode_set_decimation(&f, &d);
      if (d == 0) {
        obsctl_link_nak(f.type, f.seq, OBSCTL_PROTO_NAK_BAD_ARGUMENT);
        return 1;
      }
      decimation.seq = f.seq;
      decimation.busy = 1;
      decimation.div.den = d;
      decimation_start();
      return 1; /* ACKed by obsctl_cmd_run() once applied */
    }
    case OBSCTL_PROTO_MSG_STATUS:
      obsctl_link_status_reply(f.seq);
      return 1;
    default:
      obsctl_link_nak(f.type, f.seq, OBSCTL_PROTO_NAK_UNKNOWN_TYPE);
      return 1;
  }
  obsctl_link_ack(f.type, f.seq);
  return 1;
}

void obsctl_cmd_frame(const uint8_t *frame, size_t len)
{
  if (obsctl_cmd_parse(frame, len)) {
    while (!obsctl_cmd_apply()) {
    }
  }
}
