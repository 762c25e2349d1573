/*
  obsctl_cobs.c - COBS encode/decode (see obsctl_cobs.h)
*/
#include "obsctl_cobs.h"

/* Decoder states. IDLE differs from CODE only in that a 0x00 seen in IDLE
   ends an empty frame, which is not an event. */
#define DEC_IDLE          0u
#define DEC_CODE          1u /* next byte is a code byte */
#define DEC_DATA          2u /* inside a block, `remaining` bytes to go */
#define DEC_SKIP_OVERLONG 3u /* frame too big; report it at the delimiter */
#define DEC_SKIP_RESYNC   4u /* unknown position in the stream; stay silent */

uint8_t obsctl_cobs_encode(const uint8_t *src, size_t len,
                           uint8_t *dst, size_t cap, size_t *out_len)
{
  /* Locals only: this loop runs for every byte the firmware sends. */
  size_t pos = 1;
  size_t code_pos = 0;
  uint8_t code = 1;
  if (dst == NULL || (src == NULL && len != 0)) {
    return OBSCTL_COBS_ERR_ARG;
  }
  if (cap == 0) {
    return OBSCTL_COBS_ERR_OVERFLOW;
  }
  while (len--) {
    uint8_t b = *src++;
    /* A full block is closed only when more input follows, which keeps the
       encoding minimal (no code byte after a final 254-byte block). */
    if (code == 0xFFu) {
      dst[code_pos] = code;
      if (pos >= cap) {
        return OBSCTL_COBS_ERR_OVERFLOW;
      }
      code_pos = pos++;
      code = 1;
    }
    if (b == 0) {
      dst[code_pos] = code;
      if (pos >= cap) {
        return OBSCTL_COBS_ERR_OVERFLOW;
      }
      code_pos = pos++;
      code = 1;
    } else {
      if (pos >= cap) {
        return OBSCTL_COBS_ERR_OVERFLOW;
      }
      dst[pos++] = b;
      code++;
    }
  }
  dst[code_pos] = code;
  if (out_len != NULL) {
    *out_len = pos;
  }
  return OBSCTL_COBS_OK;
}

uint8_t obsctl_cobs_decode(const uint8_t *src, size_t len,
                           uint8_t *dst, size_t cap, size_t *out_len)
{
  size_t i = 0;
  size_t n = 0;
  if ((src == NULL && len != 0) || (dst == NULL && cap != 0)) {
    return OBSCTL_COBS_ERR_ARG;
  }
  if (len == 0) {
    return OBSCTL_COBS_ERR_TRUNCATED; /* even an empty frame encodes to 0x01 */
  }
  while (i < len) {
    uint8_t code = src[i++];
    uint8_t run;
    if (code == 0) {
      return OBSCTL_COBS_ERR_ZERO_BYTE;
    }
    run = (uint8_t)(code - 1u);
    if (run > len - i) {
      return OBSCTL_COBS_ERR_TRUNCATED;
    }
    while (run--) {
      uint8_t b = src[i++];
      if (b == 0) {
        return OBSCTL_COBS_ERR_ZERO_BYTE;
      }
      if (n >= cap) {
        return OBSCTL_COBS_ERR_OVERFLOW;
      }
      dst[n++] = b;
    }
    /* The implied zero of the last block is the delimiter itself. */
    if (code != 0xFFu && i < len) {
      if (n >= cap) {
        return OBSCTL_COBS_ERR_OVERFLOW;
      }
      dst[n++] = 0;
    }
  }
  if (out_len != NULL) {
    *out_len = n;
  }
  return OBSCTL_COBS_OK;
}

void obsctl_cobs_decoder_init(obsctl_cobs_decoder_t *dec, uint8_t *buf, size_t cap)
{
  dec->buf = buf;
  dec->cap = (buf == NULL) ? 0 : cap;
  dec->len = 0;
  dec->remaining = 0;
  dec->zero_pending = 0;
  dec->state = DEC_IDLE;
  dec->frames = 0;
  dec->overlong = 0;
  dec->malformed = 0;
}

void obsctl_cobs_decoder_resync(obsctl_cobs_decoder_t *dec)
{
  dec->state = DEC_SKIP_RESYNC;
}

uint8_t obsctl_cobs_decoder_skipping(const obsctl_cobs_decoder_t *dec)
{
  return dec->state == DEC_SKIP_OVERLONG || dec->state == DEC_SKIP_RESYNC;
}

/* Returns 0 and switches to skipping once the frame no longer fits. */
static uint8_t decoder_append(obsctl_cobs_decoder_t *dec, uint8_t byte)
{
  if (dec->len >= dec->cap) {
    dec->state = DEC_SKIP_OVERLONG;
    return 0;
  }
  dec->buf[dec->len++] = byte;
  return 1;
}

uint8_t obsctl_cobs_decoder_feed(obsctl_cobs_decoder_t *dec, uint8_t byte)
{
  if (byte == 0) {
    uint8_t state = dec->state;
    dec->state = DEC_IDLE;
    switch (state) {
      case DEC_CODE:
        dec->frames++;
        return OBSCTL_COBS_DEC_FRAME;
      case DEC_DATA:
        dec->malformed++;
        return OBSCTL_COBS_DEC_MALFORMED;
      case DEC_SKIP_OVERLONG:
        dec->overlong++;
        return OBSCTL_COBS_DEC_OVERLONG;
      default: /* IDLE: empty frame; SKIP_RESYNC: now in sync */
        return OBSCTL_COBS_DEC_NONE;
    }
  }

  if (dec->state == DEC_IDLE) {
    dec->len = 0;
    dec->zero_pending = 0;
    dec->state = DEC_CODE;
  }
  switch (dec->state) {
    case DEC_CODE:
      /* Deferred until now because the last block's zero is not data. */
      if (dec->zero_pending && !decoder_append(dec, 0)) {
        break;
      }
      dec->remaining = (uint8_t)(byte - 1u);
      dec->zero_pending = (byte != 0xFFu);
      dec->state = (dec->remaining != 0) ? DEC_DATA : DEC_CODE;
      break;
    case DEC_DATA:
      if (!decoder_append(dec, byte)) {
        break;
      }
      if (--dec->remaining == 0) {
        dec->state = DEC_CODE;
      }
      break;
    default: /* skipping to the next delimiter */
      break;
  }
  return OBSCTL_COBS_DEC_NONE;
}

uint8_t obsctl_cobs_decoder_feed_buf(obsctl_cobs_decoder_t *dec, const uint8_t *src,
                                     size_t len, size_t *consumed)
{
  size_t i = 0;
  uint8_t ev = OBSCTL_COBS_DEC_NONE;
  while (i < len && ev == OBSCTL_COBS_DEC_NONE) {
    ev = obsctl_cobs_decoder_feed(dec, src[i++]);
  }
  if (consumed != NULL) {
    *consumed = i;
  }
  return ev;
}
