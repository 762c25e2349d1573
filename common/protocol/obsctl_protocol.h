/*
  obsctl_protocol.h - obsctl wire protocol, the one definition shared by the
  firmware (avr-gcc) and the host tool

  Frame, before stuffing (all integers little-endian):

    offset   size  field
    0        1     type     OBSCTL_PROTO_MSG_*
    1        2     seq      u16, per sender, +1 for every frame it sends
    3        L     payload  layout fixed by type (below)
    3+L      2     crc      CRC-16/MCRF4XX over bytes [0, 3+L) (obsctl_crc16.h)

  On the wire: COBS(frame) followed by one 0x00 delimiter.

  seq is 16 bits, not 8, so a receiver can count lost frames across a stall of
  up to 65535 frames (65 s of samples at 1 kHz) rather than 256. The firmware
  sends two sequences, each +1 per frame: its stream (SAMPLE, HIL_U) and its
  replies (PING_REPLY, STATUS_REPLY, ACK, NAK; obsctl_proto_seq_stream()), so that a
  reply can overtake samples waiting to be sent and still leave no false gap; a gap
  in either is frames of it lost. Replies carry the seq of the command they answer
  in their payload.

  Type bit 7 gives the direction: clear host -> firmware, set firmware -> host.
  A reply to a command that has one has type (command | 0x80).

  Host -> firmware (reply in brackets):
    PING            0x01  no payload                 [PING_REPLY]
    START           0x02  no payload                 [ACK]  start the loop
    STOP            0x03  no payload                 [ACK]  stop the loop
    RESET           0x04  no payload                 [ACK]  loop back to its initial state
    SET_SCENARIO    0x05  scenario u8                [ACK, or NAK BAD_ARGUMENT]
    SET_DECIMATION  0x06  decimation u16 (>= 1)      [ACK, or NAK BAD_ARGUMENT]
                          one SAMPLE every `decimation` steps
    STATUS          0x07  no payload                 [STATUS_REPLY]
    HIL_Y           0x10  see OBSCTL_HIL_Y_PAYLOAD_BYTES [none: the next HIL_U]
                          hardware in the loop only (firmware/hil): y of a step
  Any command may instead get a NAK (unknown type, bad length, bad CRC). A frame the
  firmware knows it lost bytes of (its UART overran, its receive ring was full) gets
  none: it is counted in STATUS rx_errors.

  Firmware -> host:
    SAMPLE          0x80  see OBSCTL_SAMPLE_PAYLOAD_BYTES
    PING_REPLY      0x81  see obsctl_proto_ping_reply_t
    STATUS_REPLY    0x87  see obsctl_proto_status_reply_t
    HIL_U           0x90  see OBSCTL_HIL_U_PAYLOAD_BYTES (firmware/hil only)
    ACK             0xA0  cmd_type u8, cmd_seq u16
    NAK             0xA1  cmd_type u8, cmd_seq u16, reason u8 (OBSCTL_PROTO_NAK_*)

  A NAK for a bad CRC echoes type and seq as received: a hint, not a fact.

  SAMPLE payload, for a loop with n states, m inputs, p outputs:

    offset               size  field
    0                    4     step      u32, loop step index
    4                    4n    x[n]      w32 emulated plant state
    4+4n                 4n    xhat[n]   w32 observer estimate
    4+8n                 4m    u[m]      w32 control
    4+8n+4m              4p    y[p]      w32 measured output
    4+4(2n+m+p)          4     cycles    u32, CPU cycles of this step
    8+4(2n+m+p)          2     overruns  u16, low half of the u32 STATUS counter
    10+4(2n+m+p)         2     drops     u16, low half of the u32 STATUS counter

  w32 is a signal as the loop step keeps it, sent as it is: in a firmware built
  with the fixed-point step an i32 whose value is raw * 2^-frac, frac being the
  signal's format (the build's OBSCTL_FX_X_FRAC for x and xhat, _U_FRAC, _Y_FRAC);
  in a float build the f32 itself. The firmware converts nothing; the host takes
  the formats from the build the PING's spec hash names and converts each word
  with obsctl_proto_sample_value(), which rounds raw * 2^-frac to float once, as
  the loop's own obsctl_loop_value() does.

  The per-sample counters are 16-bit to save 4 bytes a frame (the stream runs
  near the line rate); the host extends them by the modular difference between
  consecutive samples, and STATUS gives the full 32-bit totals.

  HIL_Y payload (host -> HIL firmware), p outputs:

    offset   size  field
    0        4     step      u32, the step whose tick is to use this y
    4        4p    y[p]      f32 measured output

  HIL_U payload (HIL firmware -> host), n states, m inputs:

    offset   size  field
    0        4     step      u32, the step whose tick computed u
    4        4m    u[m]      f32 u_step = -K xhat_step
    4+4m     4n    xhat[n]   f32 the estimate u was computed from
    4+4(m+n) 4     y_step    u32, step of the y the observer uses at this tick: `step`,
                             or an older one held when y_step missed its tick
    8+4(m+n) 4     y_cycles  u32, CPU cycles from the tick of step-1 (when u_step-1
                             went out) to y_step decoded: the round trip through the
                             host; 0 when y_step missed its tick
    12+4(m+n) 4    cycles    u32, CPU cycles of step-1's work, tick to observer done
    16+4(m+n) 4    missed    u32, ticks so far whose y had not arrived (total)

  Hardware-in-the-loop timing is in firmware/hil/hil_main.c and docs/hil.md.

  f32 is IEEE-754 binary32, its bit pattern sent as a little-endian u32; w32 and
  i32 are sent as little-endian u32 too.

  n, m, p come from the generated header in the real build; this module takes
  them as arguments (obsctl_proto_dims_t) so it does not depend on it.
*/
#ifndef OBSCTL_PROTOCOL_H
#define OBSCTL_PROTOCOL_H

