/* obsctl_link.c - see obsctl_link.h */
#include "obsctl_link.h"

#include <stddef.h>

#include "obsctl_app.h"
#include "obsctl_fw_config.h"
#include "obsctl_uart.h"

typedef struct {
  uint8_t raw[OBSCTL_FW_SLOT_BYTES]; /* packed at raw + 1, as the protocol's writer does */
  obsctl_proto_writer_t w;
  uint8_t reserve; /* TX slots to leave free when it is stuffed: samples leave one for replies */
  uint8_t queued;
  uint8_t packed;  /* raw holds the frame (a reply is packed when its turn comes) */
  /* A reply's description until it is packed. */
  uint8_t type;
  uint16_t seq;
  uint16_t cmd_seq;
  uint8_t cmd_type;
  uint8_t reason;
} packed_t;

static const obsctl_proto_dims_t dims = {OBSCTL_N, OBSCTL_M, OBSCTL_P};

static packed_t sample_frame = {.reserve = 1};
static packed_t reply_frame = {.reserve = 0};
static obsctl_loop_record_t sample_snapshot;
static uint32_t sample_cycles;
static uint16_t sample_overruns, sample_drops;
/* Packed frames, oldest first; at most the two buffers. */
static packed_t *queue[2];
static uint8_t queue_len;
static obsctl_proto_stuffer_t stuffer;
static uint8_t stuffing; /* queue[0] is being stuffed into the TX slot being filled */

static uint16_t next_seq(void)
{
  return obsctl_app.tx_seq++;
}

static void enqueue(packed_t *f)
{
  f->queued = 1;
  queue[queue_len++] = f;
}

static void dequeue(void)
{
  queue[0]->queued = 0;
  queue[0] = queue[1];
  queue_len--;
  stuffing = 0;
}

void obsctl_link_drop(void)
{
  (void)next_seq();
  obsctl_app.drops++;
}

uint8_t obsctl_link_sample(const obsctl_loop_record_t *r, uint32_t cycles)
{
  if (sample_frame.queued) {
    return 0;
  }
  /* A copy now (the record is overwritten by the next step), packed when its turn
     comes: the copy is ~400 cycles, packing ~600 more, and the tick that ran the step
     has only the slack after it. */
  sample_snapshot = *r;
  sample_cycles = cycles;
  sample_overruns = (uint16_t)obsctl_app.overruns;
  sample_drops = (uint16_t)obsctl_app.drops;
  sample_frame.type = OBSCTL_PROTO_MSG_SAMPLE;
  sample_frame.seq = next_seq();
  sample_frame.packed = 0;
  enqueue(&sample_frame);
  return 1;
}

static void pack_sample(packed_t *f)
{
  obsctl_proto_sample_t s;
  s.step = sample_snapshot.step;
  /* obsctl_real is float on the AVR: the record's arrays are the wire's f32. */
  s.x = (float *)sample_snapshot.x;
  s.xhat = (float *)sample_snapshot.xhat;
  s.u = (float *)sample_snapshot.u;
  s.y = (float *)sample_snapshot.y;
  s.cycles = sample_cycles;
  s.overruns = sample_overruns;
  s.drops = sample_drops;
  obsctl_proto_writer_begin(&f->w, f->raw, sizeof f->raw, OBSCTL_PROTO_MSG_SAMPLE, f->seq);
  obsctl_proto_writer_sample(&f->w, &dims, &s);
  f->packed = 1;
}

uint8_t obsctl_link_reply_free(void)
{
  return !reply_frame.queued;
}

/* A reply is only described here (the command job must stay short at 5 kHz); it is
   packed when its turn to be stuffed comes, from the state of that moment, which is
   still between the command and the reply's arrival. */
static void reply(uint8_t type, uint16_t cmd_seq, uint8_t cmd_type, uint8_t reason)
{
  reply_frame.type = type;
  reply_frame.seq = next_seq();
  reply_frame.cmd_seq = cmd_seq;
  reply_frame.cmd_type = cmd_type;
  reply_frame.reason = reason;
  reply_frame.packed = 0;
  enqueue(&reply_frame);
}

void obsctl_link_ack(uint8_t cmd_type, uint16_t cmd_seq)
{
  reply(OBSCTL_PROTO_MSG_ACK, cmd_seq, cmd_type, 0);
}

void obsctl_link_nak(uint8_t cmd_type, uint16_t cmd_seq, uint8_t reason)
{
  reply(OBSCTL_PROTO_MSG_NAK, cmd_seq, cmd_type, reason);
}

