/*
  obsctl_protocol.c - framing and message packing (see obsctl_protocol.h)

  Every multi-byte field is packed byte by byte with shifts, so the wire format
  does not depend on the compiler's struct padding or the CPU's byte order.
*/
#include "obsctl_protocol.h"

#include <float.h>
#include <string.h>

/* f32 on the wire is the binary32 bit pattern; both targets must have it. */
_Static_assert(sizeof(float) == 4, "float must be 32 bits");
_Static_assert(FLT_RADIX == 2 && FLT_MANT_DIG == 24 && FLT_MAX_EXP == 128,
               "float must be IEEE-754 binary32");
_Static_assert(OBSCTL_PROTO_PING_REPLY_PAYLOAD_BYTES == 38u, "PING_REPLY layout");
_Static_assert(OBSCTL_PROTO_WIRE_BYTES(OBSCTL_PROTO_MAX_PAYLOAD_BYTES) == OBSCTL_PROTO_MAX_WIRE_BYTES,
               "max wire size");

/* ---- writer ---------------------------------------------------------- */

/* The unstuffed frame starts here; one byte is all the COBS overhead a frame
   of at most 254 bytes can have, so stuffing in place never overtakes it. */
#define RAW_OFFSET 1u

/* Reserves n bytes, or records why it cannot: a cap too small for this frame
   is OVERFLOW; a frame that no cap could hold (over the protocol maximum) is ARG. */
static uint8_t *writer_room(obsctl_proto_writer_t *w, uint8_t n)
{
  uint8_t *p = w->p;
  if (w->status != OBSCTL_PROTO_OK) {
    return NULL;
  }
  if ((size_t)(w->end - p) < n) {
    size_t max_end = RAW_OFFSET + OBSCTL_PROTO_MAX_FRAME_BYTES - OBSCTL_PROTO_CRC_BYTES;
    w->status = ((size_t)(w->end - w->wire) < max_end) ? OBSCTL_PROTO_ERR_OVERFLOW
                                                       : OBSCTL_PROTO_ERR_ARG;
    return NULL;
  }
  w->p = p + n;
  return p;
}

static void put_u16(uint8_t *p, uint16_t v)
{
  p[0] = (uint8_t)(v & 0xFFu);
  p[1] = (uint8_t)(v >> 8);
}

static void put_u32(uint8_t *p, uint32_t v)
{
  p[0] = (uint8_t)(v & 0xFFu);
  p[1] = (uint8_t)(v >> 8);
  p[2] = (uint8_t)(v >> 16);
  p[3] = (uint8_t)(v >> 24);
}

void obsctl_proto_writer_begin(obsctl_proto_writer_t *w, uint8_t *wire, size_t cap,
                               uint8_t type, uint16_t seq)
{
  /* Room below end: everything but the COBS byte, the delimiter and the CRC,
     and never more than the protocol maximum. */
  size_t limit = RAW_OFFSET + OBSCTL_PROTO_MAX_FRAME_BYTES - OBSCTL_PROTO_CRC_BYTES;
  uint8_t *p;
  w->wire = wire;
  w->status = OBSCTL_PROTO_OK;
  if (wire == NULL) {
    w->p = w->end = NULL;
    w->status = OBSCTL_PROTO_ERR_ARG;
    return;
  }
  if (cap < RAW_OFFSET + 1u + OBSCTL_PROTO_CRC_BYTES) {
    limit = RAW_OFFSET;
  } else if (cap - 1u - OBSCTL_PROTO_CRC_BYTES < limit) {
    limit = cap - 1u - OBSCTL_PROTO_CRC_BYTES;
  }
  w->p = wire + RAW_OFFSET;
  w->end = wire + limit;
  p = writer_room(w, OBSCTL_PROTO_HEADER_BYTES);
  if (p != NULL) {
    p[0] = type;
    put_u16(p + 1, seq);
  }
}

void obsctl_proto_writer_u8(obsctl_proto_writer_t *w, uint8_t v)
{
  uint8_t *p = writer_room(w, 1);
  if (p != NULL) {
    *p = v;
  }
}

void obsctl_proto_writer_u16(obsctl_proto_writer_t *w, uint16_t v)
{
  uint8_t *p = writer_room(w, 2);
  if (p != NULL) {
    put_u16(p, v);
  }
}