#include <stddef.h>
#include <stdint.h>

#include "obsctl_cobs.h"
#include "obsctl_crc16.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Bump on any change to the layout in this file. */
#define OBSCTL_PROTO_VERSION 5u /* 2: STATUS_REPLY gained max_rate_hz; 3: max_cycles_rx;
                                   4: rx_bytes, rx_dropped, rx_overruns;
                                   5: SAMPLE signals are the step's raw words (w32),
                                   replies in a seq sequence of their own */

/* Message types. */
#define OBSCTL_PROTO_MSG_PING            0x01u
#define OBSCTL_PROTO_MSG_START           0x02u
#define OBSCTL_PROTO_MSG_STOP            0x03u
#define OBSCTL_PROTO_MSG_RESET           0x04u
#define OBSCTL_PROTO_MSG_SET_SCENARIO    0x05u
#define OBSCTL_PROTO_MSG_SET_DECIMATION  0x06u
#define OBSCTL_PROTO_MSG_STATUS          0x07u
#define OBSCTL_PROTO_MSG_HIL_Y           0x10u
#define OBSCTL_PROTO_MSG_SAMPLE          0x80u
#define OBSCTL_PROTO_MSG_PING_REPLY      0x81u
#define OBSCTL_PROTO_MSG_STATUS_REPLY    0x87u
#define OBSCTL_PROTO_MSG_HIL_U           0x90u
#define OBSCTL_PROTO_MSG_ACK             0xA0u
#define OBSCTL_PROTO_MSG_NAK             0xA1u

#define OBSCTL_PROTO_DIR_TO_HOST_BIT     0x80u

/* Which of the firmware's two seq sequences a frame of this type counts in: 1 for its
   replies, 0 for its stream (and for anything else). */
static inline uint8_t obsctl_proto_seq_stream(uint8_t type)
{
  return (uint8_t)(type == OBSCTL_PROTO_MSG_PING_REPLY || type == OBSCTL_PROTO_MSG_STATUS_REPLY ||
                   type == OBSCTL_PROTO_MSG_ACK || type == OBSCTL_PROTO_MSG_NAK);
}

