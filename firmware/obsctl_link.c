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
} packed_t;

static const obsctl_proto_dims_t dims = {OBSCTL_N, OBSCTL_M, OBSCTL_P};

static packed_t sample_frame = {.reserve = 1};
static packed_t reply_frame = {.reserve = 0};
/* Packed frames, oldest first; at most the two buffers. */
static packed_t *queue[2];
static uint8_t queue_len;
static obsctl_proto_stuffer_t stuffer;
static uint8_t stuffing; /* queue[0] is being stuffed into the TX slot being filled */

static uint16_t next_seq(void)
{
  return obsctl_app.tx_seq++;
}

static obsctl_proto_writer_t *begin(packed_t *f, uint8_t type)
{
  obsctl_proto_writer_begin(&f->w, f->raw, sizeof f->raw, type, next_seq());
  return &f->w;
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
  obsctl_proto_sample_t s;
  if (sample_frame.queued) {
    return 0;
  }
  s.step = r->step;
  /* obsctl_real is float on the AVR: the record's arrays are the wire's f32. */
  s.x = (float *)r->x;
  s.xhat = (float *)r->xhat;
  s.u = (float *)r->u;
  s.y = (float *)r->y;
  s.cycles = cycles;
  s.overruns = (uint16_t)obsctl_app.overruns;
  s.drops = (uint16_t)obsctl_app.drops;
  obsctl_proto_writer_sample(begin(&sample_frame, OBSCTL_PROTO_MSG_SAMPLE), &dims, &s);
  enqueue(&sample_frame);
  return 1;
}

uint8_t obsctl_link_reply_free(void)
{
  return !reply_frame.queued;
}

void obsctl_link_ack(uint8_t cmd_type, uint16_t cmd_seq)
{
  obsctl_proto_writer_t *w = begin(&reply_frame, OBSCTL_PROTO_MSG_ACK);
  obsctl_proto_writer_u8(w, cmd_type);
  obsctl_proto_writer_u16(w, cmd_seq);
  enqueue(&reply_frame);
}

void obsctl_link_nak(uint8_t cmd_type, uint16_t cmd_seq, uint8_t reason)
{
  obsctl_proto_writer_t *w = begin(&reply_frame, OBSCTL_PROTO_MSG_NAK);
  obsctl_proto_writer_u8(w, cmd_type);
  obsctl_proto_writer_u16(w, cmd_seq);
  obsctl_proto_writer_u8(w, reason);
  enqueue(&reply_frame);
}

void obsctl_link_ping_reply(uint16_t cmd_seq)
{
  static const uint8_t hash[OBSCTL_PROTO_SPEC_HASH_BYTES] = OBSCTL_SPEC_HASH_BYTES;
  obsctl_proto_writer_t *w = begin(&reply_frame, OBSCTL_PROTO_MSG_PING_REPLY);
  obsctl_proto_writer_u16(w, cmd_seq);
  obsctl_proto_writer_u8(w, OBSCTL_PROTO_VERSION);
  obsctl_proto_writer_u8(w, OBSCTL_N);
  obsctl_proto_writer_u8(w, OBSCTL_M);
  obsctl_proto_writer_u8(w, OBSCTL_P);
  obsctl_proto_writer_bytes(w, hash, OBSCTL_PROTO_SPEC_HASH_BYTES);
  enqueue(&reply_frame);
}

void obsctl_link_status_reply(uint16_t cmd_seq)
{
  const uint32_t worst = obsctl_app.max_cycles;
  obsctl_proto_writer_t *w = begin(&reply_frame, OBSCTL_PROTO_MSG_STATUS_REPLY);
  obsctl_proto_writer_u16(w, cmd_seq);
  obsctl_proto_writer_u8(w, (uint8_t)(obsctl_app.running ? OBSCTL_PROTO_STATUS_RUNNING : 0u));
  obsctl_proto_writer_u8(w, obsctl_app.loop.noise.scenario);
  obsctl_proto_writer_u16(w, obsctl_app.decimation);
  obsctl_proto_writer_u32(w, obsctl_loop_state(&obsctl_app.loop)->step);
  obsctl_proto_writer_u32(w, obsctl_app.overruns);
  obsctl_proto_writer_u32(w, obsctl_app.drops);
  obsctl_proto_writer_u32(w, obsctl_app.crc_errors);
  obsctl_proto_writer_u32(w, obsctl_app.rx.overlong + obsctl_app.rx.malformed);
  obsctl_proto_writer_u32(w, obsctl_app.min_cycles);
  obsctl_proto_writer_u32(w, worst);
  obsctl_proto_writer_u32(w, worst == 0 ? 0u : OBSCTL_FW_BUDGET_CYCLES_AT_1HZ / worst);
  enqueue(&reply_frame);
}

uint8_t obsctl_link_pending(void)
{
  return queue_len != 0;
}

uint8_t obsctl_link_stuff(uint8_t bytes)
{
  size_t len = 0;
  if (queue_len == 0) {
    return 0;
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