void obsctl_proto_writer_u32(obsctl_proto_writer_t *w, uint32_t v)
{
  uint8_t *p = writer_room(w, 4);
  if (p != NULL) {
    put_u32(p, v);
  }
}

void obsctl_proto_writer_f32(obsctl_proto_writer_t *w, float v)
{
  uint32_t bits;
  memcpy(&bits, &v, sizeof bits);
  obsctl_proto_writer_u32(w, bits);
}

void obsctl_proto_writer_f32_array(obsctl_proto_writer_t *w, const float *v, uint8_t count)
{
  uint8_t i;
  for (i = 0; i < count; i++) {
    obsctl_proto_writer_f32(w, v[i]);
  }
}

void obsctl_proto_writer_bytes(obsctl_proto_writer_t *w, const uint8_t *src, size_t len)
{
  uint8_t *p;
  if (src == NULL && len != 0) {
    if (w->status == OBSCTL_PROTO_OK) {
      w->status = OBSCTL_PROTO_ERR_ARG;
    }
    return;
  }
  if (len > OBSCTL_PROTO_MAX_FRAME_BYTES) {
    len = OBSCTL_PROTO_MAX_FRAME_BYTES; /* over the limit anyway; keeps n in a u8 */
  }
  p = writer_room(w, (uint8_t)len);
  if (p != NULL && len != 0) {
    memcpy(p, src, len);
  }
}

/*
  The stuffer: CRC and COBS in one pass over the packed frame (header + payload at
  the writer's wire + 1), into out, as many input bytes per call as asked, so that
  the firmware can spread a frame over several ticks' slack. This is the hot loop
  of the firmware's TX path, so it uses the frame limit to stay simple: a frame of
  at most 254 bytes never needs the 254-byte block split (a full block can only be
  the whole frame, and then its 0xFF code is written by the final store). With the
  frame at wire + 1, every data byte lands at the same offset in out as in the
  packed frame: only code bytes move, each into the slot of a zero already read.
  So out may be the writer's own buffer (in place) or another one.
*/
static void stuffer_init(obsctl_proto_stuffer_t *s, const uint8_t *body, size_t body_len, uint8_t *out)
{
  s->src = body;
  s->src_end = body + body_len;
  s->wire = out;
  s->out = out + RAW_OFFSET;
  s->code_p = out;
  s->code = 1;
  s->crc = OBSCTL_CRC16_INIT;
}

uint8_t obsctl_proto_stuffer_begin(obsctl_proto_stuffer_t *s, const obsctl_proto_writer_t *w,
                                   uint8_t *out, size_t cap)
{
  size_t body_len;
  if (s == NULL || w == NULL || out == NULL) {
    return OBSCTL_PROTO_ERR_ARG;
  }
  if (w->status != OBSCTL_PROTO_OK) {
    return w->status;
  }
  body_len = (size_t)(w->p - (w->wire + RAW_OFFSET));
  /* code byte + body + CRC + delimiter */
  if (cap < body_len + RAW_OFFSET + OBSCTL_PROTO_CRC_BYTES + 1u) {
    return OBSCTL_PROTO_ERR_OVERFLOW;
  }
  stuffer_init(s, w->wire + RAW_OFFSET, body_len, out);
  return OBSCTL_PROTO_OK;
}

/* What the caller does between two stuffed bytes: the firmware names a header that
   defines OBSCTL_PROTO_STUFF_POLL() (Makefile.avr: its polled UART), so that a frame is
   stuffed in one call, without the call's state saved and restored every few bytes, and
   the line is still fed meanwhile. */
#ifdef OBSCTL_PROTO_STUFF_POLL_HEADER
#include OBSCTL_PROTO_STUFF_POLL_HEADER
#define STUFF_POLL() OBSCTL_PROTO_STUFF_POLL()
#else
#define STUFF_POLL() ((void)0)
#endif