/* NAK reasons (wire values). */
#define OBSCTL_PROTO_NAK_UNKNOWN_TYPE    1u
#define OBSCTL_PROTO_NAK_BAD_LENGTH      2u
#define OBSCTL_PROTO_NAK_BAD_CRC         3u
#define OBSCTL_PROTO_NAK_BAD_ARGUMENT    4u

/* STATUS_REPLY flags. */
#define OBSCTL_PROTO_STATUS_RUNNING      0x01u

#define OBSCTL_PROTO_SPEC_HASH_BYTES     32u /* SHA-256 of the spec */

/* Frame geometry. */
#define OBSCTL_PROTO_HEADER_BYTES        3u
#define OBSCTL_PROTO_CRC_BYTES           2u
#define OBSCTL_PROTO_OVERHEAD_BYTES      (OBSCTL_PROTO_HEADER_BYTES + OBSCTL_PROTO_CRC_BYTES)
#define OBSCTL_PROTO_FRAME_BYTES(payload) ((size_t)(payload) + OBSCTL_PROTO_OVERHEAD_BYTES)
/* Bytes on the wire: stuffed frame plus the delimiter (exact, see below). */
#define OBSCTL_PROTO_WIRE_BYTES(payload) \
  (OBSCTL_COBS_MAX_ENCODED_BYTES(OBSCTL_PROTO_FRAME_BYTES(payload)) + 1u)

/* A frame of at most 254 bytes is stuffed with exactly one byte of overhead,
   so the wire size is known exactly: frame + 2. */
#define OBSCTL_PROTO_MAX_FRAME_BYTES     254u
#define OBSCTL_PROTO_MAX_PAYLOAD_BYTES   (OBSCTL_PROTO_MAX_FRAME_BYTES - OBSCTL_PROTO_OVERHEAD_BYTES)
#define OBSCTL_PROTO_MAX_WIRE_BYTES      (OBSCTL_PROTO_MAX_FRAME_BYTES + 2u)

/* Payload sizes. Commands not listed have none. */
#define OBSCTL_PROTO_SET_SCENARIO_PAYLOAD_BYTES   1u
#define OBSCTL_PROTO_SET_DECIMATION_PAYLOAD_BYTES 2u
#define OBSCTL_PROTO_ACK_PAYLOAD_BYTES            3u
#define OBSCTL_PROTO_NAK_PAYLOAD_BYTES            4u
#define OBSCTL_PROTO_PING_REPLY_PAYLOAD_BYTES     (6u + OBSCTL_PROTO_SPEC_HASH_BYTES)
#define OBSCTL_PROTO_STATUS_REPLY_PAYLOAD_BYTES   54u

/* Host -> firmware frames are tiny, so the firmware's RX buffer can be too. */
#define OBSCTL_PROTO_MAX_CMD_PAYLOAD_BYTES   OBSCTL_PROTO_SET_DECIMATION_PAYLOAD_BYTES
#define OBSCTL_PROTO_MAX_CMD_FRAME_BYTES     OBSCTL_PROTO_FRAME_BYTES(OBSCTL_PROTO_MAX_CMD_PAYLOAD_BYTES)
#define OBSCTL_PROTO_MAX_CMD_WIRE_BYTES      OBSCTL_PROTO_WIRE_BYTES(OBSCTL_PROTO_MAX_CMD_PAYLOAD_BYTES)

/* SAMPLE sizes; constant expressions, for static buffers and static asserts. */
#define OBSCTL_SAMPLE_PAYLOAD_BYTES(n, m, p) \
  (12u + 4u * (2u * (size_t)(n) + (size_t)(m) + (size_t)(p)))
#define OBSCTL_SAMPLE_FRAME_BYTES(n, m, p) OBSCTL_PROTO_FRAME_BYTES(OBSCTL_SAMPLE_PAYLOAD_BYTES(n, m, p))
#define OBSCTL_SAMPLE_WIRE_BYTES(n, m, p)  OBSCTL_PROTO_WIRE_BYTES(OBSCTL_SAMPLE_PAYLOAD_BYTES(n, m, p))
#define OBSCTL_SAMPLE_FITS(n, m, p) \
  (OBSCTL_SAMPLE_PAYLOAD_BYTES(n, m, p) <= OBSCTL_PROTO_MAX_PAYLOAD_BYTES)

