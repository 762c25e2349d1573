/*
  xcheck.c - prints CRCs and encoded frames computed by the protocol code, so
  that the avr-gcc build (run under simavr) and the host build can be diffed
  byte for byte. The AVR side uses avr-libc's _crc_ccitt_update and the AVR's
  float and integer code generation; any difference shows up as a diff line.
*/
#include <stdint.h>
#include <string.h>

#include "protocol/obsctl_protocol.h"
#include "obsctl_test_encoders.h"

#include "xcheck_out.h"

/* Short lines: simavr re-breaks UART output lines longer than its buffer. */
static void out_bytes(const char *label, const uint8_t *p, size_t n)
{
  size_t i;
  out_str(label);
  for (i = 0; i < n; i++) {
    if (i % 32u == 0) {
      out_str(i == 0 ? " " : "\n  + ");
    }
    out_hex8(p[i]);
  }
  out_char('\n');
}

static uint8_t wire[OBSCTL_PROTO_MAX_WIRE_BYTES];
static uint8_t frame[OBSCTL_PROTO_MAX_FRAME_BYTES];

/* Decodes the wire bytes back on this target and prints what it parsed. */
static void out_roundtrip(const char *label, size_t len)
{
  obsctl_cobs_decoder_t dec;
  obsctl_proto_frame_t f;
  size_t used = 0;
  uint8_t ev;
  out_bytes(label, wire, len);
  obsctl_cobs_decoder_init(&dec, frame, sizeof frame);
  ev = obsctl_cobs_decoder_feed_buf(&dec, wire, len, &used);
  out_str(" dec ");
  out_hex8(ev);
  out_hex16((uint16_t)used);
  if (ev == OBSCTL_COBS_DEC_FRAME) {
    out_hex8(obsctl_proto_parse(frame, dec.len, &f));
    out_hex8(f.type);
    out_hex16(f.seq);
    out_hex16((uint16_t)f.payload_len);
  }
  out_char('\n');
}

