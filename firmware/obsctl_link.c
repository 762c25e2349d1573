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
  /* A sample: the record of its step, held in the loop's spare record until its signals
     are copied into its TX slot (then released). The record's words are the wire's
     (protocol: w32, the step's own representation), so packing is one copy; in the
     fixed-point step an output computed when read (obsctl_loop_field) is computed into
     rec->y first, one slice each: next_y is the next output to look at. */
  obsctl_loop_record_t *rec;
  uint8_t next_y;
  uint32_t cycles;
  uint16_t overruns;
  uint16_t drops;
  /* A reply. */
  uint16_t cmd_seq;
  uint8_t cmd_type;
  uint8_t reason;
} frame_t;

/* Where a frame being built is. */
typedef enum {
  LINK_WAITING,  /* no TX buffer yet */
  LINK_PACKING,  /* packed into the buffer it claimed (not committed: the UART does not
                    see it), slice by slice */
  LINK_STUFFING  /* packed: CRC'd and COBS-stuffed there in place, chunk by chunk */
} link_state_t;

/* One frame being built: samples and replies each have one, so that a reply never waits
   for a sample's packing and stuffing (they go to different buffers: the TX slots and
   the UART's reply buffer). */
typedef struct {
  link_state_t state;
  uint8_t *slot;
  obsctl_proto_writer_t writer;
  obsctl_proto_stuffer_t stuffer;
} pipe_t;

/* The record's x, xhat, u, y are the SAMPLE's signals in wire order, 32-bit words with
   nothing between them: one copy packs them all. */
_Static_assert(sizeof(obsctl_loop_value_t) == 4u, "a loop value is a SAMPLE word");
_Static_assert(offsetof(obsctl_loop_record_t, y) + sizeof(((obsctl_loop_record_t *)0)->y) -
                   offsetof(obsctl_loop_record_t, x) == 4u * OBSCTL_SAMPLE_SIGNALS,
               "x, xhat, u, y must be contiguous in the loop's record");

#if OBSCTL_LOOP_FIXED
/* Whether output j is one the step does not compute (obsctl_loop_field computes it from
   the record when read, a sine: a slice of its own, so that the UART is fed between). */
static uint8_t computed_when_read(uint8_t j)
{
  static const uint8_t in_loop[OBSCTL_P] = OBSCTL_FX_Y_IN_LOOP;
  return !in_loop[j];
}
#endif

/* Two samples, so that the one produced while the previous is still on its way (a
   reply ahead of it) is not dropped; one reply. */
static frame_t samples[2];
static uint8_t sample_next;
static frame_t reply_frame;
/* Samples produced, oldest first (the reply is reply_frame.queued). */
static frame_t *queue[2];
static uint8_t queue_len;
static pipe_t sample_pipe;
static pipe_t reply_pipe;

/* The seqs of samples the tick interrupt dropped are skipped first, so that the host
   sees the gap. */
static uint8_t seq_skipped_seen;

/* A stream frame's seq (a sample's, or one given up): the stream's sequence. */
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

static void enqueue_sample(frame_t *f)
{
  f->queued = 1;
  queue[queue_len++] = f;
}

static void dequeue_sample(void)
{
  release(queue[0]);
  queue[0]->queued = 0;
  queue[0] = queue[1];
  queue_len--;
  sample_pipe.state = LINK_WAITING;
}

static void reply_done(void)
{
  reply_frame.queued = 0;
  reply_pipe.state = LINK_WAITING;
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
  f->next_y = 0;
  f->type = OBSCTL_PROTO_MSG_SAMPLE;
  f->seq = next_seq();
  enqueue_sample(f);
  sample_next ^= 1u;
  return 1;
}

uint8_t obsctl_link_reply_free(void)
{
  return !reply_frame.queued;
}

/* A reply is only described here; it is packed when its turn comes, from the state of
   that moment, which is still between the command and the reply's arrival. */