/* HIL sizes, likewise. */
#define OBSCTL_HIL_Y_PAYLOAD_BYTES(p) (4u + 4u * (size_t)(p))
#define OBSCTL_HIL_Y_FRAME_BYTES(p) OBSCTL_PROTO_FRAME_BYTES(OBSCTL_HIL_Y_PAYLOAD_BYTES(p))
#define OBSCTL_HIL_Y_WIRE_BYTES(p) OBSCTL_PROTO_WIRE_BYTES(OBSCTL_HIL_Y_PAYLOAD_BYTES(p))
#define OBSCTL_HIL_U_PAYLOAD_BYTES(n, m) (20u + 4u * ((size_t)(n) + (size_t)(m)))
#define OBSCTL_HIL_U_WIRE_BYTES(n, m) OBSCTL_PROTO_WIRE_BYTES(OBSCTL_HIL_U_PAYLOAD_BYTES(n, m))
#define OBSCTL_HIL_FITS(n, m, p) \
  (OBSCTL_HIL_U_PAYLOAD_BYTES(n, m) <= OBSCTL_PROTO_MAX_PAYLOAD_BYTES && \
   OBSCTL_HIL_Y_PAYLOAD_BYTES(p) <= OBSCTL_PROTO_MAX_PAYLOAD_BYTES)

/* Result codes of this module. */
#define OBSCTL_PROTO_OK             0u
#define OBSCTL_PROTO_ERR_OVERFLOW   1u /* output buffer too small */
#define OBSCTL_PROTO_ERR_SHORT      2u /* frame shorter than header + CRC */
#define OBSCTL_PROTO_ERR_CRC        3u
#define OBSCTL_PROTO_ERR_TYPE       4u /* unknown type, or not the type asked for */
#define OBSCTL_PROTO_ERR_LENGTH     5u /* payload length wrong for the type */
#define OBSCTL_PROTO_ERR_ARG        6u /* NULL pointer, dims that do not fit a frame */
#define OBSCTL_PROTO_ERR_COBS       7u /* wire bytes are not valid COBS */

typedef struct {
  uint8_t n; /* states */
  uint8_t m; /* inputs */
  uint8_t p; /* outputs */
} obsctl_proto_dims_t;

/* A parsed, CRC-checked frame; payload points into the caller's buffer. */
typedef struct {
  uint8_t type;
  uint16_t seq;
  const uint8_t *payload;
  size_t payload_len;
} obsctl_proto_frame_t;

/* A SAMPLE's signals are raw words (w32 above); these turn one into its value. */
typedef struct {
  uint32_t step;
  uint32_t *x;      /* [n] */
  uint32_t *xhat;   /* [n] */
  uint32_t *u;      /* [m] */
  uint32_t *y;      /* [p] */
  uint32_t cycles;
  uint16_t overruns;
  uint16_t drops;
} obsctl_proto_sample_t;

/* A signal's format: its fractional bits (0..31) for a fixed-point word, or this for
   a word that is a float32's bits. */
#define OBSCTL_PROTO_FORMAT_FLOAT32 0xFFu
#define OBSCTL_PROTO_MAX_FRAC 31u
/* The value of a SAMPLE word of that format: the float32 itself, or (int32) word
   2^-frac rounded once to float (nearest, ties to even), bit for bit what the
   fixed-point loop's obsctl_loop_value() gives for the same raw value. A format
   above OBSCTL_PROTO_MAX_FRAC other than FLOAT32 gives NaN. */
float obsctl_proto_sample_value(uint32_t word, uint8_t format);

typedef struct {
  uint32_t step;
  float *y;      /* [p] */
} obsctl_proto_hil_y_t;

