/*
  obsctl_test_encoders.h - whole-message encoders for the tests: the messages the
  firmware sends (it packs them with common/protocol's writers, in slices) and the
  commands with a payload, each one call into a caller's buffer. Built from the same
  writers, so a test's frame has the firmware's layout by construction.
*/
#ifndef OBSCTL_TEST_ENCODERS_H
#define OBSCTL_TEST_ENCODERS_H

#include <stddef.h>
#include <stdint.h>

#include "protocol/obsctl_protocol.h"

#ifdef __cplusplus
extern "C" {
#endif

uint8_t obsctl_proto_encode_set_scenario(uint16_t seq, uint8_t scenario,
                                         uint8_t *wire, size_t cap, size_t *wire_len);
uint8_t obsctl_proto_encode_set_decimation(uint16_t seq, uint16_t decimation,
                                           uint8_t *wire, size_t cap, size_t *wire_len);
uint8_t obsctl_proto_encode_ack(uint16_t seq, const obsctl_proto_ack_t *ack,
                                uint8_t *wire, size_t cap, size_t *wire_len);
uint8_t obsctl_proto_encode_nak(uint16_t seq, const obsctl_proto_nak_t *nak,
                                uint8_t *wire, size_t cap, size_t *wire_len);
uint8_t obsctl_proto_encode_ping_reply(uint16_t seq, const obsctl_proto_ping_reply_t *r,
                                       uint8_t *wire, size_t cap, size_t *wire_len);
uint8_t obsctl_proto_encode_status_reply(uint16_t seq, const obsctl_proto_status_reply_t *r,
                                         uint8_t *wire, size_t cap, size_t *wire_len);
/* _ERR_ARG for dims or pointers that do not fit, _ERR_OVERFLOW for a cap too small. */
uint8_t obsctl_proto_encode_sample(uint16_t seq, const obsctl_proto_dims_t *dims,
                                   const obsctl_proto_sample_t *s,
                                   uint8_t *wire, size_t cap, size_t *wire_len);

#ifdef __cplusplus
}
#endif

#endif
