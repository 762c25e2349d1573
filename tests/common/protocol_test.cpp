// Frame layout, per-type packing, and rejection of corrupted frames.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "protocol/obsctl_protocol.h"
#include "obsctl_test_encoders.h"

namespace {

using Bytes = std::vector<uint8_t>;

// Compile-time sizing, as the firmware will use it.
static_assert(OBSCTL_SAMPLE_PAYLOAD_BYTES(4, 1, 1) == 52, "4+16+16+4+4+4+2+2");
static_assert(OBSCTL_SAMPLE_FRAME_BYTES(4, 1, 1) == 57, "");
static_assert(OBSCTL_SAMPLE_WIRE_BYTES(4, 1, 1) == 59, "one COBS byte + delimiter");
static_assert(OBSCTL_SAMPLE_FITS(29, 1, 0) && !OBSCTL_SAMPLE_FITS(29, 1, 1), "59 floats at most");
static_assert(OBSCTL_PROTO_MAX_FRAME_BYTES == 254 && OBSCTL_PROTO_MAX_WIRE_BYTES == 256, "");
static_assert(OBSCTL_PROTO_MAX_CMD_FRAME_BYTES == 7 && OBSCTL_PROTO_MAX_CMD_WIRE_BYTES == 9, "");
static_assert(OBSCTL_PROTO_PING_REPLY_PAYLOAD_BYTES == 38, "");
static_assert(OBSCTL_HIL_Y_PAYLOAD_BYTES(2) == 12 && OBSCTL_HIL_Y_WIRE_BYTES(2) == 19, "4+8, +5 +2");
static_assert(OBSCTL_HIL_U_PAYLOAD_BYTES(4, 1) == 40 && OBSCTL_HIL_U_WIRE_BYTES(4, 1) == 47, "4+4+16+16");
static_assert(OBSCTL_HIL_FITS(56, 1, 1) && !OBSCTL_HIL_FITS(56, 2, 1) && !OBSCTL_HIL_FITS(0, 0, 62), "");

uint32_t bits(float f)
{
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}

Bytes unstuff(const Bytes& wire)
{
  EXPECT_FALSE(wire.empty());
  EXPECT_EQ(wire.back(), 0x00) << "frame not delimited";
  Bytes out(wire.size());
  size_t len = 0;
  EXPECT_EQ(obsctl_cobs_decode(wire.data(), wire.size() - 1, out.data(), out.size(), &len), OBSCTL_COBS_OK);
  out.resize(len);
  return out;
}

Bytes stuff(const Bytes& frame)
{
  Bytes out(OBSCTL_COBS_MAX_ENCODED_BYTES(frame.size()) + 1);
  size_t len = 0;
  EXPECT_EQ(obsctl_cobs_encode(frame.data(), frame.size(), out.data(), out.size(), &len), OBSCTL_COBS_OK);
  out.resize(len);
  out.push_back(0x00);
  return out;
}

using EncodeFn = std::function<uint8_t(uint8_t*, size_t, size_t*)>;

Bytes encode_with(const EncodeFn& fn)
{
  Bytes w(OBSCTL_PROTO_MAX_WIRE_BYTES);
  size_t len = 0;
  EXPECT_EQ(fn(w.data(), w.size(), &len), OBSCTL_PROTO_OK);
  w.resize(len);
  return w;
}

// Parses one wire frame; the frame view points into `buf`.
uint8_t decode(const Bytes& wire, Bytes& buf, obsctl_proto_frame_t* f)
{
  buf.assign(OBSCTL_PROTO_MAX_FRAME_BYTES, 0);
  return obsctl_proto_decode_wire(wire.data(), wire.size(), buf.data(), buf.size(), f);
}

uint16_t le16(const Bytes& b, size_t off) { return static_cast<uint16_t>(b[off] | (b[off + 1] << 8)); }
uint32_t le32(const Bytes& b, size_t off) { return le16(b, off) | (static_cast<uint32_t>(le16(b, off + 2)) << 16); }

obsctl_proto_status_reply_t sample_status()
{
  obsctl_proto_status_reply_t r{};
  r.cmd_seq = 0xA55A;
  r.flags = OBSCTL_PROTO_STATUS_RUNNING;
  r.scenario = 2;
  r.decimation = 0x0102;
  r.step = 0x11223344;
  r.overruns = 0x01000000;
  r.drops = 5;
  r.crc_errors = 0xFFFFFFFF;
  r.rx_errors = 0;
  r.min_cycles = 10900;
  r.max_cycles = 0x00010000;
  r.max_rate_hz = 0x00BBCCDD;
  r.max_cycles_rx = 0x0A0B0C0D;
  r.rx_bytes = 0x10203040;
  r.rx_dropped = 0x00000101;
  r.rx_overruns = 0xFEDCBA98;
  return r;
}

obsctl_proto_ping_reply_t sample_ping()
{
  obsctl_proto_ping_reply_t r{};
  r.cmd_seq = 0x0100;
  r.version = OBSCTL_PROTO_VERSION;
  r.n = 4;
  r.m = 1;
  r.p = 2;
  for (unsigned i = 0; i < OBSCTL_PROTO_SPEC_HASH_BYTES; ++i) r.spec_hash[i] = static_cast<uint8_t>(i * 7);
  return r;
}

// Sample with dims, owning its arrays.
struct SampleData {
  obsctl_proto_dims_t dims;
  std::vector<float> x, xhat, u, y;
  obsctl_proto_sample_t s{};

  SampleData(uint8_t n, uint8_t m, uint8_t p, uint32_t seed) : dims{n, m, p}, x(n), xhat(n), u(m), y(p)
  {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> dist(-1e6f, 1e6f);
    for (auto* v : {&x, &xhat, &u, &y}) for (float& f : *v) f = dist(rng);
    s.step = rng();
    s.cycles = rng();
    s.overruns = static_cast<uint16_t>(rng());
    s.drops = static_cast<uint16_t>(rng());
    point();
  }
  // The words sent are the floats' bits (a float build's SAMPLE).
  std::vector<uint32_t> wx, wxhat, wu, wy;
  void point()
  {
    const auto toWords = [](const std::vector<float>& f, std::vector<uint32_t>& w) {
      w.resize(f.size());
      for (size_t i = 0; i < f.size(); ++i) w[i] = bits(f[i]);
    };
    toWords(x, wx);
    toWords(xhat, wxhat);
    toWords(u, wu);
    toWords(y, wy);
    s.x = wx.data(); s.xhat = wxhat.data(); s.u = wu.data(); s.y = wy.data();
  }
  // After a decode into the words: the floats they are.
  void fromWords()
  {
    const auto toFloats = [](const std::vector<uint32_t>& w, std::vector<float>& f) {
      for (size_t i = 0; i < w.size(); ++i) f[i] = obsctl_proto_sample_value(w[i], OBSCTL_PROTO_FORMAT_FLOAT32);
    };
    toFloats(wx, x);
    toFloats(wxhat, xhat);
    toFloats(wu, u);
    toFloats(wy, y);
  }
};

// HIL_Y and HIL_U with dims, owning their arrays.
struct HilData {
  obsctl_proto_dims_t dims;
  std::vector<float> y, u, xhat;
  obsctl_proto_hil_y_t hy{};
  obsctl_proto_hil_u_t hu{};