typedef struct {
  uint32_t step;
  float *u;      /* [m] */
  float *xhat;   /* [n] */
  uint32_t y_step;
  uint32_t y_cycles;
  uint32_t cycles;
  uint32_t missed;
} obsctl_proto_hil_u_t;

/* PING_REPLY payload, in wire order:
     cmd_seq u16, version u8, n u8, m u8, p u8, spec_hash[32]
   n, m, p let the host check the SAMPLE layout before parsing one. */
typedef struct {
  uint16_t cmd_seq;
  uint8_t version;
  uint8_t n;
  uint8_t m;
  uint8_t p;
  uint8_t spec_hash[OBSCTL_PROTO_SPEC_HASH_BYTES];
} obsctl_proto_ping_reply_t;

/* STATUS_REPLY payload, in wire order:
     cmd_seq u16, flags u8, scenario u8, decimation u16, step u32,
     overruns u32, drops u32, crc_errors u32, rx_errors u32,
     min_cycles u32, max_cycles u32, max_rate_hz u32, max_cycles_rx u32,
     rx_bytes u32, rx_dropped u32, rx_overruns u32
   rx_errors counts frames the COBS decoder dropped (overlong, truncated);
   crc_errors those that decoded but failed the CRC. Cycles are from a step's tick to
   its end, interrupts included: max_cycles over the steps during which no byte was
   received (what streaming costs), max_cycles_rx over those during which one was (a
   command's RX interrupts on top; 0 while there was none). max_rate_hz is the highest
   loop rate the firmware could sustain with its worst whole tick at 80 % of the tick:
   0.8 F_CPU / (max_cycles + what the firmware's tick spends after the step's figure,
   a measured constant of its build), rounded down; 0 before the first step.
   overruns and drops are totals since power-up (RESET keeps them): drops counts SAMPLEs
   asked for (one every `decimation` steps) and not sent, one per sample lost, so a run's
   drops are the difference of two replies.
   What the receiver shed, since power-up (RESET keeps them): every byte read from the
   UART is either in rx_bytes (handed to the frame decoder) or in rx_dropped (discarded
   when the receive buffer was full: its oldest, for the byte arriving; exact; nothing
   else is thrown away, so a burst that overflows it loses only as many bytes as did not
   fit, and the frames they were in);
   rx_overruns counts the UART's data overruns, each one or more bytes the UART itself
   lost before the firmware read them (the firmware takes at most a bounded number of
   bytes during a loop step, so under a flood the rest of the step's bytes overrun). Every byte a frame lost shows as well in
   crc_errors or rx_errors, or as a missing reply. */
typedef struct {
  uint16_t cmd_seq;
  uint8_t flags;
  uint8_t scenario;
  uint16_t decimation;
  uint32_t step;
  uint32_t overruns;
  uint32_t drops;
  uint32_t crc_errors;
  uint32_t rx_errors;
  uint32_t min_cycles;
  uint32_t max_cycles;
  uint32_t max_rate_hz;
  uint32_t max_cycles_rx;
  uint32_t rx_bytes;
  uint32_t rx_dropped;
  uint32_t rx_overruns;
} obsctl_proto_status_reply_t;

typedef struct {
  uint8_t cmd_type;
  uint16_t cmd_seq;
} obsctl_proto_ack_t;

typedef struct {
  uint8_t cmd_type;
  uint16_t cmd_seq;
  uint8_t reason; /* OBSCTL_PROTO_NAK_* */
} obsctl_proto_nak_t;

/*
  Frame writer, for any message including ones packed field by field straight
  from the firmware's state. The unstuffed frame is built at wire + 1, then
  CRC'd and COBS-stuffed in place by end(): one buffer, and plain byte stores
  per field (on the AVR this is several times faster than stuffing byte by
  byte as fields arrive). Errors are sticky and reported by end().
*/
typedef struct {
  uint8_t *wire;
  uint8_t *p;     /* next unstuffed byte */
  uint8_t *end;   /* header + payload must stay below, leaving room for the CRC */
  uint8_t status;
} obsctl_proto_writer_t;