int main(void)
{
  static const uint8_t check[] = "123456789";
  static float x[4] = {1.0f, -2.5f, 3.14159265f, 1e-30f};
  static float xhat[4] = {0.0f, -0.0f, 65504.0f, -1.17549435e-38f};
  static float u[1] = {0.1f};
  static float y[2] = {12345.678f, -7.0e10f};
  size_t len = 0;
  uint32_t s1 = 0;
  uint32_t s2 = 0;
  uint32_t rx = 0;
  uint16_t crc;
  uint8_t b;

  out_init();
  out_str("obsctl xcheck\n");

  out_str("crc check ");
  out_hex16(obsctl_crc16(check, 9));
  out_char('\n');

  /* Every (crc, byte) pair. A plain sum would say nothing (for a fixed byte
     the update is a bijection of crc), nor would rotate-xor (the update is
     linear, so the xors cancel). Rotate-add maps a different value at any one
     step to a different end state; Fletcher's second sum catches most pairs. */
  crc = 0;
  do {
    b = 0;
    do {
      uint16_t r = obsctl_crc16_update(crc, b);
      s1 += r;
      s2 += s1;
      rx = ((rx << 1) | (rx >> 31)) + r;
    } while (++b != 0);
  } while (++crc != 0);
  out_str("crc all ");
  out_hex32(s2);
  out_char(' ');
  out_hex32(rx);
  out_char('\n');

  /* Arithmetic on floats, so the AVR's float code is compared too. */
  x[3] = x[0] / 3.0f + x[2] * x[1];
  {
    obsctl_proto_dims_t dims = {4, 1, 2};
    obsctl_proto_sample_t s;
    static uint32_t wx[4], wxhat[4], wu[1], wy[2];
    memcpy(wx, x, sizeof wx);
    memcpy(wxhat, xhat, sizeof wxhat);
    memcpy(wu, u, sizeof wu);
    memcpy(wy, y, sizeof wy);
    s.step = 0x01020304ul;
    s.x = wx;
    s.xhat = wxhat;
    s.u = wu;
    s.y = wy;
    s.cycles = 0x00003e80ul;
    s.overruns = 0xfffe;
    s.drops = 0x0100;
    b = obsctl_proto_encode_sample(0xbeef, &dims, &s, wire, sizeof wire, &len);
    out_hex8(b);
    out_roundtrip(" sample", len);
    /* The same frame stuffed 5 bytes per call into another buffer, as the firmware does. */
    {
      static uint8_t packed[OBSCTL_PROTO_MAX_WIRE_BYTES];
      obsctl_proto_writer_t w;
      obsctl_proto_stuffer_t st;
      obsctl_proto_writer_begin(&w, packed, sizeof packed, OBSCTL_PROTO_MSG_SAMPLE, 0xbeef);
      obsctl_proto_writer_sample(&w, &dims, &s);
      b = obsctl_proto_stuffer_begin(&st, &w, wire, sizeof wire);
      while (!obsctl_proto_stuffer_run(&st, 5, &len)) {
      }
      out_hex8(b);
      out_roundtrip(" sample_sliced", len);
    }
  }
  {
    /* The host's conversion of SAMPLE words, run on both targets: every frac, a spread of
       raw values (rounding ties included), folded into one checksum each. */
    uint32_t sum = 0;
    uint32_t w = 0x12345678ul;
    uint8_t frac;
    uint16_t k;
    for (frac = 0; frac <= OBSCTL_PROTO_MAX_FRAC; frac++) {
      for (k = 0; k < 64; k++) {
        float v;
        uint32_t vb;
        w = w * 1664525ul + 1013904223ul;
        v = obsctl_proto_sample_value((k & 1u) ? ((w & ~0xFFul) | 0x80ul) >> (k % 24u) : w, frac);
        memcpy(&vb, &v, sizeof vb);
        sum = ((sum << 1) | (sum >> 31)) ^ vb;
      }
    }
    out_str("sample_value ");
    out_hex32(sum);
    out_char('\n');
  }
  {
    obsctl_proto_status_reply_t r;
    r.cmd_seq = 0x1234;
    r.flags = OBSCTL_PROTO_STATUS_RUNNING;
    r.scenario = 3;
    r.decimation = 10;
    r.step = 0xdeadbeeful;
    r.overruns = 1;
    r.drops = 0x00010000ul;
    r.crc_errors = 0;
    r.rx_errors = 0xffffffffUL;
    r.min_cycles = 10900;
    r.max_cycles = 16100;
    r.max_rate_hz = 795u;
    r.max_cycles_rx = 16600u;
    r.rx_bytes = 909090ul;
    r.rx_dropped = 0x01020304ul;
    r.rx_overruns = 0xfffffffeul;
    b = obsctl_proto_encode_status_reply(0x00ff, &r, wire, sizeof wire, &len);
    out_hex8(b);
    out_roundtrip(" status", len);
  }
  {
    obsctl_proto_ping_reply_t r;
    uint8_t i;
    r.cmd_seq = 7;
    r.version = OBSCTL_PROTO_VERSION;
    r.n = 4;
    r.m = 1;
    r.p = 2;
    for (i = 0; i < OBSCTL_PROTO_SPEC_HASH_BYTES; i++) {
      r.spec_hash[i] = (uint8_t)(i * 37u);
    }
    b = obsctl_proto_encode_ping_reply(0, &r, wire, sizeof wire, &len);
    out_hex8(b);
    out_roundtrip(" ping_reply", len);
  }
  {
    obsctl_proto_nak_t nak = {OBSCTL_PROTO_MSG_SET_DECIMATION, 0x0a0b, OBSCTL_PROTO_NAK_BAD_ARGUMENT};
    b = obsctl_proto_encode_nak(1, &nak, wire, sizeof wire, &len);
    out_hex8(b);
    out_roundtrip(" nak", len);
    b = obsctl_proto_encode_set_decimation(0x0100, 0, wire, sizeof wire, &len);
    out_hex8(b);
    out_roundtrip(" set_decimation", len);
  }
  {
    /* A payload of the maximum size without zeros exercises the 254-byte block. */
    uint8_t payload[OBSCTL_PROTO_MAX_PAYLOAD_BYTES];
    uint8_t i;
    for (i = 0; i < sizeof payload; i++) {
      payload[i] = (uint8_t)(i + 1u);
    }
    b = obsctl_proto_encode(0x55, 0x0101, payload, sizeof payload, wire, sizeof wire, &len);
    out_hex8(b);
    out_roundtrip(" max", len);
  }
  out_str("end\n");
  out_done();
  return 0;
}