uint8_t obsctl_proto_stuffer_run(obsctl_proto_stuffer_t *s, uint8_t max_bytes, size_t *wire_len)
{
  const uint8_t *src = s->src;
  const uint8_t *end = s->src_end;
  uint8_t *out = s->out;
  uint8_t *code_p = s->code_p;
  uint8_t code = s->code;
  uint16_t crc = s->crc;
  uint8_t tail[OBSCTL_PROTO_CRC_BYTES];
  uint8_t i;

  if ((size_t)(end - src) > max_bytes) {
    end = src + max_bytes;
  }
  while (src != end) {
    const uint8_t b = *src++;
    STUFF_POLL();
    crc = obsctl_crc16_update(crc, b);
    if (b != 0) {
      *out = b;
      code++;
    } else {
      *code_p = code;
      code_p = out;
      code = 1;
    }
    out++;
  }
  if (src != s->src_end) {
    s->src = src;
    s->out = out;
    s->code_p = code_p;
    s->code = code;
    s->crc = crc;
    return 0;
  }
  tail[0] = (uint8_t)(crc & 0xFFu);
  tail[1] = (uint8_t)(crc >> 8);
  for (i = 0; i < OBSCTL_PROTO_CRC_BYTES; i++) {
    if (tail[i] != 0) {
      *out = tail[i];
      code++;
    } else {
      *code_p = code;
      code_p = out;
      code = 1;
    }
    out++;
  }
  *code_p = code;
  *out++ = 0x00;
  s->src = src;
  s->out = out;
  if (wire_len != NULL) {
    *wire_len = (size_t)(out - s->wire);
  }
  return 1;
}

/* The whole frame at once, in place. The caller guarantees body_len + 4 <= cap and
   body_len + 2 <= 254. */
static size_t finish_frame(uint8_t *wire, size_t body_len)
{
  obsctl_proto_stuffer_t s;
  size_t n = 0;
  stuffer_init(&s, wire + RAW_OFFSET, body_len, wire);
  (void)obsctl_proto_stuffer_run(&s, (uint8_t)body_len, &n);
  return n;
}

uint8_t obsctl_proto_writer_end(obsctl_proto_writer_t *w, size_t *wire_len)
{
  size_t n;
  if (w->status != OBSCTL_PROTO_OK) {
    return w->status;
  }
  /* begin() left room for CRC and delimiter past end. */
  n = finish_frame(w->wire, (size_t)(w->p - (w->wire + RAW_OFFSET)));
  if (wire_len != NULL) {
    *wire_len = n;
  }
  return OBSCTL_PROTO_OK;
}

/* ---- encoders -------------------------------------------------------- */

uint8_t obsctl_proto_encode(uint8_t type, uint16_t seq,
                            const uint8_t *payload, size_t payload_len,
                            uint8_t *wire, size_t cap, size_t *wire_len)
{
  obsctl_proto_writer_t w;
  if (payload == NULL && payload_len != 0) {
    return OBSCTL_PROTO_ERR_ARG;
  }
  obsctl_proto_writer_begin(&w, wire, cap, type, seq);
  obsctl_proto_writer_bytes(&w, payload, payload_len);
  return obsctl_proto_writer_end(&w, wire_len);
}



/* A NULL payload struct is the caller's bug: recorded, nothing written. */
static uint8_t writer_arg_ok(obsctl_proto_writer_t *w, const void *arg)
{
  if (arg == NULL) {
    if (w->status == OBSCTL_PROTO_OK) {
      w->status = OBSCTL_PROTO_ERR_ARG;
    }
    return 0;
  }
  return 1;
}

void obsctl_proto_writer_ack(obsctl_proto_writer_t *w, const obsctl_proto_ack_t *a)
{
  if (writer_arg_ok(w, a)) {
    obsctl_proto_writer_u8(w, a->cmd_type);
    obsctl_proto_writer_u16(w, a->cmd_seq);
  }
}

void obsctl_proto_writer_nak(obsctl_proto_writer_t *w, const obsctl_proto_nak_t *n)
{
  if (writer_arg_ok(w, n)) {
    obsctl_proto_writer_u8(w, n->cmd_type);
    obsctl_proto_writer_u16(w, n->cmd_seq);
    obsctl_proto_writer_u8(w, n->reason);
  }
}

void obsctl_proto_writer_ping_reply(obsctl_proto_writer_t *w, const obsctl_proto_ping_reply_t *r)
{
  if (writer_arg_ok(w, r)) {
    obsctl_proto_writer_u16(w, r->cmd_seq);
    obsctl_proto_writer_u8(w, r->version);
    obsctl_proto_writer_u8(w, r->n);
    obsctl_proto_writer_u8(w, r->m);
    obsctl_proto_writer_u8(w, r->p);
    obsctl_proto_writer_bytes(w, r->spec_hash, OBSCTL_PROTO_SPEC_HASH_BYTES);
  }
}