  HilData(uint8_t n, uint8_t m, uint8_t p, uint32_t seed) : dims{n, m, p}, y(p), u(m), xhat(n)
  {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> dist(-1e6f, 1e6f);
    for (auto* v : {&y, &u, &xhat}) for (float& f : *v) f = dist(rng);
    hy.step = rng();
    hu.step = rng();
    hu.y_step = rng();
    hu.y_cycles = rng();
    hu.cycles = rng();
    hu.missed = rng();
    point();
  }
  void point() { hy.y = y.data(); hu.u = u.data(); hu.xhat = xhat.data(); }
};

struct Message {
  std::string name;
  uint8_t type;
  size_t payload_len;
  Bytes wire;
};

// One encoded frame of every message type.
std::vector<Message> every_message()
{
  std::vector<Message> ms;
  auto add = [&](std::string name, uint8_t type, size_t plen, const EncodeFn& fn) {
    ms.push_back({std::move(name), type, plen, encode_with(fn)});
  };
  for (uint8_t t : {OBSCTL_PROTO_MSG_PING, OBSCTL_PROTO_MSG_START, OBSCTL_PROTO_MSG_STOP,
                    OBSCTL_PROTO_MSG_RESET, OBSCTL_PROTO_MSG_STATUS}) {
    add("cmd" + std::to_string(t), t, 0,
        [t](uint8_t* w, size_t c, size_t* l) { return obsctl_proto_encode(t, 0x0001, nullptr, 0, w, c, l); });
  }
  add("set_scenario", OBSCTL_PROTO_MSG_SET_SCENARIO, 1,
      [](uint8_t* w, size_t c, size_t* l) { return obsctl_proto_encode_set_scenario(2, 3, w, c, l); });
  add("set_decimation", OBSCTL_PROTO_MSG_SET_DECIMATION, 2,
      [](uint8_t* w, size_t c, size_t* l) { return obsctl_proto_encode_set_decimation(3, 1000, w, c, l); });
  add("ack", OBSCTL_PROTO_MSG_ACK, 3, [](uint8_t* w, size_t c, size_t* l) {
    obsctl_proto_ack_t a{OBSCTL_PROTO_MSG_START, 0x00FF};
    return obsctl_proto_encode_ack(4, &a, w, c, l);
  });
  add("nak", OBSCTL_PROTO_MSG_NAK, 4, [](uint8_t* w, size_t c, size_t* l) {
    obsctl_proto_nak_t n{0x42, 0x1000, OBSCTL_PROTO_NAK_UNKNOWN_TYPE};
    return obsctl_proto_encode_nak(5, &n, w, c, l);
  });
  add("ping_reply", OBSCTL_PROTO_MSG_PING_REPLY, 38, [](uint8_t* w, size_t c, size_t* l) {
    obsctl_proto_ping_reply_t r = sample_ping();
    return obsctl_proto_encode_ping_reply(6, &r, w, c, l);
  });
  add("status_reply", OBSCTL_PROTO_MSG_STATUS_REPLY, 54, [](uint8_t* w, size_t c, size_t* l) {
    obsctl_proto_status_reply_t r = sample_status();
    return obsctl_proto_encode_status_reply(7, &r, w, c, l);
  });
  add("sample", OBSCTL_PROTO_MSG_SAMPLE, OBSCTL_SAMPLE_PAYLOAD_BYTES(4, 1, 2),
      [](uint8_t* w, size_t c, size_t* l) {
        SampleData d(4, 1, 2, 1);
        return obsctl_proto_encode_sample(8, &d.dims, &d.s, w, c, l);
      });
  add("hil_y", OBSCTL_PROTO_MSG_HIL_Y, OBSCTL_HIL_Y_PAYLOAD_BYTES(2), [](uint8_t* w, size_t c, size_t* l) {
    HilData d(4, 1, 2, 2);
    return obsctl_proto_encode_hil_y(9, &d.dims, &d.hy, w, c, l);
  });
  add("hil_u", OBSCTL_PROTO_MSG_HIL_U, OBSCTL_HIL_U_PAYLOAD_BYTES(4, 1), [](uint8_t* w, size_t c, size_t* l) {
    HilData d(4, 1, 2, 3);
    return obsctl_proto_encode_hil_u(10, &d.dims, &d.hu, w, c, l);
  });
  return ms;
}

}  // namespace

// The layout of the header comment, byte by byte.
TEST(Protocol, FrameLayoutIsLittleEndianWithTrailingCrc)
{
  Bytes w = encode_with([](uint8_t* b, size_t c, size_t* l) {
    return obsctl_proto_encode_set_decimation(0x0201, 0x0A0B, b, c, l);
  });
  Bytes f = unstuff(w);
  ASSERT_EQ(f.size(), 7u);
  EXPECT_EQ(f[0], OBSCTL_PROTO_MSG_SET_DECIMATION);
  EXPECT_EQ(f[1], 0x01);
  EXPECT_EQ(f[2], 0x02);
  EXPECT_EQ(f[3], 0x0B);
  EXPECT_EQ(f[4], 0x0A);
  uint16_t crc = obsctl_crc16(f.data(), 5);
  EXPECT_EQ(f[5], crc & 0xFF);
  EXPECT_EQ(f[6], crc >> 8);
  EXPECT_EQ(w.size(), OBSCTL_PROTO_WIRE_BYTES(2));
  // Pinned: this exact frame was also produced by the avr-gcc build (avr_check.sh).
  EXPECT_EQ(encode_with([](uint8_t* b, size_t c, size_t* l) {
              return obsctl_proto_encode_set_decimation(0x0100, 0, b, c, l);
            }),
            (Bytes{0x02, 0x06, 0x02, 0x01, 0x01, 0x03, 0xCC, 0x51, 0x00}));
}

TEST(Protocol, SampleLayout)
{
  SampleData d(2, 1, 1, 3);
  d.x = {1.0f, -2.0f};
  d.xhat = {0.5f, -0.0f};
  d.u = {std::numeric_limits<float>::infinity()};
  d.y = {3.0f};
  d.point();
  d.s.step = 0x04030201;
  d.s.cycles = 0x0D0C0B0A;
  d.s.overruns = 0x0201;
  d.s.drops = 0xFFFE;
  Bytes w = encode_with([&](uint8_t* b, size_t c, size_t* l) { return obsctl_proto_encode_sample(0xBEEF, &d.dims, &d.s, b, c, l); });
  EXPECT_EQ(w.size(), OBSCTL_SAMPLE_WIRE_BYTES(2, 1, 1));
  Bytes f = unstuff(w);
  ASSERT_EQ(f.size(), OBSCTL_SAMPLE_FRAME_BYTES(2, 1, 1));
  EXPECT_EQ(f[0], OBSCTL_PROTO_MSG_SAMPLE);
  EXPECT_EQ(le16(f, 1), 0xBEEF);
  const size_t p = 3;  // payload offset
  EXPECT_EQ(le32(f, p + 0), 0x04030201u);
  EXPECT_EQ(le32(f, p + 4), 0x3F800000u);   // x[0] = 1
  EXPECT_EQ(le32(f, p + 8), 0xC0000000u);   // x[1] = -2
  EXPECT_EQ(le32(f, p + 12), 0x3F000000u);  // xhat[0] = 0.5
  EXPECT_EQ(le32(f, p + 16), 0x80000000u);  // xhat[1] = -0
  EXPECT_EQ(le32(f, p + 20), 0x7F800000u);  // u[0] = inf
  EXPECT_EQ(le32(f, p + 24), 0x40400000u);  // y[0] = 3
  EXPECT_EQ(le32(f, p + 28), 0x0D0C0B0Au);
  EXPECT_EQ(le16(f, p + 32), 0x0201);
  EXPECT_EQ(le16(f, p + 34), 0xFFFE);
  EXPECT_EQ(le16(f, p + 36), obsctl_crc16(f.data(), p + 36));
}

