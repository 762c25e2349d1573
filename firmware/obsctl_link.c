/* obsctl_link.c - see obsctl_link.h */
#include "obsctl_link.h"

#include <stddef.h>
#include <string.h>
#include <util/atomic.h>

#include "obsctl_app.h"
#include "obsctl_fw_config.h"
#include "obsctl_uart.h"

/* A frame produced and not yet packed: what it will say. */
typedef struct {
  uint8_t queued;
  uint8_t type;
  uint16_t seq;
  /* A sample: the record of its step, held in the loop's spare record until the
     signals are packed (then released), packed into its TX slot in parts, one signal
     converted to the wire's float per call (fx_float_bits). */
  obsctl_loop_record_t *rec;
  uint8_t converted;
  /* The signal `converted` is an output computed when read (obsctl_loop_field), and
     that was done in a slice of its own, into rec.y: the record leaves it unset. */
  uint8_t computed;
  uint32_t cycles;
  uint16_t overruns;
  uint16_t drops;
  /* A reply. */
  uint16_t cmd_seq;
  uint8_t cmd_type;
  uint8_t reason;
} frame_t;


/* Signal i of a sample in wire order (x, xhat, u, y): kind and index. */
static uint8_t sample_signal(uint8_t i, uint8_t *index)
{
  if (i < OBSCTL_N) {
    *index = i;
    return OBSCTL_SIGNAL_X;
  }
  i = (uint8_t)(i - OBSCTL_N);
  if (i < OBSCTL_N) {
    *index = i;
    return OBSCTL_SIGNAL_XHAT;
  }
  i = (uint8_t)(i - OBSCTL_N);
  if (i < OBSCTL_M) {
    *index = i;
    return OBSCTL_SIGNAL_U;
  }
  *index = (uint8_t)(i - OBSCTL_M);
  return OBSCTL_SIGNAL_Y;
}

#if OBSCTL_LOOP_FIXED
/* raw 2^-frac as float32 bits, in integers: what obsctl_loop_value() returns (the int32
   rounded to nearest even, then scaled exactly), in ~100 cycles instead of ~200 for
   avr-libc's conversion and ldexpf. |raw| 2^-frac is far from float's range limits
   (frac <= 31), so there is no subnormal or infinite case. */
static uint32_t fx_float_bits(int32_t raw, uint8_t frac)
{
  uint32_t a;
  uint16_t hi = 0; /* sign, exponent and the mantissa's top 7 bits */
  uint8_t e = (uint8_t)(127 + 31 - frac); /* the exponent of a's bit 31 */
  uint32_t m;
  uint8_t low;
  if (raw == 0) {
    return 0;
  }
  if (raw < 0) {
    hi = 0x8000u;
    a = (uint32_t)0 - (uint32_t)raw;
  } else {
    a = (uint32_t)raw;
  }
  while (!(a & 0xFF000000UL)) {
    a <<= 8;
    e = (uint8_t)(e - 8u);
  }
  while (!(a & 0x80000000UL)) {
    a <<= 1;
    e--;
  }
  m = a >> 8;
  low = (uint8_t)a;
  if (low > 0x80u || (low == 0x80u && (m & 1u))) {
    m++;
    if (m == 0x01000000UL) {
      m >>= 1;
      e++;
    }
  }
  /* Whole bytes and one 7-bit shift of 16 bits: a 32-bit shift by 23 is a 23-turn loop. */
  hi |= (uint16_t)((uint16_t)e << 7) | (uint16_t)((uint8_t)(m >> 16) & 0x7Fu);
  return ((uint32_t)hi << 16) | (uint16_t)m;
}
#endif

#if OBSCTL_LOOP_FIXED
/* Whether signal i is an output the step does not compute (obsctl_loop_field computes
   it from the record when read, a sine: a call of its own, so that the UART is fed
   between it and its conversion). */
static uint8_t computed_when_read(uint8_t i)
{
  static const uint8_t in_loop[OBSCTL_P] = OBSCTL_FX_Y_IN_LOOP;
  return i >= 2u * OBSCTL_N + OBSCTL_M && !in_loop[i - 2u * OBSCTL_N - OBSCTL_M];
}
#endif

/* Signal i of a sample, as the bits of the wire's float32. */
static uint32_t sample_bits(const obsctl_loop_record_t *r, uint8_t i)
{
  uint8_t index;
  const uint8_t kind = sample_signal(i, &index);
#if OBSCTL_LOOP_FIXED
  /* The record's own fields: an output computed when read is in y by now (its slice). */
  const obsctl_loop_value_t raw = kind == OBSCTL_SIGNAL_X      ? r->x[index]
                                  : kind == OBSCTL_SIGNAL_XHAT ? r->xhat[index]
                                  : kind == OBSCTL_SIGNAL_U    ? r->u[index]
                                                               : r->y[index];
  return fx_float_bits(raw, obsctl_loop_frac(kind, index));
#else
  const float v = obsctl_loop_value(r, kind, index);
  uint32_t bits;
  memcpy(&bits, &v, sizeof bits);
  return bits;
#endif
}