/* Packs with a local pointer after one size check: the firmware builds a reply
   within one tick's slack. */
void obsctl_proto_writer_status_reply(obsctl_proto_writer_t *w, const obsctl_proto_status_reply_t *r)
{
  uint8_t *p;
  if (r == NULL) {
    if (w->status == OBSCTL_PROTO_OK) {
      w->status = OBSCTL_PROTO_ERR_ARG;
    }
    return;
  }
  p = writer_room(w, OBSCTL_PROTO_STATUS_REPLY_PAYLOAD_BYTES);
  if (p == NULL) {
    return;
  }
  put_u16(p, r->cmd_seq);
  p[2] = r->flags;
  p[3] = r->scenario;
  put_u16(p + 4, r->decimation);
  put_u32(p + 6, r->step);
  put_u32(p + 10, r->overruns);
  put_u32(p + 14, r->drops);
  put_u32(p + 18, r->crc_errors);
  put_u32(p + 22, r->rx_errors);
  put_u32(p + 26, r->min_cycles);
  put_u32(p + 30, r->max_cycles);
  put_u32(p + 34, r->max_rate_hz);
  put_u32(p + 38, r->max_cycles_rx);
  put_u32(p + 42, r->rx_bytes);
  put_u32(p + 46, r->rx_dropped);
  put_u32(p + 50, r->rx_overruns);
}


static uint8_t sample_args_ok(const obsctl_proto_dims_t *dims, const obsctl_proto_sample_t *s)
{
  return dims != NULL && s != NULL
      && OBSCTL_SAMPLE_FITS(dims->n, dims->m, dims->p)
      && (dims->n == 0 || (s->x != NULL && s->xhat != NULL))
      && (dims->m == 0 || s->u != NULL)
      && (dims->p == 0 || s->y != NULL);
}

static uint8_t *put_f32_array(uint8_t *p, const float *v, uint8_t count)
{
  while (count--) {
    uint32_t bits;
    memcpy(&bits, v++, sizeof bits);
    put_u32(p, bits);
    p += 4;
  }
  return p;
}

static void writer_u32_array(obsctl_proto_writer_t *w, const uint32_t *v, uint8_t count)
{
  uint8_t i;
  for (i = 0; i < count; i++) {
    obsctl_proto_writer_u32(w, v[i]);
  }
}

void obsctl_proto_writer_sample_head(obsctl_proto_writer_t *w, uint32_t step)
{
  obsctl_proto_writer_u32(w, step);
}

/* One copy: this runs every sample period on the AVR. Little-endian senders only (the
   AVR, x86, ARM as Linux runs it), whose words are their wire bytes. */
void obsctl_proto_writer_sample_words(obsctl_proto_writer_t *w, const void *words, uint8_t count)
{
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "obsctl_proto_writer_sample_words copies words as they are in memory: little-endian only"
#endif
  if (words == NULL && count != 0) {
    if (w->status == OBSCTL_PROTO_OK) {
      w->status = OBSCTL_PROTO_ERR_ARG;
    }
    return;
  }
  obsctl_proto_writer_bytes(w, (const uint8_t *)words, 4u * (size_t)count);
}

float obsctl_proto_sample_value(uint32_t word, uint8_t format)
{
  float v;
  if (format == OBSCTL_PROTO_FORMAT_FLOAT32) {
    memcpy(&v, &word, sizeof v);
    return v;
  }
  if (format > OBSCTL_PROTO_MAX_FRAC) {
    const uint32_t nan_bits = 0x7FC00000UL;
    memcpy(&v, &nan_bits, sizeof v);
    return v;
  }
  {
    /* 2^-frac as a float (exact: frac <= 31 is far from the subnormals), and a product
       by a power of two is exact, so the only rounding is the int32's to float. */
    const uint32_t scale_bits = (uint32_t)(127u - format) << 23;
    float scale;
    int32_t raw;
    memcpy(&scale, &scale_bits, sizeof scale);
    memcpy(&raw, &word, sizeof raw);
    return (float)raw * scale;
  }
}

void obsctl_proto_writer_sample_tail(obsctl_proto_writer_t *w, uint32_t cycles, uint16_t overruns, uint16_t drops)
{
  uint8_t *p = writer_room(w, 8);
  if (p != NULL) {
    put_u32(p, cycles);
    put_u16(p + 4, overruns);
    put_u16(p + 6, drops);
  }
}