TEST(Protocol, HilLayout)
{
  HilData d(2, 1, 1, 4);
  d.y = {-2.0f};
  d.u = {0.5f};
  d.xhat = {1.0f, -0.0f};
  d.point();
  d.hy.step = 0x04030201;
  Bytes w = encode_with([&](uint8_t* b, size_t c, size_t* l) { return obsctl_proto_encode_hil_y(0x1234, &d.dims, &d.hy, b, c, l); });
  EXPECT_EQ(w.size(), OBSCTL_HIL_Y_WIRE_BYTES(1));
  Bytes f = unstuff(w);
  ASSERT_EQ(f.size(), OBSCTL_HIL_Y_FRAME_BYTES(1));
  EXPECT_EQ(f[0], OBSCTL_PROTO_MSG_HIL_Y);
  EXPECT_EQ(le16(f, 1), 0x1234);
  EXPECT_EQ(le32(f, 3), 0x04030201u);
  EXPECT_EQ(le32(f, 7), 0xC0000000u);  // y[0] = -2
  EXPECT_EQ(le16(f, 11), obsctl_crc16(f.data(), 11));

  d.hu.step = 0x14131211;
  d.hu.y_step = 0x54535251;
  d.hu.y_cycles = 0x24232221;
  d.hu.cycles = 0x34333231;
  d.hu.missed = 0x44434241;
  w = encode_with([&](uint8_t* b, size_t c, size_t* l) { return obsctl_proto_encode_hil_u(0x5678, &d.dims, &d.hu, b, c, l); });
  EXPECT_EQ(w.size(), OBSCTL_HIL_U_WIRE_BYTES(2, 1));
  f = unstuff(w);
  ASSERT_EQ(f.size(), OBSCTL_PROTO_FRAME_BYTES(OBSCTL_HIL_U_PAYLOAD_BYTES(2, 1)));
  EXPECT_EQ(f[0], OBSCTL_PROTO_MSG_HIL_U);
  EXPECT_EQ(le16(f, 1), 0x5678);
  const size_t p = 3;
  EXPECT_EQ(le32(f, p + 0), 0x14131211u);
  EXPECT_EQ(le32(f, p + 4), 0x3F000000u);   // u[0] = 0.5
  EXPECT_EQ(le32(f, p + 8), 0x3F800000u);   // xhat[0] = 1
  EXPECT_EQ(le32(f, p + 12), 0x80000000u);  // xhat[1] = -0
  EXPECT_EQ(le32(f, p + 16), 0x54535251u);
  EXPECT_EQ(le32(f, p + 20), 0x24232221u);
  EXPECT_EQ(le32(f, p + 24), 0x34333231u);
  EXPECT_EQ(le32(f, p + 28), 0x44434241u);
  EXPECT_EQ(le16(f, p + 32), obsctl_crc16(f.data(), p + 32));
}

TEST(Protocol, HilRoundTripsBitExactAndRefusesWrongDims)
{
  const uint8_t shapes[][3] = {{1, 1, 1}, {4, 1, 2}, {6, 3, 3}, {56, 1, 0}, {0, 0, 61}};
  uint32_t seed = 100;
  for (const auto& sh : shapes) {
    HilData d(sh[0], sh[1], sh[2], ++seed);
    if (!d.y.empty()) d.y[0] = std::numeric_limits<float>::quiet_NaN();
    if (!d.xhat.empty()) d.xhat[0] = std::numeric_limits<float>::denorm_min();
    d.point();
    HilData out(sh[0], sh[1], sh[2], 999);
    Bytes buf;
    obsctl_proto_frame_t f{};

    Bytes w = encode_with([&](uint8_t* b, size_t c, size_t* l) { return obsctl_proto_encode_hil_y(7, &d.dims, &d.hy, b, c, l); });
    ASSERT_EQ(decode(w, buf, &f), OBSCTL_PROTO_OK);
    ASSERT_EQ(obsctl_proto_decode_hil_y(&f, &out.dims, &out.hy), OBSCTL_PROTO_OK);
    EXPECT_EQ(out.hy.step, d.hy.step);
    for (size_t i = 0; i < d.y.size(); ++i) EXPECT_EQ(bits(out.y[i]), bits(d.y[i]));
    obsctl_proto_dims_t other = d.dims;
    other.p = static_cast<uint8_t>(other.p == 0 ? 1 : other.p - 1);
    EXPECT_EQ(obsctl_proto_decode_hil_y(&f, &other, &out.hy), OBSCTL_PROTO_ERR_LENGTH);
    EXPECT_EQ(obsctl_proto_decode_hil_u(&f, &out.dims, &out.hu), OBSCTL_PROTO_ERR_TYPE);

    w = encode_with([&](uint8_t* b, size_t c, size_t* l) { return obsctl_proto_encode_hil_u(8, &d.dims, &d.hu, b, c, l); });
    ASSERT_EQ(decode(w, buf, &f), OBSCTL_PROTO_OK);
    ASSERT_EQ(obsctl_proto_decode_hil_u(&f, &out.dims, &out.hu), OBSCTL_PROTO_OK);
    EXPECT_EQ(out.hu.step, d.hu.step);
    EXPECT_EQ(out.hu.y_step, d.hu.y_step);
    EXPECT_EQ(out.hu.y_cycles, d.hu.y_cycles);
    EXPECT_EQ(out.hu.cycles, d.hu.cycles);
    EXPECT_EQ(out.hu.missed, d.hu.missed);
    for (size_t i = 0; i < d.u.size(); ++i) EXPECT_EQ(bits(out.u[i]), bits(d.u[i]));
    for (size_t i = 0; i < d.xhat.size(); ++i) EXPECT_EQ(bits(out.xhat[i]), bits(d.xhat[i]));
    other = d.dims;
    other.n = static_cast<uint8_t>(other.n > 0 ? other.n - 1 : 1);
    EXPECT_EQ(obsctl_proto_decode_hil_u(&f, &other, &out.hu), OBSCTL_PROTO_ERR_LENGTH);
    EXPECT_EQ(obsctl_proto_check_length(&f, nullptr), OBSCTL_PROTO_ERR_ARG);
  }
  // Dims no frame can hold, and missing arrays, are refused before anything is written.
  HilData big(57, 1, 1, 1);
  Bytes w(1024);
  size_t len = 0;
  EXPECT_EQ(obsctl_proto_encode_hil_u(0, &big.dims, &big.hu, w.data(), w.size(), &len), OBSCTL_PROTO_ERR_ARG);
  HilData d(4, 1, 2, 1);
  d.hu.xhat = nullptr;
  EXPECT_EQ(obsctl_proto_encode_hil_u(0, &d.dims, &d.hu, w.data(), w.size(), &len), OBSCTL_PROTO_ERR_ARG);
  d.hy.y = nullptr;
  EXPECT_EQ(obsctl_proto_encode_hil_y(0, &d.dims, &d.hy, w.data(), w.size(), &len), OBSCTL_PROTO_ERR_ARG);
}