/* Two samples, so that the one produced while the previous is still on its way (a
   reply ahead of it) is not dropped; one reply. */
static frame_t samples[2];
static uint8_t sample_next;
static frame_t reply_frame;
/* Produced frames, oldest first. */
static frame_t *queue[3];
static uint8_t queue_len;
/* queue[0], once started: packed straight into the TX slot it claimed (not committed
   yet, so the UART does not see it), then, once packed, stuffed there in place. */
static uint8_t started;
static uint8_t packed;
static uint8_t *slot;
static obsctl_proto_writer_t writer;
static obsctl_proto_stuffer_t stuffer;

/* The seqs of samples the tick interrupt dropped are skipped first, so that the host
   sees the gap. */
static uint8_t seq_skipped_seen;

static uint16_t next_seq(void)
{
  const uint8_t skipped = obsctl_app.seq_skipped;
  obsctl_app.tx_seq = (uint16_t)(obsctl_app.tx_seq + (uint8_t)(skipped - seq_skipped_seen));
  seq_skipped_seen = skipped;
  return obsctl_app.tx_seq++;
}

static void release(frame_t *f)
{
  if (f->type == OBSCTL_PROTO_MSG_SAMPLE && f->rec != NULL) {
    f->rec = NULL;
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE)
    {
      obsctl_loop_release(&obsctl_app.loop);
    }
  }
}

static void enqueue(frame_t *f)
{
  f->queued = 1;
  queue[queue_len++] = f;
}

static void dequeue(void)
{
  release(queue[0]);
  queue[0]->queued = 0;
  queue[0] = queue[1];
  queue[1] = queue[2];
  queue_len--;
  started = 0;
  packed = 0;
}

void obsctl_link_drop(void)
{
  (void)next_seq();
  obsctl_app_count_drop();
}

uint8_t obsctl_link_sample(obsctl_loop_record_t *r)
{
  frame_t *f = &samples[sample_next];
  if (f->queued) {
    return 0;
  }
  f->rec = r;
  f->cycles = obsctl_app.sample_cycles;
  f->overruns = obsctl_app.sample_overruns;
  f->drops = obsctl_app.sample_drops;
  f->converted = 0;
  f->computed = 0;
  f->type = OBSCTL_PROTO_MSG_SAMPLE;
  f->seq = next_seq();
  enqueue(f);
  sample_next ^= 1u;
  return 1;
}

uint8_t obsctl_link_reply_free(void)
{
  return !reply_frame.queued;
}

/* A reply is only described here; it is packed when its turn comes, from the state of that moment, which is still between
   the command and the reply's arrival. */
