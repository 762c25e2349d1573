/* obsctl_test_encoders.c - see obsctl_test_encoders.h */
#include "obsctl_test_encoders.h"

uint8_t obsctl_proto_encode_set_scenario(uint16_t seq, uint8_t scenario,
                                         uint8_t *wire, size_t cap, size_t *wire_len)
{
  obsctl_proto_writer_t w;
  obsctl_proto_writer_begin(&w, wire, cap, OBSCTL_PROTO_MSG_SET_SCENARIO, seq);
  obsctl_proto_writer_u8(&w, scenario);
  return obsctl_proto_writer_end(&w, wire_len);
}

uint8_t obsctl_proto_encode_set_decimation(uint16_t seq, uint16_t decimation,
                                           uint8_t *wire, size_t cap, size_t *wire_len)
{
  obsctl_proto_writer_t w;
  obsctl_proto_writer_begin(&w, wire, cap, OBSCTL_PROTO_MSG_SET_DECIMATION, seq);
  obsctl_proto_writer_u16(&w, decimation);
  return obsctl_proto_writer_end(&w, wire_len);
}

uint8_t obsctl_proto_encode_ack(uint16_t seq, const obsctl_proto_ack_t *ack,
                                uint8_t *wire, size_t cap, size_t *wire_len)
{
  obsctl_proto_writer_t w;
  obsctl_proto_writer_begin(&w, wire, cap, OBSCTL_PROTO_MSG_ACK, seq);
  obsctl_proto_writer_ack(&w, ack);
  return obsctl_proto_writer_end(&w, wire_len);
}

uint8_t obsctl_proto_encode_nak(uint16_t seq, const obsctl_proto_nak_t *nak,
                                uint8_t *wire, size_t cap, size_t *wire_len)
{
  obsctl_proto_writer_t w;
  obsctl_proto_writer_begin(&w, wire, cap, OBSCTL_PROTO_MSG_NAK, seq);
  obsctl_proto_writer_nak(&w, nak);
  return obsctl_proto_writer_end(&w, wire_len);
}

uint8_t obsctl_proto_encode_ping_reply(uint16_t seq, const obsctl_proto_ping_reply_t *r,
                                       uint8_t *wire, size_t cap, size_t *wire_len)
{
  obsctl_proto_writer_t w;
  obsctl_proto_writer_begin(&w, wire, cap, OBSCTL_PROTO_MSG_PING_REPLY, seq);
  obsctl_proto_writer_ping_reply(&w, r);
  return obsctl_proto_writer_end(&w, wire_len);
}

uint8_t obsctl_proto_encode_status_reply(uint16_t seq, const obsctl_proto_status_reply_t *r,
                                         uint8_t *wire, size_t cap, size_t *wire_len)
{
  obsctl_proto_writer_t w;
  obsctl_proto_writer_begin(&w, wire, cap, OBSCTL_PROTO_MSG_STATUS_REPLY, seq);
  obsctl_proto_writer_status_reply(&w, r);
  return obsctl_proto_writer_end(&w, wire_len);
}

uint8_t obsctl_proto_encode_sample(uint16_t seq, const obsctl_proto_dims_t *dims,
                                   const obsctl_proto_sample_t *s,
                                   uint8_t *wire, size_t cap, size_t *wire_len)
{
  obsctl_proto_writer_t w;
  if (wire == NULL || dims == NULL || s == NULL || !OBSCTL_SAMPLE_FITS(dims->n, dims->m, dims->p)) {
    return OBSCTL_PROTO_ERR_ARG;
  }
  if (cap < OBSCTL_SAMPLE_WIRE_BYTES(dims->n, dims->m, dims->p)) {
    return OBSCTL_PROTO_ERR_OVERFLOW;
  }
  obsctl_proto_writer_begin(&w, wire, cap, OBSCTL_PROTO_MSG_SAMPLE, seq);
  obsctl_proto_writer_sample(&w, dims, s);
  return obsctl_proto_writer_end(&w, wire_len);
}