TEST(Protocol, EveryMessageTypeRoundTrips)
{
  for (const Message& m : every_message()) {
    SCOPED_TRACE(m.name);
    Bytes buf;
    obsctl_proto_frame_t f{};
    ASSERT_EQ(decode(m.wire, buf, &f), OBSCTL_PROTO_OK);
    EXPECT_EQ(f.type, m.type);
    EXPECT_EQ(f.payload_len, m.payload_len);
    EXPECT_EQ(m.wire.size(), OBSCTL_PROTO_WIRE_BYTES(m.payload_len));  // exact below 254 bytes
    obsctl_proto_dims_t dims{4, 1, 2};
    EXPECT_EQ(obsctl_proto_check_length(&f, &dims), OBSCTL_PROTO_OK);
    EXPECT_EQ(((m.type & OBSCTL_PROTO_DIR_TO_HOST_BIT) != 0),
              m.type >= OBSCTL_PROTO_MSG_SAMPLE);
  }
}

TEST(Protocol, CommandsRoundTrip)
{
  Bytes buf;
  obsctl_proto_frame_t f{};
  for (uint8_t t : {OBSCTL_PROTO_MSG_PING, OBSCTL_PROTO_MSG_START, OBSCTL_PROTO_MSG_STOP,
                    OBSCTL_PROTO_MSG_RESET, OBSCTL_PROTO_MSG_STATUS}) {
    for (uint16_t seq : {0x0000, 0x0001, 0x00FF, 0x0100, 0xFFFF}) {
      Bytes w = encode_with([&](uint8_t* b, size_t c, size_t* l) { return obsctl_proto_encode(t, seq, nullptr, 0, b, c, l); });
      ASSERT_EQ(decode(w, buf, &f), OBSCTL_PROTO_OK);
      EXPECT_EQ(f.type, t);
      EXPECT_EQ(f.seq, seq);
      EXPECT_EQ(f.payload_len, 0u);
      EXPECT_EQ(obsctl_proto_check_length(&f, nullptr), OBSCTL_PROTO_OK);
    }
  }
  for (uint8_t sc : {0, 1, 3, 255}) {
    Bytes w = encode_with([&](uint8_t* b, size_t c, size_t* l) { return obsctl_proto_encode_set_scenario(9, sc, b, c, l); });
    ASSERT_EQ(decode(w, buf, &f), OBSCTL_PROTO_OK);
    uint8_t got = 0xAA;
    ASSERT_EQ(obsctl_proto_decode_set_scenario(&f, &got), OBSCTL_PROTO_OK);
    EXPECT_EQ(got, sc);
    EXPECT_EQ(f.seq, 9);
  }
  for (uint16_t dec : {0, 1, 10, 256, 0xFFFF}) {
    Bytes w = encode_with([&](uint8_t* b, size_t c, size_t* l) { return obsctl_proto_encode_set_decimation(10, dec, b, c, l); });
    ASSERT_EQ(decode(w, buf, &f), OBSCTL_PROTO_OK);
    uint16_t got = 0xAAAA;
    ASSERT_EQ(obsctl_proto_decode_set_decimation(&f, &got), OBSCTL_PROTO_OK);
    EXPECT_EQ(got, dec);
  }
}

TEST(Protocol, RepliesRoundTrip)
{
  Bytes buf;
  obsctl_proto_frame_t f{};

  obsctl_proto_ack_t ack{OBSCTL_PROTO_MSG_SET_SCENARIO, 0xFEDC};
  Bytes w = encode_with([&](uint8_t* b, size_t c, size_t* l) { return obsctl_proto_encode_ack(0x1234, &ack, b, c, l); });
  ASSERT_EQ(decode(w, buf, &f), OBSCTL_PROTO_OK);
  EXPECT_EQ(f.seq, 0x1234);
  obsctl_proto_ack_t ack2{};
  ASSERT_EQ(obsctl_proto_decode_ack(&f, &ack2), OBSCTL_PROTO_OK);
  EXPECT_EQ(ack2.cmd_type, ack.cmd_type);
  EXPECT_EQ(ack2.cmd_seq, ack.cmd_seq);

  for (uint8_t reason : {OBSCTL_PROTO_NAK_UNKNOWN_TYPE, OBSCTL_PROTO_NAK_BAD_LENGTH, OBSCTL_PROTO_NAK_BAD_CRC,
                         OBSCTL_PROTO_NAK_BAD_ARGUMENT}) {
    obsctl_proto_nak_t nak{0x7E, 0x0102, reason};
    w = encode_with([&](uint8_t* b, size_t c, size_t* l) { return obsctl_proto_encode_nak(1, &nak, b, c, l); });
    ASSERT_EQ(decode(w, buf, &f), OBSCTL_PROTO_OK);
    obsctl_proto_nak_t nak2{};
    ASSERT_EQ(obsctl_proto_decode_nak(&f, &nak2), OBSCTL_PROTO_OK);
    EXPECT_EQ(nak2.cmd_type, 0x7E);
    EXPECT_EQ(nak2.cmd_seq, 0x0102);
    EXPECT_EQ(nak2.reason, reason);
  }

  obsctl_proto_ping_reply_t ping = sample_ping();
  w = encode_with([&](uint8_t* b, size_t c, size_t* l) { return obsctl_proto_encode_ping_reply(2, &ping, b, c, l); });
  ASSERT_EQ(decode(w, buf, &f), OBSCTL_PROTO_OK);
  obsctl_proto_ping_reply_t ping2{};
  ASSERT_EQ(obsctl_proto_decode_ping_reply(&f, &ping2), OBSCTL_PROTO_OK);
  EXPECT_EQ(ping2.cmd_seq, ping.cmd_seq);
  EXPECT_EQ(ping2.version, OBSCTL_PROTO_VERSION);
  EXPECT_EQ(ping2.n, 4);
  EXPECT_EQ(ping2.m, 1);
  EXPECT_EQ(ping2.p, 2);
  EXPECT_EQ(0, std::memcmp(ping2.spec_hash, ping.spec_hash, OBSCTL_PROTO_SPEC_HASH_BYTES));
  // Wire order of the PING_REPLY payload.
  Bytes fr = unstuff(w);
  EXPECT_EQ(le16(fr, 3), 0x0100);
  EXPECT_EQ(fr[5], OBSCTL_PROTO_VERSION);
  EXPECT_EQ(fr[6], 4);
  EXPECT_EQ(fr[9], ping.spec_hash[0]);
  EXPECT_EQ(fr[9 + 31], ping.spec_hash[31]);

  obsctl_proto_status_reply_t st = sample_status();
  w = encode_with([&](uint8_t* b, size_t c, size_t* l) { return obsctl_proto_encode_status_reply(3, &st, b, c, l); });
  ASSERT_EQ(decode(w, buf, &f), OBSCTL_PROTO_OK);
  obsctl_proto_status_reply_t st2{};
  ASSERT_EQ(obsctl_proto_decode_status_reply(&f, &st2), OBSCTL_PROTO_OK);
  EXPECT_EQ(st2.cmd_seq, st.cmd_seq);
  EXPECT_EQ(st2.flags, st.flags);
  EXPECT_EQ(st2.scenario, st.scenario);
  EXPECT_EQ(st2.decimation, st.decimation);
  EXPECT_EQ(st2.step, st.step);
  EXPECT_EQ(st2.overruns, st.overruns);
  EXPECT_EQ(st2.drops, st.drops);
  EXPECT_EQ(st2.crc_errors, st.crc_errors);
  EXPECT_EQ(st2.rx_errors, st.rx_errors);
  EXPECT_EQ(st2.min_cycles, st.min_cycles);
  EXPECT_EQ(st2.max_cycles, st.max_cycles);
  EXPECT_EQ(st2.max_rate_hz, st.max_rate_hz);
  EXPECT_EQ(st2.max_cycles_rx, st.max_cycles_rx);
  EXPECT_EQ(st2.rx_bytes, st.rx_bytes);
  EXPECT_EQ(st2.rx_dropped, st.rx_dropped);
  EXPECT_EQ(st2.rx_overruns, st.rx_overruns);
  // Wire order of the STATUS_REPLY payload: spot-check the ends.
  fr = unstuff(w);
  EXPECT_EQ(le16(fr, 3 + 0), st.cmd_seq);
  EXPECT_EQ(le16(fr, 3 + 4), st.decimation);
  EXPECT_EQ(le32(fr, 3 + 18), st.crc_errors);
  EXPECT_EQ(le32(fr, 3 + 30), st.max_cycles);
  EXPECT_EQ(le32(fr, 3 + 34), st.max_rate_hz);
  EXPECT_EQ(le32(fr, 3 + 38), st.max_cycles_rx);
  EXPECT_EQ(le32(fr, 3 + 42), st.rx_bytes);
  EXPECT_EQ(le32(fr, 3 + 46), st.rx_dropped);
  EXPECT_EQ(le32(fr, 3 + 50), st.rx_overruns);
  EXPECT_EQ(fr.size(), 3u + 54u + 2u);
}