static void reply(uint8_t type, uint16_t cmd_seq, uint8_t cmd_type, uint8_t reason)
{
  reply_frame.type = type;
  reply_frame.seq = next_seq();
  reply_frame.cmd_seq = cmd_seq;
  reply_frame.cmd_type = cmd_type;
  reply_frame.reason = reason;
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

/* A reply, whole (a SAMPLE is packed in parts, obsctl_link_stuff()). */
/* A reply in two slices: begin (a STATUS_REPLY's figures taken then) and, but for an
   ACK or a NAK which are done at once, the body; a SAMPLE is packed in parts of its own
   (obsctl_link_stuff()). */
static obsctl_proto_status_reply_t status;

static void status_figures(obsctl_proto_status_reply_t *r);

static uint8_t pack_begin(const frame_t *f, uint8_t *out)
{
  obsctl_proto_writer_t *w = &writer;
  obsctl_proto_writer_begin(w, out, OBSCTL_FW_SLOT_BYTES, f->type, f->seq);
  switch (f->type) {
    case OBSCTL_PROTO_MSG_ACK:
    case OBSCTL_PROTO_MSG_NAK:
      obsctl_proto_writer_u8(w, f->cmd_type);
      obsctl_proto_writer_u16(w, f->cmd_seq);
      if (f->type == OBSCTL_PROTO_MSG_NAK) {
        obsctl_proto_writer_u8(w, f->reason);
      }
      return 1;
    case OBSCTL_PROTO_MSG_PING_REPLY:
      return 0;
    default: { /* STATUS_REPLY */
      obsctl_proto_status_reply_t *r = &status;
      uint8_t t;
      do { /* the interrupt's figures, all of one tick */
        t = obsctl_app_tick8();
        status_figures(r);
      } while (t != obsctl_app_tick8());
      r->cmd_seq = f->cmd_seq;
      obsctl_uart_rx_counts(&r->rx_bytes, &r->rx_dropped, &r->rx_overruns);
      /* As of the last refresh: a few ticks behind max_cycles while the loop runs, none
         once it is stopped (main.c). */
      r->max_rate_hz = obsctl_app.max_rate_hz;
      return 0;
    }
  }
}

static void status_figures(obsctl_proto_status_reply_t *r)
{
  r->flags = (uint8_t)(obsctl_app.running ? OBSCTL_PROTO_STATUS_RUNNING : 0u);
  r->scenario = obsctl_app.loop.noise.scenario;
  r->decimation = obsctl_app.decimation;
  r->step = obsctl_loop_state(&obsctl_app.loop)->step;
  r->overruns = obsctl_app.overruns;
  r->drops = obsctl_app.drops;
  r->crc_errors = obsctl_app.crc_errors;
  r->rx_errors = obsctl_app.rx.overlong + obsctl_app.rx.malformed;
  r->min_cycles = obsctl_app.min_cycles;
  r->max_cycles = obsctl_app.max_cycles;
  r->max_cycles_rx = obsctl_app.max_cycles_rx;
}

static void pack_body(const frame_t *f)
{
  static const uint8_t hash[OBSCTL_PROTO_SPEC_HASH_BYTES] = OBSCTL_SPEC_HASH_BYTES;
  obsctl_proto_writer_t *w = &writer;
  if (f->type == OBSCTL_PROTO_MSG_PING_REPLY) {
    obsctl_proto_writer_u16(w, f->cmd_seq);
    obsctl_proto_writer_u8(w, OBSCTL_PROTO_VERSION);
    obsctl_proto_writer_u8(w, OBSCTL_N);
    obsctl_proto_writer_u8(w, OBSCTL_M);
    obsctl_proto_writer_u8(w, OBSCTL_P);
    obsctl_proto_writer_bytes(w, hash, OBSCTL_PROTO_SPEC_HASH_BYTES);
  } else {
    obsctl_proto_writer_status_reply(w, &status);
  }
}

uint8_t obsctl_link_pending(void)
{
  return queue_len != 0;
}

static uint8_t begin_stuffing(void)
{
  if (obsctl_proto_stuffer_begin(&stuffer, &writer, slot, OBSCTL_FW_SLOT_BYTES) != OBSCTL_PROTO_OK) {
    dequeue(); /* cannot happen: every frame fits a slot (obsctl_fw_config.h) */
    return 1;
  }
  packed = 1;
  return 1;
}

uint8_t obsctl_link_stuff(uint8_t bytes)
{
  size_t len = 0;
  frame_t *f;
  if (queue_len == 0) {
    return 0;
  }
  f = queue[0];
  if (!started) {
    slot = obsctl_uart_tx_claim(f->type == OBSCTL_PROTO_MSG_SAMPLE ? 1u : 0u);
    if (slot == NULL) {
      if (f->type != OBSCTL_PROTO_MSG_SAMPLE) {
        return 0; /* a reply waits for the line to free a slot */
      }
      obsctl_app_count_drop(); /* its seq is already used: the host sees the gap */
      dequeue();
      return 1;
    }
    started = 1;
    if (f->type == OBSCTL_PROTO_MSG_SAMPLE) {
      obsctl_proto_writer_begin(&writer, slot, OBSCTL_FW_SLOT_BYTES, f->type, f->seq);
      obsctl_proto_writer_sample_head(&writer, f->rec->step);
      return 1;
    }
    return pack_begin(f, slot) ? begin_stuffing() : 1;
  }
  if (!packed && f->type != OBSCTL_PROTO_MSG_SAMPLE) {
    pack_body(f);
    return begin_stuffing();
  }
  if (!packed) { /* a sample: its next signal, or its tail */
    if (f->converted < OBSCTL_SAMPLE_SIGNALS) {
#if OBSCTL_LOOP_FIXED
      if (computed_when_read(f->converted) && !f->computed) {
        const uint8_t j = (uint8_t)(f->converted - 2u * OBSCTL_N - OBSCTL_M);
        f->rec->y[j] = obsctl_loop_field(f->rec, OBSCTL_SIGNAL_Y, j);
        f->computed = 1;
        return 1;
      }
#endif
      obsctl_proto_writer_u32(&writer, sample_bits(f->rec, f->converted));
      f->converted++;
      f->computed = 0;
      return 1;
    }
    obsctl_proto_writer_sample_tail(&writer, f->cycles, f->overruns, f->drops);
    release(f);
    return begin_stuffing();
  }
  /* In chunks, the UART fed between them, so that the line does not go idle. */
  while (bytes != 0) {
    const uint8_t chunk = bytes < OBSCTL_FW_STUFF_CHUNK_BYTES ? bytes : OBSCTL_FW_STUFF_CHUNK_BYTES;
    bytes = (uint8_t)(bytes - chunk);
    if (obsctl_proto_stuffer_run(&stuffer, chunk, &len)) {
      obsctl_uart_tx_commit((uint8_t)len);
      dequeue();
      break;
    }
    obsctl_uart_tx_poll();
  }
  return 1;
}
