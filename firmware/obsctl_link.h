/*
  obsctl_link.h - frames the firmware sends, each built straight into a TX slot

  Every frame takes the next seq even when it is dropped for want of a slot, so the
  host sees the loss as a gap as well as in the drops counter.
*/
#ifndef OBSCTL_LINK_H
#define OBSCTL_LINK_H

#include <stdint.h>

#include "loop/obsctl_loop.h"

/* 1 if it was encoded; 0 if dropped for want of a slot (cheaply: nothing encoded). */
uint8_t obsctl_link_sample(const obsctl_loop_record_t *r, uint32_t cycles);
/* A frame given up without trying (no time left in the tick): counted, seq used. */
void obsctl_link_drop(void);
void obsctl_link_ack(uint8_t cmd_type, uint16_t cmd_seq);
void obsctl_link_nak(uint8_t cmd_type, uint16_t cmd_seq, uint8_t reason);
void obsctl_link_ping_reply(uint16_t cmd_seq);
void obsctl_link_status_reply(uint16_t cmd_seq);

#endif