TEST(Protocol, SamplesRoundTripBitExactForManyShapes)
{
  const uint8_t shapes[][3] = {{0, 0, 0}, {1, 1, 1}, {2, 1, 1}, {4, 1, 2}, {6, 3, 3}, {29, 1, 0}, {0, 0, 59}};
  uint32_t seed = 0;
  for (const auto& sh : shapes) {
    SampleData d(sh[0], sh[1], sh[2], ++seed);
    if (!d.x.empty()) {
      d.x[0] = std::numeric_limits<float>::quiet_NaN();
      d.xhat[0] = std::numeric_limits<float>::denorm_min();
    }
    d.point();
    Bytes w = encode_with([&](uint8_t* b, size_t c, size_t* l) { return obsctl_proto_encode_sample(0x8000, &d.dims, &d.s, b, c, l); });
    EXPECT_EQ(w.size(), OBSCTL_SAMPLE_WIRE_BYTES(sh[0], sh[1], sh[2]));
    Bytes buf;
    obsctl_proto_frame_t f{};
    ASSERT_EQ(decode(w, buf, &f), OBSCTL_PROTO_OK);
    SampleData out(sh[0], sh[1], sh[2], 999);
    ASSERT_EQ(obsctl_proto_decode_sample(&f, &out.dims, &out.s), OBSCTL_PROTO_OK);
    out.fromWords();
    EXPECT_EQ(f.seq, 0x8000);
    EXPECT_EQ(out.s.step, d.s.step);
    EXPECT_EQ(out.s.cycles, d.s.cycles);
    EXPECT_EQ(out.s.overruns, d.s.overruns);
    EXPECT_EQ(out.s.drops, d.s.drops);
    auto same = [](const std::vector<float>& a, const std::vector<float>& b) {
      if (a.size() != b.size()) return false;
      for (size_t i = 0; i < a.size(); ++i) if (bits(a[i]) != bits(b[i])) return false;
      return true;
    };
    EXPECT_TRUE(same(out.x, d.x));
    EXPECT_TRUE(same(out.xhat, d.xhat));
    EXPECT_TRUE(same(out.u, d.u));
    EXPECT_TRUE(same(out.y, d.y));
    // The same frame parsed with the wrong dims is refused, not misread.
    obsctl_proto_dims_t other = d.dims;
    if (OBSCTL_SAMPLE_FITS(other.n, other.m, other.p + 1)) {
      other.p++;
    } else if (other.p > 0) {
      other.p--;
    } else {
      other.m--;
    }
    EXPECT_EQ(obsctl_proto_decode_sample(&f, &other, &out.s), OBSCTL_PROTO_ERR_LENGTH);
  }
}

TEST(Protocol, SampleDimsThatDoNotFitAreRefused)
{
  SampleData d(30, 0, 0, 1);  // 12 + 240 > 249
  Bytes w(1024);
  size_t len = 0;
  EXPECT_EQ(obsctl_proto_encode_sample(0, &d.dims, &d.s, w.data(), w.size(), &len), OBSCTL_PROTO_ERR_ARG);
  EXPECT_EQ(obsctl_proto_encode_sample(0, nullptr, &d.s, w.data(), w.size(), &len), OBSCTL_PROTO_ERR_ARG);
  d.s.xhat = nullptr;
  obsctl_proto_dims_t small{1, 0, 0};
  EXPECT_EQ(obsctl_proto_encode_sample(0, &small, &d.s, w.data(), w.size(), &len), OBSCTL_PROTO_ERR_ARG);
}

TEST(Protocol, PayloadLimit)
{
  Bytes payload(OBSCTL_PROTO_MAX_PAYLOAD_BYTES, 0x11);
  Bytes w(OBSCTL_PROTO_MAX_WIRE_BYTES + 10);
  size_t len = 0;
  ASSERT_EQ(obsctl_proto_encode(0x55, 1, payload.data(), payload.size(), w.data(), w.size(), &len), OBSCTL_PROTO_OK);
  EXPECT_EQ(len, OBSCTL_PROTO_MAX_WIRE_BYTES);
  payload.push_back(0x11);
  EXPECT_EQ(obsctl_proto_encode(0x55, 1, payload.data(), payload.size(), w.data(), w.size(), &len), OBSCTL_PROTO_ERR_ARG);
  EXPECT_EQ(obsctl_proto_encode(0x55, 1, nullptr, 3, w.data(), w.size(), &len), OBSCTL_PROTO_ERR_ARG);
}