void obsctl_proto_writer_sample(obsctl_proto_writer_t *w, const obsctl_proto_dims_t *dims,
                                const obsctl_proto_sample_t *s)
{
  if (!sample_args_ok(dims, s)) {
    if (w->status == OBSCTL_PROTO_OK) {
      w->status = OBSCTL_PROTO_ERR_ARG;
    }
    return;
  }
  obsctl_proto_writer_sample_head(w, s->step);
  writer_u32_array(w, s->x, dims->n);
  writer_u32_array(w, s->xhat, dims->n);
  writer_u32_array(w, s->u, dims->m);
  writer_u32_array(w, s->y, dims->p);
  obsctl_proto_writer_sample_tail(w, s->cycles, s->overruns, s->drops);
}


/* Packed like SAMPLE, with a local pointer after one size check: HIL_U is built
   every tick on the AVR, between u and the observer step. */
uint8_t obsctl_proto_encode_hil_y(uint16_t seq, const obsctl_proto_dims_t *dims,
                                  const obsctl_proto_hil_y_t *h,
                                  uint8_t *wire, size_t cap, size_t *wire_len)
{
  size_t payload;
  uint8_t *p;
  size_t n;
  if (wire == NULL || dims == NULL || h == NULL || !OBSCTL_HIL_FITS(dims->n, dims->m, dims->p)
      || (dims->p != 0 && h->y == NULL)) {
    return OBSCTL_PROTO_ERR_ARG;
  }
  payload = OBSCTL_HIL_Y_PAYLOAD_BYTES(dims->p);
  if (cap < OBSCTL_PROTO_WIRE_BYTES(payload)) {
    return OBSCTL_PROTO_ERR_OVERFLOW;
  }
  p = wire + RAW_OFFSET;
  p[0] = OBSCTL_PROTO_MSG_HIL_Y;
  put_u16(p + 1, seq);
  put_u32(p + 3, h->step);
  (void)put_f32_array(p + 7, h->y, dims->p);
  n = finish_frame(wire, OBSCTL_PROTO_HEADER_BYTES + payload);
  if (wire_len != NULL) {
    *wire_len = n;
  }
  return OBSCTL_PROTO_OK;
}

uint8_t obsctl_proto_encode_hil_u(uint16_t seq, const obsctl_proto_dims_t *dims,
                                  const obsctl_proto_hil_u_t *h,
                                  uint8_t *wire, size_t cap, size_t *wire_len)
{
  size_t payload;
  uint8_t *p;
  size_t n;
  if (wire == NULL || dims == NULL || h == NULL || !OBSCTL_HIL_FITS(dims->n, dims->m, dims->p)
      || (dims->m != 0 && h->u == NULL) || (dims->n != 0 && h->xhat == NULL)) {
    return OBSCTL_PROTO_ERR_ARG;
  }
  payload = OBSCTL_HIL_U_PAYLOAD_BYTES(dims->n, dims->m);
  if (cap < OBSCTL_PROTO_WIRE_BYTES(payload)) {
    return OBSCTL_PROTO_ERR_OVERFLOW;
  }
  p = wire + RAW_OFFSET;
  p[0] = OBSCTL_PROTO_MSG_HIL_U;
  put_u16(p + 1, seq);
  put_u32(p + 3, h->step);
  p = put_f32_array(p + 7, h->u, dims->m);
  p = put_f32_array(p, h->xhat, dims->n);
  put_u32(p, h->y_step);
  put_u32(p + 4, h->y_cycles);
  put_u32(p + 8, h->cycles);
  put_u32(p + 12, h->missed);
  n = finish_frame(wire, OBSCTL_PROTO_HEADER_BYTES + payload);
  if (wire_len != NULL) {
    *wire_len = n;
  }
  return OBSCTL_PROTO_OK;
}

/* ---- parsing --------------------------------------------------------- */

static uint16_t get_u16(const uint8_t *p)
{
  return (uint16_t)((uint16_t)p[0] | (uint16_t)((uint16_t)p[1] << 8));
}

static uint32_t get_u32(const uint8_t *p)
{
  return (uint32_t)get_u16(p) | ((uint32_t)get_u16(p + 2) << 16);
}

static float get_f32(const uint8_t *p)
{
  uint32_t bits = get_u32(p);
  float v;
  memcpy(&v, &bits, sizeof v);
  return v;
}