void obsctl_proto_writer_begin(obsctl_proto_writer_t *w, uint8_t *wire, size_t cap,
                               uint8_t type, uint16_t seq);
void obsctl_proto_writer_u8(obsctl_proto_writer_t *w, uint8_t v);
void obsctl_proto_writer_u16(obsctl_proto_writer_t *w, uint16_t v);
void obsctl_proto_writer_u32(obsctl_proto_writer_t *w, uint32_t v);
void obsctl_proto_writer_f32(obsctl_proto_writer_t *w, float v);
void obsctl_proto_writer_f32_array(obsctl_proto_writer_t *w, const float *v, uint8_t count);
void obsctl_proto_writer_bytes(obsctl_proto_writer_t *w, const uint8_t *src, size_t len);
/* A SAMPLE's payload (after begin with OBSCTL_PROTO_MSG_SAMPLE); _ERR_ARG is
   recorded for dims or pointers that do not fit. */
void obsctl_proto_writer_sample(obsctl_proto_writer_t *w, const obsctl_proto_dims_t *dims,
                                const obsctl_proto_sample_t *s);
/* The same payload in parts, for a sender that packs it over several calls (the
   firmware, between loop steps): head, then the 2n + m + p signals in wire order
   (x, xhat, u, y), then tail. obsctl_proto_writer_sample() is these. The signals go
   either word by word (_u32) or, from a little-endian sender that keeps them as
   consecutive 32-bit words (the loop's record), as their bytes
   (obsctl_proto_writer_sample_words). */
void obsctl_proto_writer_sample_head(obsctl_proto_writer_t *w, uint32_t step);
void obsctl_proto_writer_sample_words(obsctl_proto_writer_t *w, const void *words, uint8_t count);
void obsctl_proto_writer_sample_tail(obsctl_proto_writer_t *w, uint32_t cycles, uint16_t overruns, uint16_t drops);
/* The replies' payloads (after begin with their type): one layout each, the firmware's
   and the tests' alike. */
void obsctl_proto_writer_ack(obsctl_proto_writer_t *w, const obsctl_proto_ack_t *a);
void obsctl_proto_writer_nak(obsctl_proto_writer_t *w, const obsctl_proto_nak_t *n);
void obsctl_proto_writer_ping_reply(obsctl_proto_writer_t *w, const obsctl_proto_ping_reply_t *r);
void obsctl_proto_writer_status_reply(obsctl_proto_writer_t *w, const obsctl_proto_status_reply_t *r);
/* Appends the CRC, stuffs, appends the delimiter; *wire_len is the number of
   bytes to transmit from wire[0]. OBSCTL_PROTO_ERR_OVERFLOW if cap was too
   small, _ERR_ARG if the payload exceeded OBSCTL_PROTO_MAX_PAYLOAD_BYTES. */
uint8_t obsctl_proto_writer_end(obsctl_proto_writer_t *w, size_t *wire_len);

/*
  end() in slices: CRC and COBS of the frame a writer packed, written to out (which
  may be the writer's own buffer), at most max_bytes of the packed frame per run()
  call, so a sender with little time per call (the firmware between two loop steps)
  can spread a frame over several calls. The writer's buffer must stay untouched
  until run() returns 1; then *wire_len is the number of bytes to send from out[0],
  identical to what end() would have produced. begin() returns the writer's sticky
  error, or OBSCTL_PROTO_ERR_OVERFLOW when cap cannot hold the stuffed frame.
*/
typedef struct {
  const uint8_t *src;     /* next packed byte */
  const uint8_t *src_end;
  uint8_t *wire;          /* out[0] */
  uint8_t *out;           /* where src's byte goes */
  uint8_t *code_p;        /* code byte of the open COBS block */
  uint16_t crc;
  uint8_t code;
} obsctl_proto_stuffer_t;

uint8_t obsctl_proto_stuffer_begin(obsctl_proto_stuffer_t *s, const obsctl_proto_writer_t *w,
                                   uint8_t *out, size_t cap);