TEST(Protocol, EncodeOverflowAtEveryShortCapacity)
{
  for (const Message& m : every_message()) {
    SCOPED_TRACE(m.name);
    Bytes buf;
    obsctl_proto_frame_t f{};
    ASSERT_EQ(decode(m.wire, buf, &f), OBSCTL_PROTO_OK);
    Bytes payload(f.payload, f.payload + f.payload_len);
    for (size_t cap = 0; cap < m.wire.size(); ++cap) {
      Bytes w(cap + 8, 0xA5);
      size_t len = 0;
      EXPECT_EQ(obsctl_proto_encode(f.type, f.seq, payload.data(), payload.size(), w.data(), cap, &len),
                OBSCTL_PROTO_ERR_OVERFLOW) << "cap " << cap;
      for (size_t i = cap; i < w.size(); ++i) ASSERT_EQ(w[i], 0xA5) << "write past cap " << cap;
    }
    // The generic encoder reproduces the typed one exactly.
    Bytes w(m.wire.size());
    size_t len = 0;
    ASSERT_EQ(obsctl_proto_encode(f.type, f.seq, payload.data(), payload.size(), w.data(), w.size(), &len), OBSCTL_PROTO_OK);
    EXPECT_EQ(w, m.wire);
  }
}

TEST(Protocol, ShortFramesRejected)
{
  const uint8_t raw[4] = {0x01, 0x00, 0x00, 0x00};
  obsctl_proto_frame_t f{};
  for (size_t n = 0; n < 4; ++n) EXPECT_EQ(obsctl_proto_parse(raw, n, &f), OBSCTL_PROTO_ERR_SHORT);
  EXPECT_EQ(obsctl_proto_nak_reason(OBSCTL_PROTO_ERR_SHORT), OBSCTL_PROTO_NAK_BAD_LENGTH);
  EXPECT_EQ(obsctl_proto_parse(nullptr, 5, &f), OBSCTL_PROTO_ERR_ARG);
}

TEST(Protocol, WrongTypeAndLengthRejected)
{
  Bytes buf;
  obsctl_proto_frame_t f{};
  // SET_DECIMATION with a 1-byte payload: CRC fine, length wrong.
  const uint8_t one = 5;
  Bytes w = encode_with([&](uint8_t* b, size_t c, size_t* l) {
    return obsctl_proto_encode(OBSCTL_PROTO_MSG_SET_DECIMATION, 1, &one, 1, b, c, l);
  });
  ASSERT_EQ(decode(w, buf, &f), OBSCTL_PROTO_OK);
  uint16_t dec = 0;
  EXPECT_EQ(obsctl_proto_check_length(&f, nullptr), OBSCTL_PROTO_ERR_LENGTH);
  EXPECT_EQ(obsctl_proto_decode_set_decimation(&f, &dec), OBSCTL_PROTO_ERR_LENGTH);
  EXPECT_EQ(obsctl_proto_nak_reason(OBSCTL_PROTO_ERR_LENGTH), OBSCTL_PROTO_NAK_BAD_LENGTH);
  // ... and it is not a SET_SCENARIO either.
  uint8_t sc = 0;
  EXPECT_EQ(obsctl_proto_decode_set_scenario(&f, &sc), OBSCTL_PROTO_ERR_TYPE);
  // A command with a payload it should not have.
  w = encode_with([&](uint8_t* b, size_t c, size_t* l) { return obsctl_proto_encode(OBSCTL_PROTO_MSG_START, 1, &one, 1, b, c, l); });
  ASSERT_EQ(decode(w, buf, &f), OBSCTL_PROTO_OK);
  EXPECT_EQ(obsctl_proto_check_length(&f, nullptr), OBSCTL_PROTO_ERR_LENGTH);
  // Unknown types: parse succeeds (so a NAK can name them), the check does not.
  for (uint8_t t : {0x00, 0x08, 0x7F, 0x82, 0xA2, 0xFF}) {
    w = encode_with([&](uint8_t* b, size_t c, size_t* l) { return obsctl_proto_encode(t, 1, nullptr, 0, b, c, l); });
    ASSERT_EQ(decode(w, buf, &f), OBSCTL_PROTO_OK);
    EXPECT_EQ(f.type, t);
    EXPECT_EQ(obsctl_proto_check_length(&f, nullptr), OBSCTL_PROTO_ERR_TYPE);
  }
  EXPECT_EQ(obsctl_proto_nak_reason(OBSCTL_PROTO_ERR_TYPE), OBSCTL_PROTO_NAK_UNKNOWN_TYPE);
  // A SAMPLE cannot be length-checked without dims.
  f.type = OBSCTL_PROTO_MSG_SAMPLE;
  EXPECT_EQ(obsctl_proto_check_length(&f, nullptr), OBSCTL_PROTO_ERR_ARG);
  EXPECT_EQ(obsctl_proto_nak_reason(OBSCTL_PROTO_OK), 0);
  EXPECT_EQ(obsctl_proto_nak_reason(OBSCTL_PROTO_ERR_OVERFLOW), 0);
}

TEST(Protocol, DecodeWireRejectsBadCobs)
{
  Bytes buf(OBSCTL_PROTO_MAX_FRAME_BYTES);
  obsctl_proto_frame_t f{};
  const uint8_t bad[] = {0x05, 0x01, 0x00};
  EXPECT_EQ(obsctl_proto_decode_wire(bad, sizeof bad, buf.data(), buf.size(), &f), OBSCTL_PROTO_ERR_COBS);
  EXPECT_EQ(obsctl_proto_decode_wire(bad, 0, buf.data(), buf.size(), &f), OBSCTL_PROTO_ERR_COBS);
  Bytes w = every_message().back().wire;
  EXPECT_EQ(obsctl_proto_decode_wire(w.data(), w.size(), buf.data(), 10, &f), OBSCTL_PROTO_ERR_OVERFLOW);
  // The delimiter is optional.
  EXPECT_EQ(obsctl_proto_decode_wire(w.data(), w.size() - 1, buf.data(), buf.size(), &f), OBSCTL_PROTO_OK);
}

// CRC-16 detects every single-bit error; check that the frame layer actually
// applies it to every bit of every message type, header and CRC included.
TEST(Protocol, EverySingleBitFlipInAFrameIsRejectedByCrc)
{
  for (const Message& m : every_message()) {
    SCOPED_TRACE(m.name);
    Bytes frame = unstuff(m.wire);
    for (size_t bit = 0; bit < frame.size() * 8; ++bit) {
      Bytes bad = frame;
      bad[bit / 8] = static_cast<uint8_t>(bad[bit / 8] ^ (1u << (bit % 8)));
      Bytes buf;
      obsctl_proto_frame_t f{};
      ASSERT_EQ(decode(stuff(bad), buf, &f), OBSCTL_PROTO_ERR_CRC) << "bit " << bit;
    }
  }
}

