/*
  obsctl_link.h - frames the firmware sends

  A frame is described when it is produced (a sample: a copy of the loop's record,
  which the next step overwrites; a reply: its type and arguments): two samples and one
  reply can wait (a command waits while the last reply has not gone to the UART). Then
  obsctl_link_stuff(), one slice per call, packs the oldest into a claimed TX slot (one
  call), CRCs and COBS-stuffs it there in place as many bytes per call as the caller
  asks (feeding the UART between chunks), and commits the slot when complete, so a
  63-byte SAMPLE (~4,000 cycles all told) is spread over the slack of several ticks
  instead of taking one tick's. Frames reach the UART in the order they were produced,
  which is their seq order.

  Every frame takes the next seq when it is produced, also one dropped, so the host
  sees a loss as a gap as well as in the drops counter.
*/
#ifndef OBSCTL_LINK_H
#define OBSCTL_LINK_H

#include <stdint.h>

#include "loop/obsctl_loop.h"

/* 1 if taken (it goes out later); 0 if two samples are still waiting: nothing done,
   the caller drops this one with obsctl_link_drop(). */
uint8_t obsctl_link_sample(const obsctl_loop_record_t *r, uint32_t cycles);
/* A frame given up without trying (no time or buffer for it): counted, seq used. */
void obsctl_link_drop(void);

/* Whether a reply can be packed now; the command handler sends exactly one frame per
   command, so a command is handled only when this is 1. */
uint8_t obsctl_link_reply_free(void);
void obsctl_link_ack(uint8_t cmd_type, uint16_t cmd_seq);
void obsctl_link_nak(uint8_t cmd_type, uint16_t cmd_seq, uint8_t reason);
void obsctl_link_ping_reply(uint16_t cmd_seq);
void obsctl_link_status_reply(uint16_t cmd_seq);

/* Whether a packed frame waits to be stuffed. */
uint8_t obsctl_link_pending(void);
/* What the next obsctl_link_stuff() does with the oldest frame, so that the caller can
   ask whether its cost fits first. */
#define OBSCTL_LINK_NONE 0u
#define OBSCTL_LINK_PACK 1u    /* claim a TX slot and pack a reply */
#define OBSCTL_LINK_HEAD 5u    /* claim a TX slot and pack a sample's header */
#define OBSCTL_LINK_BODY 6u    /* a STATUS_REPLY's or PING_REPLY's payload */
#define OBSCTL_LINK_TELEMETRY 7u /* a sample's next signal computed (an output the step does not) */
#define OBSCTL_LINK_CONVERT 2u /* a sample's next signal to float32, packed */
#define OBSCTL_LINK_FINISH 3u  /* a sample's last fields */
#define OBSCTL_LINK_STUFF 4u   /* CRC and COBS of up to the bytes asked */
uint8_t obsctl_link_next(void);
/* The budget of OBSCTL_LINK_PACK for the oldest frame's type (obsctl_fw_config.h). */
uint16_t obsctl_link_pack_cycles(void);
/* The oldest frame's message type, 0 when none waits. */
uint8_t obsctl_link_oldest_type(void);

/* The next slice of the oldest frame (obsctl_link_next()), up to `bytes` bytes when
   stuffing; returns 0 when it could not
   make progress (a reply waiting for a free TX slot). A sample that finds no free
   slot (samples leave one for replies) is dropped and counted. */
uint8_t obsctl_link_stuff(uint8_t bytes);

#endif