/* 1 when the frame is complete (CRC and delimiter written), else 0. */
uint8_t obsctl_proto_stuffer_run(obsctl_proto_stuffer_t *s, uint8_t max_bytes, size_t *wire_len);

/* Any message from a raw payload (NULL allowed when payload_len is 0). */
uint8_t obsctl_proto_encode(uint8_t type, uint16_t seq,
                            const uint8_t *payload, size_t payload_len,
                            uint8_t *wire, size_t cap, size_t *wire_len);

/* The messages the firmware and the host send whole (the firmware packs its replies and
   SAMPLEs with the writer above; the tests' encoders of those are in tests/common). */
uint8_t obsctl_proto_encode_hil_y(uint16_t seq, const obsctl_proto_dims_t *dims,
                                  const obsctl_proto_hil_y_t *h,
                                  uint8_t *wire, size_t cap, size_t *wire_len);
uint8_t obsctl_proto_encode_hil_u(uint16_t seq, const obsctl_proto_dims_t *dims,
                                  const obsctl_proto_hil_u_t *h,
                                  uint8_t *wire, size_t cap, size_t *wire_len);

/* Checks length and CRC of a decoded (unstuffed) frame, e.g. the buffer of an
   obsctl_cobs_decoder_t after OBSCTL_COBS_DEC_FRAME. The type is not checked,
   so a NAK can still name an unknown one. */
uint8_t obsctl_proto_parse(const uint8_t *frame, size_t len, obsctl_proto_frame_t *out);

/* COBS-decodes wire bytes of one frame (a trailing 0x00 is allowed) into
   buf, then parses it. */
uint8_t obsctl_proto_decode_wire(const uint8_t *wire, size_t len,
                                 uint8_t *buf, size_t cap, obsctl_proto_frame_t *out);

/* Payload length that type requires; dims only matter for SAMPLE, HIL_Y, HIL_U and may be
   NULL otherwise. Returns OBSCTL_PROTO_OK, _ERR_TYPE or _ERR_LENGTH (or _ERR_ARG
   for a SAMPLE, HIL_Y or HIL_U without dims). */
uint8_t obsctl_proto_check_length(const obsctl_proto_frame_t *f, const obsctl_proto_dims_t *dims);

/* The NAK reason for a parse/check failure; 0 for results that are not the
   peer's fault (OK, OVERFLOW, ARG). */
uint8_t obsctl_proto_nak_reason(uint8_t result);

/* Typed decoders: check type and exact payload length, then unpack. */
uint8_t obsctl_proto_decode_set_scenario(const obsctl_proto_frame_t *f, uint8_t *scenario);
uint8_t obsctl_proto_decode_set_decimation(const obsctl_proto_frame_t *f, uint16_t *decimation);
uint8_t obsctl_proto_decode_ack(const obsctl_proto_frame_t *f, obsctl_proto_ack_t *ack);
uint8_t obsctl_proto_decode_nak(const obsctl_proto_frame_t *f, obsctl_proto_nak_t *nak);
uint8_t obsctl_proto_decode_ping_reply(const obsctl_proto_frame_t *f, obsctl_proto_ping_reply_t *r);
uint8_t obsctl_proto_decode_status_reply(const obsctl_proto_frame_t *f, obsctl_proto_status_reply_t *r);
/* s->x, xhat, u, y must point to arrays of n, n, m, p words. */
uint8_t obsctl_proto_decode_sample(const obsctl_proto_frame_t *f, const obsctl_proto_dims_t *dims,
                                   obsctl_proto_sample_t *s);
/* h->y must point to p floats; h->u, h->xhat to m and n. */
uint8_t obsctl_proto_decode_hil_y(const obsctl_proto_frame_t *f, const obsctl_proto_dims_t *dims,
                                  obsctl_proto_hil_y_t *h);
uint8_t obsctl_proto_decode_hil_u(const obsctl_proto_frame_t *f, const obsctl_proto_dims_t *dims,
                                  obsctl_proto_hil_u_t *h);

#ifdef __cplusplus
}
#endif

#endif