// On the wire a flipped bit can also hit a COBS code byte or make a 0x00;
// nothing corrupted may come out of the receive path as a valid frame.
TEST(Protocol, EverySingleBitFlipOnTheWireIsRejected)
{
  for (const Message& m : every_message()) {
    SCOPED_TRACE(m.name);
    for (size_t bit = 0; bit < (m.wire.size() - 1) * 8; ++bit) {
      Bytes bad = m.wire;
      bad[bit / 8] = static_cast<uint8_t>(bad[bit / 8] ^ (1u << (bit % 8)));
      uint8_t buf[OBSCTL_PROTO_MAX_FRAME_BYTES];
      obsctl_cobs_decoder_t dec;
      obsctl_cobs_decoder_init(&dec, buf, sizeof buf);
      for (uint8_t b : bad) {
        if (obsctl_cobs_decoder_feed(&dec, b) == OBSCTL_COBS_DEC_FRAME) {
          obsctl_proto_frame_t f{};
          EXPECT_NE(obsctl_proto_parse(buf, dec.len, &f), OBSCTL_PROTO_OK) << "bit " << bit;
        }
      }
    }
  }
}

// The whole receive path: a stream of every message type with noise in
// between, through the incremental decoder, as the host tool will read it.
TEST(Protocol, StreamWithNoiseRecoversEveryIntactFrame)
{
  std::vector<Message> ms = every_message();
  std::mt19937 rng(2024);
  Bytes stream;
  std::vector<uint8_t> want;
  for (int round = 0; round < 50; ++round) {
    for (const Message& m : ms) {
      if (rng() % 4 == 0) {  // noise: random bytes, sometimes containing zeros
        for (size_t i = rng() % 40; i > 0; --i) stream.push_back(static_cast<uint8_t>(rng() % 8 ? rng() : 0));
        stream.push_back(0x00);
      }
      if (rng() % 5 == 0) {  // a frame cut short by the next one
        stream.insert(stream.end(), m.wire.begin(), m.wire.begin() + static_cast<long>(rng() % (m.wire.size() - 1)));
        stream.push_back(0x00);
      }
      stream.insert(stream.end(), m.wire.begin(), m.wire.end());
      want.push_back(m.type);
    }
  }
  uint8_t buf[OBSCTL_PROTO_MAX_FRAME_BYTES];
  obsctl_cobs_decoder_t dec;
  obsctl_cobs_decoder_init(&dec, buf, sizeof buf);
  std::vector<uint8_t> got;
  size_t rejected = 0;
  for (uint8_t b : stream) {
    if (obsctl_cobs_decoder_feed(&dec, b) != OBSCTL_COBS_DEC_FRAME) continue;
    obsctl_proto_frame_t f{};
    obsctl_proto_dims_t dims{4, 1, 2};
    if (obsctl_proto_parse(buf, dec.len, &f) == OBSCTL_PROTO_OK && obsctl_proto_check_length(&f, &dims) == OBSCTL_PROTO_OK) {
      got.push_back(f.type);
    } else {
      ++rejected;
    }
  }
  EXPECT_EQ(got, want);
  EXPECT_GT(rejected + dec.malformed + dec.overlong, 0u);
}

// The firmware can size its RX buffer from OBSCTL_PROTO_MAX_CMD_FRAME_BYTES.
TEST(Protocol, CommandsFitTheFirmwareRxBuffer)
{
  uint8_t buf[OBSCTL_PROTO_MAX_CMD_FRAME_BYTES];
  obsctl_cobs_decoder_t dec;
  obsctl_cobs_decoder_init(&dec, buf, sizeof buf);
  int commands = 0;
  for (const Message& m : every_message()) {
    // HIL_Y goes only to the HIL firmware, which sizes its buffer for it (firmware/hil).
    if ((m.type & OBSCTL_PROTO_DIR_TO_HOST_BIT) || m.type == OBSCTL_PROTO_MSG_HIL_Y) continue;
    EXPECT_LE(m.wire.size(), OBSCTL_PROTO_MAX_CMD_WIRE_BYTES);
    uint8_t ev = OBSCTL_COBS_DEC_NONE;
    for (uint8_t b : m.wire) ev = obsctl_cobs_decoder_feed(&dec, b);
    ASSERT_EQ(ev, OBSCTL_COBS_DEC_FRAME) << m.name;
    obsctl_proto_frame_t f{};
    EXPECT_EQ(obsctl_proto_parse(buf, dec.len, &f), OBSCTL_PROTO_OK);
    ++commands;
  }
  EXPECT_EQ(commands, 7);
}

// The writer is public so the firmware can pack from its own state; packing
// field by field gives the same bytes as the typed encoder.
TEST(Protocol, WriterFieldByFieldMatchesTypedEncoder)
{
  SampleData d(3, 2, 1, 17);
  Bytes want = encode_with([&](uint8_t* b, size_t c, size_t* l) { return obsctl_proto_encode_sample(77, &d.dims, &d.s, b, c, l); });
  Bytes w(OBSCTL_SAMPLE_WIRE_BYTES(3, 2, 1));
  obsctl_proto_writer_t wr;
  obsctl_proto_writer_begin(&wr, w.data(), w.size(), OBSCTL_PROTO_MSG_SAMPLE, 77);
  obsctl_proto_writer_u32(&wr, d.s.step);
  for (float v : d.x) obsctl_proto_writer_f32(&wr, v);
  obsctl_proto_writer_f32_array(&wr, d.xhat.data(), 3);
  obsctl_proto_writer_f32_array(&wr, d.u.data(), 2);
  obsctl_proto_writer_f32(&wr, d.y[0]);
  obsctl_proto_writer_u32(&wr, d.s.cycles);
  obsctl_proto_writer_u16(&wr, d.s.overruns);
  obsctl_proto_writer_u8(&wr, static_cast<uint8_t>(d.s.drops & 0xFF));
  obsctl_proto_writer_bytes(&wr, nullptr, 0);
  obsctl_proto_writer_u8(&wr, static_cast<uint8_t>(d.s.drops >> 8));
  size_t len = 0;
  ASSERT_EQ(obsctl_proto_writer_end(&wr, &len), OBSCTL_PROTO_OK);
  EXPECT_EQ(len, w.size());
  EXPECT_EQ(w, want);
}