uint8_t obsctl_proto_parse(const uint8_t *frame, size_t len, obsctl_proto_frame_t *out)
{
  size_t body;
  uint16_t crc;
  if (frame == NULL || out == NULL) {
    return OBSCTL_PROTO_ERR_ARG;
  }
  if (len < OBSCTL_PROTO_OVERHEAD_BYTES) {
    return OBSCTL_PROTO_ERR_SHORT;
  }
  body = len - OBSCTL_PROTO_CRC_BYTES;
  crc = obsctl_crc16(frame, body);
  if (crc != get_u16(frame + body)) {
    return OBSCTL_PROTO_ERR_CRC;
  }
  out->type = frame[0];
  out->seq = get_u16(frame + 1);
  out->payload = frame + OBSCTL_PROTO_HEADER_BYTES;
  out->payload_len = body - OBSCTL_PROTO_HEADER_BYTES;
  return OBSCTL_PROTO_OK;
}

uint8_t obsctl_proto_decode_wire(const uint8_t *wire, size_t len,
                                 uint8_t *buf, size_t cap, obsctl_proto_frame_t *out)
{
  size_t n = 0;
  uint8_t rc;
  if (wire == NULL || buf == NULL) {
    return OBSCTL_PROTO_ERR_ARG;
  }
  if (len != 0 && wire[len - 1] == 0x00) {
    len--;
  }
  rc = obsctl_cobs_decode(wire, len, buf, cap, &n);
  if (rc == OBSCTL_COBS_ERR_OVERFLOW) {
    return OBSCTL_PROTO_ERR_OVERFLOW;
  }
  if (rc != OBSCTL_COBS_OK) {
    return OBSCTL_PROTO_ERR_COBS;
  }
  return obsctl_proto_parse(buf, n, out);
}

uint8_t obsctl_proto_check_length(const obsctl_proto_frame_t *f, const obsctl_proto_dims_t *dims)
{
  size_t want;
  if (f == NULL) {
    return OBSCTL_PROTO_ERR_ARG;
  }
  switch (f->type) {
    case OBSCTL_PROTO_MSG_PING:
    case OBSCTL_PROTO_MSG_START:
    case OBSCTL_PROTO_MSG_STOP:
    case OBSCTL_PROTO_MSG_RESET:
    case OBSCTL_PROTO_MSG_STATUS:
      want = 0;
      break;
    case OBSCTL_PROTO_MSG_SET_SCENARIO:   want = OBSCTL_PROTO_SET_SCENARIO_PAYLOAD_BYTES; break;
    case OBSCTL_PROTO_MSG_SET_DECIMATION: want = OBSCTL_PROTO_SET_DECIMATION_PAYLOAD_BYTES; break;
    case OBSCTL_PROTO_MSG_ACK:            want = OBSCTL_PROTO_ACK_PAYLOAD_BYTES; break;
    case OBSCTL_PROTO_MSG_NAK:            want = OBSCTL_PROTO_NAK_PAYLOAD_BYTES; break;
    case OBSCTL_PROTO_MSG_PING_REPLY:     want = OBSCTL_PROTO_PING_REPLY_PAYLOAD_BYTES; break;
    case OBSCTL_PROTO_MSG_STATUS_REPLY:   want = OBSCTL_PROTO_STATUS_REPLY_PAYLOAD_BYTES; break;
    case OBSCTL_PROTO_MSG_SAMPLE:
      if (dims == NULL || !OBSCTL_SAMPLE_FITS(dims->n, dims->m, dims->p)) {
        return OBSCTL_PROTO_ERR_ARG;
      }
      want = OBSCTL_SAMPLE_PAYLOAD_BYTES(dims->n, dims->m, dims->p);
      break;
    case OBSCTL_PROTO_MSG_HIL_Y:
    case OBSCTL_PROTO_MSG_HIL_U:
      if (dims == NULL || !OBSCTL_HIL_FITS(dims->n, dims->m, dims->p)) {
        return OBSCTL_PROTO_ERR_ARG;
      }
      want = f->type == OBSCTL_PROTO_MSG_HIL_Y ? OBSCTL_HIL_Y_PAYLOAD_BYTES(dims->p)
                                               : OBSCTL_HIL_U_PAYLOAD_BYTES(dims->n, dims->m);
      break;
    default:
      return OBSCTL_PROTO_ERR_TYPE;
  }
  return (f->payload_len == want) ? OBSCTL_PROTO_OK : OBSCTL_PROTO_ERR_LENGTH;
}

