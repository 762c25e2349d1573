/*
  obsctl_cobs.h - Consistent Overhead Byte Stuffing (Cheshire & Baker, 1999)

  COBS rewrites a frame so it holds no 0x00, which then delimits frames on the
  wire: a receiver that joins mid-stream, or loses bytes, is back in step at the
  next 0x00. Cost: one byte per 254 (at most), plus the delimiter.

  Everything writes into caller-provided buffers with explicit capacities: no
  heap, no hidden statics, so it runs on the ATmega328P as well as the host.
  The functions here never write the 0x00 delimiter; the framing layer does.

  Encoding is minimal: a final block of 254 data bytes is not followed by a
  redundant 0x01 code. The decoder accepts that redundant code too.
*/
#ifndef OBSCTL_COBS_H
#define OBSCTL_COBS_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Largest encoded size of n bytes (without delimiter): one code byte per
   started block of 254, one for empty input. Reached when no byte is zero. */
#define OBSCTL_COBS_MAX_ENCODED_BYTES(n) \
  ((size_t)(n) + ((size_t)(n) + 253u) / 254u + ((n) == 0 ? 1u : 0u))

/* Result codes. */
#define OBSCTL_COBS_OK             0u
#define OBSCTL_COBS_ERR_OVERFLOW   1u /* destination capacity exhausted */
#define OBSCTL_COBS_ERR_ZERO_BYTE  2u /* 0x00 inside encoded data */
#define OBSCTL_COBS_ERR_TRUNCATED  3u /* a code byte points past the end, or input is empty */
#define OBSCTL_COBS_ERR_ARG        4u /* NULL pointer */

/* Encodes src[0..len) into dst. *out_len gets the encoded length (valid only
   on OBSCTL_COBS_OK). Either the buffers do not overlap, or the input sits at
   the end of the output area: src == dst + OBSCTL_COBS_MAX_ENCODED_BYTES(len)
   - len (dst + 1 for len <= 254). Output never overtakes input then, so a
   frame built at dst + 1 is stuffed in place without a second buffer. */
uint8_t obsctl_cobs_encode(const uint8_t *src, size_t len,
                           uint8_t *dst, size_t cap, size_t *out_len);

/* Decodes one encoded frame src[0..len), delimiter excluded. dst == src
   (decoding in place) is allowed: output never overtakes input. */
uint8_t obsctl_cobs_decode(const uint8_t *src, size_t len,
                           uint8_t *dst, size_t cap, size_t *out_len);

/*
  Incremental decoder, fed one received byte at a time.

  Intended use on the AVR: the RX ISR only pushes raw bytes into a ring buffer;
  the main loop pops them into obsctl_cobs_decoder_feed(). Feeding straight from
  the ISR also works, but the decoded frame then lives in buf only until the
  next byte arrives.

  Every non-empty run of bytes ending in 0x00 produces exactly one event from
  the feed() call that consumed the 0x00: FRAME (decoded bytes in buf[0..len)),
  OVERLONG (decoded size exceeded the buffer; the rest was skipped) or
  MALFORMED (a 0x00 arrived inside a block: a truncated frame). Empty frames
  (0x00 0x00) are ignored, so a sender may emit extra delimiters to flush a
  receiver. COBS cannot tell other garbage from data; the CRC above does.
*/
#define OBSCTL_COBS_DEC_NONE      0u /* byte consumed, frame not complete */
#define OBSCTL_COBS_DEC_FRAME     1u /* buf[0..len) holds a decoded frame */
#define OBSCTL_COBS_DEC_OVERLONG  2u /* frame dropped: larger than buf */
#define OBSCTL_COBS_DEC_MALFORMED 3u /* frame dropped: truncated block */

typedef struct {
  uint8_t *buf;
  size_t cap;
  size_t len;           /* decoded bytes of the current frame */
  uint8_t remaining;    /* data bytes left in the current block */
  uint8_t zero_pending; /* previous block ends in an implied zero, unless it is the last */
  uint8_t state;        /* private: see obsctl_cobs.c */
  uint32_t frames;      /* counters only ever increase and wrap */
  uint32_t overlong;
  uint32_t malformed;
} obsctl_cobs_decoder_t;

/* Starts in sync: assumes the line was idle (true at firmware boot). */
void obsctl_cobs_decoder_init(obsctl_cobs_decoder_t *dec, uint8_t *buf, size_t cap);

/* Drop the frame in progress and skip bytes up to the next 0x00, e.g. when
   opening a port onto a stream already running. Counters are kept; the
   skipped partial frame is not counted. */
void obsctl_cobs_decoder_resync(obsctl_cobs_decoder_t *dec);

/* Whether the decoder only waits for the next 0x00 (the frame in progress is already
   too long, or it is resynchronising): the bytes up to it change nothing but counts of
   bytes, so a caller may skip them unfed. */
uint8_t obsctl_cobs_decoder_skipping(const obsctl_cobs_decoder_t *dec);

/* Returns one of OBSCTL_COBS_DEC_*. After FRAME, buf[0..len) stays valid until
   the next feed. */
uint8_t obsctl_cobs_decoder_feed(obsctl_cobs_decoder_t *dec, uint8_t byte);

/* Feeds src[0..len) until an event other than NONE; *consumed says how far it
   got (all of len if it returns NONE). For draining a ring buffer or a read()
   chunk: call again with the rest after handling the event. */
uint8_t obsctl_cobs_decoder_feed_buf(obsctl_cobs_decoder_t *dec, const uint8_t *src,
                                     size_t len, size_t *consumed);

#ifdef __cplusplus
}
#endif

#endif