// The firmware stuffs a frame in slices over several ticks, into a TX slot other than
// the buffer it packed in: for every slice size, in place or not, the bytes are those
// of the one-shot end(), and nothing is written past them.
TEST(Protocol, StufferInSlicesMatchesEndForEverySliceSize)
{
  for (uint32_t seed = 0; seed < 40; ++seed) {
    // Shapes from tiny to the largest sample, values with and without zero bytes.
    SampleData d(1 + seed % 8, 1 + seed % 3, 1 + seed % 5, seed);
    if (seed % 4 == 0) std::fill(d.x.begin(), d.x.end(), 0.0f);
    d.s.cycles = seed % 3 == 0 ? 0 : 0x01020300u + seed;
    const Bytes want = encode_with([&](uint8_t* b, size_t c, size_t* l) {
      return obsctl_proto_encode_sample(static_cast<uint16_t>(seed * 257), &d.dims, &d.s, b, c, l);
    });
    for (unsigned slice = 1; slice <= want.size(); slice += (slice < 12 ? 1 : 7)) {
      for (int in_place = 0; in_place < 2; ++in_place) {
        Bytes packed(want.size() + 8, 0xA5);
        Bytes other(want.size() + 8, 0x5A);
        obsctl_proto_writer_t wr;
        obsctl_proto_writer_begin(&wr, packed.data(), want.size(), OBSCTL_PROTO_MSG_SAMPLE,
                                  static_cast<uint16_t>(seed * 257));
        obsctl_proto_writer_sample(&wr, &d.dims, &d.s);
        Bytes& out = in_place ? packed : other;
        obsctl_proto_stuffer_t st;
        ASSERT_EQ(obsctl_proto_stuffer_begin(&st, &wr, out.data(), want.size()), OBSCTL_PROTO_OK);
        size_t len = 0;
        int calls = 1;
        while (!obsctl_proto_stuffer_run(&st, static_cast<uint8_t>(slice), &len)) ++calls;
        ASSERT_EQ(len, want.size()) << seed << " slice " << slice;
        EXPECT_EQ(Bytes(out.begin(), out.begin() + static_cast<long>(len)), want) << seed << " slice " << slice;
        for (size_t i = len; i < out.size(); ++i) ASSERT_EQ(out[i], in_place ? 0xA5 : 0x5A) << i;
        EXPECT_EQ(calls, static_cast<int>((want.size() - 4 + slice - 1) / slice));  // packed = wire - 4
      }
    }
  }
}

TEST(Protocol, StufferRefusesWhatEndWouldRefuse)
{
  Bytes packed(OBSCTL_PROTO_MAX_WIRE_BYTES);
  obsctl_proto_writer_t wr;
  obsctl_proto_stuffer_t st;
  obsctl_proto_writer_begin(&wr, packed.data(), packed.size(), OBSCTL_PROTO_MSG_ACK, 9);
  obsctl_proto_writer_u8(&wr, 1);
  obsctl_proto_writer_u16(&wr, 2);
  Bytes out(OBSCTL_PROTO_WIRE_BYTES(OBSCTL_PROTO_ACK_PAYLOAD_BYTES));
  EXPECT_EQ(obsctl_proto_stuffer_begin(&st, &wr, out.data(), out.size() - 1), OBSCTL_PROTO_ERR_OVERFLOW);
  EXPECT_EQ(obsctl_proto_stuffer_begin(&st, &wr, out.data(), out.size()), OBSCTL_PROTO_OK);
  EXPECT_EQ(obsctl_proto_stuffer_begin(&st, nullptr, out.data(), out.size()), OBSCTL_PROTO_ERR_ARG);
  Bytes small(6);
  obsctl_proto_writer_begin(&wr, small.data(), small.size(), OBSCTL_PROTO_MSG_ACK, 9);
  obsctl_proto_writer_u32(&wr, 1);  // does not fit: the writer's error is the stuffer's
  EXPECT_EQ(obsctl_proto_stuffer_begin(&st, &wr, out.data(), out.size()), OBSCTL_PROTO_ERR_OVERFLOW);
  obsctl_proto_dims_t bad{200, 1, 1};
  SampleData d(1, 1, 1, 3);
  obsctl_proto_writer_begin(&wr, packed.data(), packed.size(), OBSCTL_PROTO_MSG_SAMPLE, 9);
  obsctl_proto_writer_sample(&wr, &bad, &d.s);
  EXPECT_EQ(obsctl_proto_stuffer_begin(&st, &wr, out.data(), out.size()), OBSCTL_PROTO_ERR_ARG);
}

TEST(Protocol, WriterErrorsAreSticky)
{
  Bytes w(12);
  obsctl_proto_writer_t wr;
  obsctl_proto_writer_begin(&wr, w.data(), w.size(), OBSCTL_PROTO_MSG_ACK, 1);
  obsctl_proto_writer_u32(&wr, 1);
  obsctl_proto_writer_u32(&wr, 2);  // 3 + 8 + 2 + 2 > 12
  obsctl_proto_writer_u8(&wr, 3);   // would fit on its own; the error stays
  size_t len = 0;
  EXPECT_EQ(obsctl_proto_writer_end(&wr, &len), OBSCTL_PROTO_ERR_OVERFLOW);
  obsctl_proto_writer_begin(&wr, nullptr, 100, OBSCTL_PROTO_MSG_ACK, 1);
  EXPECT_EQ(obsctl_proto_writer_end(&wr, &len), OBSCTL_PROTO_ERR_ARG);
  for (size_t cap = 0; cap < 8; ++cap) {  // tiny buffers: no write out of bounds
    Bytes t(cap + 8, 0xA5);
    obsctl_proto_writer_begin(&wr, t.data(), cap, OBSCTL_PROTO_MSG_PING, 1);
    EXPECT_EQ(obsctl_proto_writer_end(&wr, &len), cap < 7 ? OBSCTL_PROTO_ERR_OVERFLOW : OBSCTL_PROTO_OK) << cap;
    for (size_t i = cap; i < t.size(); ++i) ASSERT_EQ(t[i], 0xA5);
  }
}

// The HIL encoders pack directly, as SAMPLE does; the writer gives the same bytes, and a
// short buffer is refused at every capacity.
TEST(Protocol, HilEncodersMatchTheWriterAndRefuseShortBuffers)
{
  HilData d(4, 1, 2, 77);
  Bytes direct = encode_with([&](uint8_t* b, size_t c, size_t* l) { return obsctl_proto_encode_hil_u(3, &d.dims, &d.hu, b, c, l); });
  Bytes viaWriter = encode_with([&](uint8_t* b, size_t c, size_t* l) {
    obsctl_proto_writer_t w;
    obsctl_proto_writer_begin(&w, b, c, OBSCTL_PROTO_MSG_HIL_U, 3);
    obsctl_proto_writer_u32(&w, d.hu.step);
    obsctl_proto_writer_f32_array(&w, d.hu.u, 1);
    obsctl_proto_writer_f32_array(&w, d.hu.xhat, 4);
    obsctl_proto_writer_u32(&w, d.hu.y_step);
    obsctl_proto_writer_u32(&w, d.hu.y_cycles);
    obsctl_proto_writer_u32(&w, d.hu.cycles);
    obsctl_proto_writer_u32(&w, d.hu.missed);
    return obsctl_proto_writer_end(&w, l);
  });
  EXPECT_EQ(direct, viaWriter);
  for (size_t cap = 0; cap < direct.size(); ++cap) {
    Bytes w(cap + 1);
    size_t len = 0;
    EXPECT_EQ(obsctl_proto_encode_hil_u(3, &d.dims, &d.hu, w.data(), cap, &len), OBSCTL_PROTO_ERR_OVERFLOW) << cap;
  }
  Bytes y = encode_with([&](uint8_t* b, size_t c, size_t* l) { return obsctl_proto_encode_hil_y(4, &d.dims, &d.hy, b, c, l); });
  Bytes w(y.size() - 1);
  size_t len = 0;
  EXPECT_EQ(obsctl_proto_encode_hil_y(4, &d.dims, &d.hy, w.data(), w.size(), &len), OBSCTL_PROTO_ERR_OVERFLOW);
}