uint8_t obsctl_proto_nak_reason(uint8_t result)
{
  switch (result) {
    case OBSCTL_PROTO_ERR_SHORT:
    case OBSCTL_PROTO_ERR_LENGTH: return OBSCTL_PROTO_NAK_BAD_LENGTH;
    case OBSCTL_PROTO_ERR_CRC:    return OBSCTL_PROTO_NAK_BAD_CRC;
    case OBSCTL_PROTO_ERR_TYPE:   return OBSCTL_PROTO_NAK_UNKNOWN_TYPE;
    default:                      return 0;
  }
}

/* Common prologue of the typed decoders. */
static uint8_t expect(const obsctl_proto_frame_t *f, uint8_t type, const obsctl_proto_dims_t *dims)
{
  if (f == NULL || (f->payload == NULL && f->payload_len != 0)) {
    return OBSCTL_PROTO_ERR_ARG;
  }
  if (f->type != type) {
    return OBSCTL_PROTO_ERR_TYPE;
  }
  return obsctl_proto_check_length(f, dims);
}

uint8_t obsctl_proto_decode_set_scenario(const obsctl_proto_frame_t *f, uint8_t *scenario)
{
  uint8_t rc = expect(f, OBSCTL_PROTO_MSG_SET_SCENARIO, NULL);
  if (rc != OBSCTL_PROTO_OK) {
    return rc;
  }
  if (scenario == NULL) {
    return OBSCTL_PROTO_ERR_ARG;
  }
  *scenario = f->payload[0];
  return OBSCTL_PROTO_OK;
}

uint8_t obsctl_proto_decode_set_decimation(const obsctl_proto_frame_t *f, uint16_t *decimation)
{
  uint8_t rc = expect(f, OBSCTL_PROTO_MSG_SET_DECIMATION, NULL);
  if (rc != OBSCTL_PROTO_OK) {
    return rc;
  }
  if (decimation == NULL) {
    return OBSCTL_PROTO_ERR_ARG;
  }
  *decimation = get_u16(f->payload);
  return OBSCTL_PROTO_OK;
}

uint8_t obsctl_proto_decode_ack(const obsctl_proto_frame_t *f, obsctl_proto_ack_t *ack)
{
  uint8_t rc = expect(f, OBSCTL_PROTO_MSG_ACK, NULL);
  if (rc != OBSCTL_PROTO_OK) {
    return rc;
  }
  if (ack == NULL) {
    return OBSCTL_PROTO_ERR_ARG;
  }
  ack->cmd_type = f->payload[0];
  ack->cmd_seq = get_u16(f->payload + 1);
  return OBSCTL_PROTO_OK;
}

uint8_t obsctl_proto_decode_nak(const obsctl_proto_frame_t *f, obsctl_proto_nak_t *nak)
{
  uint8_t rc = expect(f, OBSCTL_PROTO_MSG_NAK, NULL);
  if (rc != OBSCTL_PROTO_OK) {
    return rc;
  }
  if (nak == NULL) {
    return OBSCTL_PROTO_ERR_ARG;
  }
  nak->cmd_type = f->payload[0];
  nak->cmd_seq = get_u16(f->payload + 1);
  nak->reason = f->payload[3];
  return OBSCTL_PROTO_OK;
}

uint8_t obsctl_proto_decode_ping_reply(const obsctl_proto_frame_t *f, obsctl_proto_ping_reply_t *r)
{
  uint8_t rc = expect(f, OBSCTL_PROTO_MSG_PING_REPLY, NULL);
  const uint8_t *p;
  if (rc != OBSCTL_PROTO_OK) {
    return rc;
  }
  if (r == NULL) {
    return OBSCTL_PROTO_ERR_ARG;
  }
  p = f->payload;
  r->cmd_seq = get_u16(p);
  r->version = p[2];
  r->n = p[3];
  r->m = p[4];
  r->p = p[5];
  memcpy(r->spec_hash, p + 6, OBSCTL_PROTO_SPEC_HASH_BYTES);
  return OBSCTL_PROTO_OK;
}