void obsctl_link_ping_reply(uint16_t cmd_seq)
{
  reply(OBSCTL_PROTO_MSG_PING_REPLY, cmd_seq, 0, 0);
}

void obsctl_link_status_reply(uint16_t cmd_seq)
{
  reply(OBSCTL_PROTO_MSG_STATUS_REPLY, cmd_seq, 0, 0);
}

static void pack_reply(packed_t *f)
{
  static const uint8_t hash[OBSCTL_PROTO_SPEC_HASH_BYTES] = OBSCTL_SPEC_HASH_BYTES;
  obsctl_proto_writer_t *w = &f->w;
  obsctl_proto_writer_begin(w, f->raw, sizeof f->raw, f->type, f->seq);
  switch (f->type) {
    case OBSCTL_PROTO_MSG_ACK:
    case OBSCTL_PROTO_MSG_NAK:
      obsctl_proto_writer_u8(w, f->cmd_type);
      obsctl_proto_writer_u16(w, f->cmd_seq);
      if (f->type == OBSCTL_PROTO_MSG_NAK) {
        obsctl_proto_writer_u8(w, f->reason);
      }
      break;
    case OBSCTL_PROTO_MSG_PING_REPLY:
      obsctl_proto_writer_u16(w, f->cmd_seq);
      obsctl_proto_writer_u8(w, OBSCTL_PROTO_VERSION);
      obsctl_proto_writer_u8(w, OBSCTL_N);
      obsctl_proto_writer_u8(w, OBSCTL_M);
      obsctl_proto_writer_u8(w, OBSCTL_P);
      obsctl_proto_writer_bytes(w, hash, OBSCTL_PROTO_SPEC_HASH_BYTES);
      break;
    default: { /* STATUS_REPLY */
      obsctl_proto_status_reply_t r;
      r.cmd_seq = f->cmd_seq;
      r.flags = (uint8_t)(obsctl_app.running ? OBSCTL_PROTO_STATUS_RUNNING : 0u);
      r.scenario = obsctl_app.loop.noise.scenario;
      r.decimation = obsctl_app.decimation;
      r.step = obsctl_loop_state(&obsctl_app.loop)->step;
      r.overruns = obsctl_app.overruns;
      r.drops = obsctl_app.drops;
      r.crc_errors = obsctl_app.crc_errors;
      r.rx_errors = obsctl_app.rx.overlong + obsctl_app.rx.malformed;
      r.min_cycles = obsctl_app.min_cycles;
      r.max_cycles = obsctl_app.max_cycles;
      /* As of the last refresh: at most a few ticks behind max_cycles (main.c). */
      r.max_rate_hz = obsctl_app.max_rate_hz;
      obsctl_proto_writer_status_reply(w, &r);
      break;
    }
  }
  f->packed = 1;
}

uint8_t obsctl_link_pending(void)
{
  return queue_len != 0;
}

uint32_t obsctl_link_next_cycles(void)
{
  return queue_len != 0 && !queue[0]->packed ? OBSCTL_FW_PACK_JOB_CYCLES : OBSCTL_FW_STUFF_JOB_CYCLES;
}

uint8_t obsctl_link_stuff(uint8_t bytes)
{
  size_t len = 0;
  if (queue_len == 0) {
    return 0;
  }
  if (!queue[0]->packed) {
    if (queue[0] == &sample_frame) {
      pack_sample(queue[0]);
    } else {
      pack_reply(queue[0]);
    }
    return 1;
  }
  if (!stuffing) {
    uint8_t *slot = obsctl_uart_tx_claim(queue[0]->reserve);
    if (slot == NULL) {
      if (queue[0]->reserve == 0) {
        return 0; /* a reply waits for the line to free a slot */
      }
      obsctl_app.drops++; /* its seq is already used: the host sees the gap */
      dequeue();
      return 1;
    }
    if (obsctl_proto_stuffer_begin(&stuffer, &queue[0]->w, slot, OBSCTL_FW_SLOT_BYTES) != OBSCTL_PROTO_OK) {
      dequeue(); /* cannot happen: every frame fits a slot (obsctl_fw_config.h) */
      return 1;
    }
    stuffing = 1;
  }
  if (obsctl_proto_stuffer_run(&stuffer, bytes, &len)) {
    obsctl_uart_tx_commit((uint8_t)len);
    dequeue();
  }
  return 1;
}