static void reply(uint8_t type, uint16_t cmd_seq, uint8_t cmd_type, uint8_t reason)
{
  reply_frame.type = type;
  reply_frame.seq = obsctl_app.reply_seq++;
  reply_frame.cmd_seq = cmd_seq;
  reply_frame.cmd_type = cmd_type;
  reply_frame.reason = reason;
  obsctl_uart_tx_reply_coming = 1;
  reply_frame.queued = 1;
#if !OBSCTL_FW_TX_INTERRUPT
  obsctl_uart_tx_hurry();
#endif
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

/* A STATUS_REPLY's figures, taken in the first slice of its packing. */
static obsctl_proto_status_reply_t status;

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

/* A reply's first slice: the header, and all of an ACK or a NAK (1: packed). A
   STATUS_REPLY's figures are taken here, all of one tick. */
static uint8_t pack_reply_begin(const frame_t *f)
{
  obsctl_proto_writer_t *const w = &reply_pipe.writer;
  obsctl_proto_writer_begin(w, reply_pipe.slot, OBSCTL_FW_SLOT_BYTES, f->type, f->seq);
  switch (f->type) {
    case OBSCTL_PROTO_MSG_ACK: {
      const obsctl_proto_ack_t a = {f->cmd_type, f->cmd_seq};
      obsctl_proto_writer_ack(w, &a);
      return 1;
    }
    case OBSCTL_PROTO_MSG_NAK: {
      const obsctl_proto_nak_t n = {f->cmd_type, f->cmd_seq, f->reason};
      obsctl_proto_writer_nak(w, &n);
      return 1;
    }
    case OBSCTL_PROTO_MSG_STATUS_REPLY: {
      obsctl_proto_status_reply_t *r = &status;
      uint8_t t;
      OBSCTL_APP_READ_IN_ONE_TICK(t, status_figures(r));
      r->cmd_seq = f->cmd_seq;
      obsctl_uart_rx_counts(&r->rx_bytes, &r->rx_dropped, &r->rx_overruns);
      /* As of the last refresh: a few ticks behind max_cycles while the loop runs, none
         once it is stopped (main.c). */
      r->max_rate_hz = obsctl_app.max_rate_hz;
      return 0;
    }
    default:
      return 0;
  }
}

/* The body of a PING_REPLY or a STATUS_REPLY, in a slice of its own. */
static void pack_reply_body(const frame_t *f)
{
  if (f->type == OBSCTL_PROTO_MSG_PING_REPLY) {
    static const obsctl_proto_ping_reply_t ping = {0, OBSCTL_PROTO_VERSION, OBSCTL_N, OBSCTL_M, OBSCTL_P,
                                                   OBSCTL_SPEC_HASH_BYTES};
    obsctl_proto_ping_reply_t r = ping;
    r.cmd_seq = f->cmd_seq;
    obsctl_proto_writer_ping_reply(&reply_pipe.writer, &r);
  } else {
    obsctl_proto_writer_status_reply(&reply_pipe.writer, &status);
  }
}

/* A sample's slices after its header: the outputs computed when read, one each, then
   its signals in one copy, its tail and the record's release (1: packed). */
static uint8_t pack_sample(frame_t *f)
{
#if OBSCTL_LOOP_FIXED
  while (f->next_y < OBSCTL_P) {
    const uint8_t j = f->next_y++;
    if (computed_when_read(j)) {
      f->rec->y[j] = obsctl_loop_field(f->rec, OBSCTL_SIGNAL_Y, j);
      return 0;
    }
  }
#endif
  obsctl_proto_writer_sample_words(&sample_pipe.writer, f->rec->x, OBSCTL_SAMPLE_SIGNALS);
  obsctl_proto_writer_sample_tail(&sample_pipe.writer, f->cycles, f->overruns, f->drops);
  release(f);
  return 1;
}

/* 1 when it cannot fail: every frame fits a buffer (obsctl_fw_config.h). */
static uint8_t begin_stuffing(pipe_t *pp)
{
  if (obsctl_proto_stuffer_begin(&pp->stuffer, &pp->writer, pp->slot, OBSCTL_FW_SLOT_BYTES) != OBSCTL_PROTO_OK) {
    return 0;
  }
  pp->state = LINK_STUFFING;
  return 1;
}

/* Up to `bytes` of a frame's stuffing, in chunks, the UART fed between them so that the
   line does not go idle; 1 when the frame is complete (its length in *len). A sample's
   stops between chunks when a reply is waiting or the host is talking (bytes received),
   so that the answer goes first. */
static inline __attribute__((always_inline)) uint8_t stuff_chunks(pipe_t *pp, uint8_t bytes, size_t *len)
{
  /* A reply in one call: nothing goes ahead of it. */
  const uint8_t most = pp == &sample_pipe ? OBSCTL_FW_STUFF_CHUNK_BYTES : OBSCTL_FW_SLOT_BYTES;
  while (bytes != 0) {
    const uint8_t chunk = bytes < most ? bytes : most;
    bytes = (uint8_t)(bytes - chunk);
    if (obsctl_proto_stuffer_run(&pp->stuffer, chunk, len)) {
      return 1;
    }
    obsctl_uart_tx_service();
    if (pp == &sample_pipe && (reply_frame.queued || obsctl_uart_rx_waiting())) {
      return 0;
    }
  }
  return 0;
}

uint8_t obsctl_link_pending(void)
{
  return queue_len != 0 || reply_frame.queued;
}

/* The reply's next slice; 0 while it waits for the UART's reply buffer. */
static uint8_t stuff_reply(uint8_t bytes)
{
  size_t len = 0;
  switch (reply_pipe.state) {
    case LINK_WAITING:
      reply_pipe.slot = obsctl_uart_tx_claim_reply();
      if (reply_pipe.slot == NULL) {
        return 0;
      }
      reply_pipe.state = LINK_PACKING;
      if (pack_reply_begin(&reply_frame) && !begin_stuffing(&reply_pipe)) {
        reply_done();
      }
      return 1;
    case LINK_PACKING:
      pack_reply_body(&reply_frame);
      if (!begin_stuffing(&reply_pipe)) {
        reply_done();
      }
      return 1;
    case LINK_STUFFING:
    default:
      if (stuff_chunks(&reply_pipe, bytes, &len)) {
        obsctl_uart_tx_commit_reply((uint8_t)len);
#if !OBSCTL_FW_TX_INTERRUPT
        obsctl_uart_tx_hurry();
#endif
        reply_done();
      }
      return 1;
  }
}

/* The oldest sample's next slice. Flattened: the stuffer (which replies call too) inlined
   here costs a sample ~36 cycles a byte instead of ~50 called (`make -f Makefile.avr
   profile`, 5 kHz), which at 5 kHz is what the densest decimation rests on. */
__attribute__((flatten)) static uint8_t stuff_sample(uint8_t bytes)
{
  size_t len = 0;
  frame_t *const f = queue[0];
  switch (sample_pipe.state) {
    case LINK_WAITING:
      sample_pipe.slot = obsctl_uart_tx_claim(0);
      if (sample_pipe.slot == NULL) {
        obsctl_app_count_drop(); /* its seq is already used: the host sees the gap */
        dequeue_sample();
        return 1;
      }
      sample_pipe.state = LINK_PACKING;
      obsctl_proto_writer_begin(&sample_pipe.writer, sample_pipe.slot, OBSCTL_FW_SLOT_BYTES, f->type, f->seq);
      obsctl_proto_writer_sample_head(&sample_pipe.writer, f->rec->step);
      return 1;
    case LINK_PACKING:
      if (pack_sample(f) && !begin_stuffing(&sample_pipe)) {
        dequeue_sample();
      }
      return 1;
    case LINK_STUFFING:
    default:
      if (stuff_chunks(&sample_pipe, bytes, &len)) {
        obsctl_uart_tx_commit((uint8_t)len);
        dequeue_sample();
      }
      return 1;
  }
}

/* Whether the tick interrupt samples one of the next two steps (a consistent read). */
static uint8_t sample_due_soon(void)
{
  uint8_t t;
  uint16_t until;
  OBSCTL_APP_READ_IN_ONE_TICK(t, until = obsctl_app.until_sample);
  return until <= 2u;
}

uint8_t obsctl_link_stuff(uint8_t bytes)
{
  /* A sample whose record is still held is packed first when the next sample is due
     within two ticks (packing releases the record, without which the tick interrupt would
     drop that one: after a RESET, step 0's); otherwise a reply goes first, even past a
     sample half built: a command is answered after the frame on the line at most, and
     the sample carries on where it was afterwards. */
  if (queue_len != 0 && sample_pipe.state != LINK_STUFFING && sample_due_soon()) {
    return stuff_sample(bytes);
  }
  if (reply_frame.queued && stuff_reply(bytes)) {
    return 1;
  }
  /* No sample is stuffed while the host talks or a reply is on its way (its slot could
     not start then anyway): the main loop's time goes to the answer. It is still packed,
     which releases its record for the next one; samples produced meanwhile wait in the
     queue, then are dropped and counted. */
  if (queue_len == 0 ||
      (sample_pipe.state == LINK_STUFFING && (reply_frame.queued || obsctl_uart_tx_slots_held()))) {
    return 0;
  }
  return stuff_sample(bytes);
}