uint8_t obsctl_proto_decode_status_reply(const obsctl_proto_frame_t *f, obsctl_proto_status_reply_t *r)
{
  uint8_t rc = expect(f, OBSCTL_PROTO_MSG_STATUS_REPLY, NULL);
  const uint8_t *p;
  if (rc != OBSCTL_PROTO_OK) {
    return rc;
  }
  if (r == NULL) {
    return OBSCTL_PROTO_ERR_ARG;
  }
  p = f->payload;
  r->cmd_seq = get_u16(p);
  r->flags = p[2];
  r->scenario = p[3];
  r->decimation = get_u16(p + 4);
  r->step = get_u32(p + 6);
  r->overruns = get_u32(p + 10);
  r->drops = get_u32(p + 14);
  r->crc_errors = get_u32(p + 18);
  r->rx_errors = get_u32(p + 22);
  r->min_cycles = get_u32(p + 26);
  r->max_cycles = get_u32(p + 30);
  r->max_rate_hz = get_u32(p + 34);
  r->max_cycles_rx = get_u32(p + 38);
  r->rx_bytes = get_u32(p + 42);
  r->rx_dropped = get_u32(p + 46);
  r->rx_overruns = get_u32(p + 50);
  return OBSCTL_PROTO_OK;
}

static const uint8_t *get_f32_array(const uint8_t *p, float *v, uint8_t count)
{
  uint8_t i;
  for (i = 0; i < count; i++, p += 4) {
    v[i] = get_f32(p);
  }
  return p;
}

static const uint8_t *get_u32_array(const uint8_t *p, uint32_t *v, uint8_t count)
{
  uint8_t i;
  for (i = 0; i < count; i++, p += 4) {
    v[i] = get_u32(p);
  }
  return p;
}

uint8_t obsctl_proto_decode_sample(const obsctl_proto_frame_t *f, const obsctl_proto_dims_t *dims,
                                   obsctl_proto_sample_t *s)
{
  uint8_t rc = expect(f, OBSCTL_PROTO_MSG_SAMPLE, dims);
  const uint8_t *p;
  if (rc != OBSCTL_PROTO_OK) {
    return rc;
  }
  if (!sample_args_ok(dims, s)) {
    return OBSCTL_PROTO_ERR_ARG;
  }
  p = f->payload;
  s->step = get_u32(p);
  p = get_u32_array(p + 4, s->x, dims->n);
  p = get_u32_array(p, s->xhat, dims->n);
  p = get_u32_array(p, s->u, dims->m);
  p = get_u32_array(p, s->y, dims->p);
  s->cycles = get_u32(p);
  s->overruns = get_u16(p + 4);
  s->drops = get_u16(p + 6);
  return OBSCTL_PROTO_OK;
}

uint8_t obsctl_proto_decode_hil_y(const obsctl_proto_frame_t *f, const obsctl_proto_dims_t *dims,
                                  obsctl_proto_hil_y_t *h)
{
  uint8_t rc = expect(f, OBSCTL_PROTO_MSG_HIL_Y, dims);
  if (rc != OBSCTL_PROTO_OK) {
    return rc;
  }
  if (h == NULL || (dims->p != 0 && h->y == NULL)) {
    return OBSCTL_PROTO_ERR_ARG;
  }
  h->step = get_u32(f->payload);
  (void)get_f32_array(f->payload + 4, h->y, dims->p);
  return OBSCTL_PROTO_OK;
}

uint8_t obsctl_proto_decode_hil_u(const obsctl_proto_frame_t *f, const obsctl_proto_dims_t *dims,
                                  obsctl_proto_hil_u_t *h)
{
  uint8_t rc = expect(f, OBSCTL_PROTO_MSG_HIL_U, dims);
  const uint8_t *p;
  if (rc != OBSCTL_PROTO_OK) {
    return rc;
  }
  if (h == NULL || (dims->m != 0 && h->u == NULL) || (dims->n != 0 && h->xhat == NULL)) {
    return OBSCTL_PROTO_ERR_ARG;
  }
  p = f->payload;
  h->step = get_u32(p);
  p = get_f32_array(p + 4, h->u, dims->m);
  p = get_f32_array(p, h->xhat, dims->n);
  h->y_step = get_u32(p);
  h->y_cycles = get_u32(p + 4);
  h->cycles = get_u32(p + 8);
  h->missed = get_u32(p + 12);
  return OBSCTL_PROTO_OK;
}
