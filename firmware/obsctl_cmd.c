/* obsctl_cmd.c - see obsctl_cmd.h */
#include "obsctl_cmd.h"

#include <util/atomic.h>

#include "obsctl_app.h"
#include "obsctl_fw_config.h"
#include "obsctl_link.h"

/* The decimation is computed for a step a little ahead (k0 = the next step + LEAD): the
   division (~600 cycles, which the tick interrupt may cut into several times) then still
   ends before k0, and the steps from the next one to k0, plus from k0 to its next
   multiple of d, less whole decimations, are the steps until the next sampled one. */
#define DECIMATION_LEAD_STEPS 32u

/* Steps until the next sampled one, counting it, when step k1 runs next and k0 % d = r. */
static uint16_t until_sample_at(uint32_t k0, uint16_t d, uint16_t r, uint32_t k1)
{
  uint16_t until = (uint16_t)((uint16_t)(k0 - k1) + (r == 0 ? 0u : (uint16_t)(d - r)));
  while (until >= d) { /* at most DECIMATION_LEAD_STEPS / d + 1 times */
    until = (uint16_t)(until - d);
  }
  return (uint16_t)(until + 1u);
}

/* Step k is sampled iff k % d == 0 from the next step on. The counters are written with
   interrupts off, and only if no tick came since the step they were computed for was
   read (the tick interrupt counts until_sample down): a few cycles with interrupts off
   instead of the whole computation. */
static void set_decimation(uint16_t d)
{
  for (;;) {
    const uint32_t k0 = obsctl_app_next_step() + DECIMATION_LEAD_STEPS;
    const uint16_t r = (uint16_t)(k0 % d);
    for (;;) {
      const uint8_t t = obsctl_app_tick8();
      const uint32_t k1 = obsctl_app_next_step();
      uint16_t until;
      uint8_t done = 0;
      if (k1 > k0) {
        break; /* slower than the lead: again from a new k0 */
      }
      until = until_sample_at(k0, d, r, k1);
      ATOMIC_BLOCK(ATOMIC_RESTORESTATE)
      {
        if (obsctl_app_tick8() == t) {
          obsctl_app.decimation = d;
          obsctl_app.until_sample = until;
          done = 1;
        }
      }
      if (done) {
        return;
      }
    }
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
/* RESET and SET_SCENARIO: posted, ACKed once served. */
static uint8_t acked_next;

static void post(uint8_t request)
{
  /* request_scenario before the request: the compiler must not sink it past. */
  __asm__ volatile("" ::: "memory");
  obsctl_app.request = request;
  acked_next = 1;
}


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
  if (rc == OBSCTL_PROTO_ERR_ARG) {
    /* A type whose length depends on the plant (HIL_Y): no command of this handler (the
       HIL firmware takes HIL_Y before it), and ERR_ARG has no NAK reason of its own. */
    rc = OBSCTL_PROTO_ERR_TYPE;
  }
  if (rc != OBSCTL_PROTO_OK) {
    nak(&f, rc);
    return 0;
  }
  pending = f;
  return 1;
}

uint8_t obsctl_cmd_apply(void)
{
  const obsctl_proto_frame_t f = pending;
  if (acked_next) {
    if (obsctl_app.request != OBSCTL_APP_REQ_NONE) {
      return 0;
    }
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
      post(OBSCTL_APP_REQ_RESET);
      return 0;
    case OBSCTL_PROTO_MSG_SET_SCENARIO: {
      uint8_t s = 0;
      (void)obsctl_proto_decode_set_scenario(&f, &s);
      if (s >= OBSCTL_SCENARIO_COUNT) {
        obsctl_link_nak(f.type, f.seq, OBSCTL_PROTO_NAK_BAD_ARGUMENT);
        return 1;
      }
      obsctl_app.request_scenario = s;
      post(OBSCTL_APP_REQ_SCENARIO);
      return 0;
    }
    case OBSCTL_PROTO_MSG_SET_DECIMATION: {
      uint16_t d = 0;
      (void)obsctl_proto_decode_set_decimation(&f, &d);
      if (d == 0) {
        obsctl_link_nak(f.type, f.seq, OBSCTL_PROTO_NAK_BAD_ARGUMENT);
        return 1;
      }
      set_decimation(d);
      break;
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
      obsctl_app_serve_request(); /* this firmware steps its loop from the main loop */
    }
  }
}
