/*
  obsctl_cmd.h - one received frame in, its effect and reply out

  A frame that fails its CRC, has an unknown type or the wrong length, or carries a bad
  argument gets a NAK and changes nothing. Every valid command gets an ACK (or its
  reply) after it has taken effect.
*/
#ifndef OBSCTL_CMD_H
#define OBSCTL_CMD_H

#include <stddef.h>
#include <stdint.h>

/* A decoded (unstuffed) frame, as the COBS decoder hands it over. */
void obsctl_cmd_frame(const uint8_t *frame, size_t len);

/* The same in two calls: parse (CRC, type, length; a NAK and 0 for a bad frame) and,
   when it returned 1, apply (its effect and reply) until it returns 1: RESET and
   SET_SCENARIO post a request (obsctl_app.h) that the context stepping the loop serves
   at its next tick, and are ACKed once it has. The frame must stay untouched until then
   (its payload is read in place). */
uint8_t obsctl_cmd_parse(const uint8_t *frame, size_t len);
uint8_t obsctl_cmd_apply(void);

/* A frame the COBS decoder dropped (OBSCTL_COBS_DEC_OVERLONG or _MALFORMED): NAK,
   with type and seq 0, as nothing of it is left to echo. */
void obsctl_cmd_dropped(uint8_t event);

#endif
