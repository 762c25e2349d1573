/*
  obsctl_link.h - frames the firmware sends

  A frame is described when it is produced (a sample: the loop's record of its step,
  which the tick interrupt held for it; a reply: its type and arguments): two samples
  and one reply can wait (a command waits while the last reply has not gone to the
  UART). Then obsctl_link_stuff(), one slice per call, packs a frame into its buffer (a
  sample into a claimed TX slot: its signals in one copy of the record's raw words, the
  protocol's w32, after a slice per output computed when read, and the record released;
  a reply into the UART's reply buffer), CRCs and COBS-stuffs it there in place as many
  bytes per call as the caller asks (feeding the UART between chunks), and commits it
  when complete. Samples and the reply are built in two pipelines: a reply goes ahead of
  a sample half built (which carries on afterwards), except that a sample still holding
  its record is packed first when the next sample is due; a sample is not stuffed while
  the host talks or a reply is on its way (obsctl_uart.h: its slot could not start). The
  reply goes out through the UART's reply buffer, ahead of the samples already in TX
  slots; samples reach the UART in the order they were produced, which is their seq
  order.

  Samples and replies are two sequences (protocol: seq). A sample takes the stream's
  next seq when it is produced, also one dropped, so the host sees a loss as a gap as
  well as in the drops counter; a reply takes the replies' next.
*/
#ifndef OBSCTL_LINK_H
#define OBSCTL_LINK_H

#include <stdint.h>

#include "loop/obsctl_loop.h"

/* The sample the tick interrupt held (obsctl_app.sample and its figures): 1 if taken
   (it goes out later, and the record is released once packed); 0 if two samples are
   still waiting: nothing done, try again later. */
uint8_t obsctl_link_sample(obsctl_loop_record_t *r);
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
/* The next slice of the oldest frame, up to `bytes` bytes when
   stuffing; returns 0 when it could not
   make progress (a reply waiting for a free TX slot). A sample that finds no free
   slot is dropped and counted. */
uint8_t obsctl_link_stuff(uint8_t bytes);

#endif
