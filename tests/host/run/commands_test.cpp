#include <gtest/gtest.h>

#include <cstring>

#include "protocol/obsctl_protocol.h"
#include "obsctl_test_encoders.h"
#include "link/commands.hpp"
#include "run/pins_csv.hpp"
#include "link/sample_rows.hpp"
#include "spec/input_error.hpp"

namespace obsctl::run {
namespace {

TEST(Commands, NamesAndArguments) {
  EXPECT_EQ(link::parseCommand("start").type, OBSCTL_PROTO_MSG_START);
  EXPECT_EQ(link::parseCommand("STOP").type, OBSCTL_PROTO_MSG_STOP);
  EXPECT_EQ(link::parseCommand("reset").type, OBSCTL_PROTO_MSG_RESET);
  EXPECT_EQ(link::parseCommand("ping").type, OBSCTL_PROTO_MSG_PING);
  EXPECT_EQ(link::parseCommand("status").type, OBSCTL_PROTO_MSG_STATUS);
  const link::Command s = link::parseCommand("scenario=2");
  EXPECT_EQ(s.type, OBSCTL_PROTO_MSG_SET_SCENARIO);
  EXPECT_EQ(s.payload, std::vector<std::uint8_t>{2});
  EXPECT_EQ(link::parseCommand("scenario=sweep").payload, std::vector<std::uint8_t>{3});
  const link::Command d = link::parseCommand("decimation=300");
  EXPECT_EQ(d.type, OBSCTL_PROTO_MSG_SET_DECIMATION);
  EXPECT_EQ(d.payload, (std::vector<std::uint8_t>{44, 1}));
  for (const char* bad : {"go", "start=1", "scenario=loud", "decimation=-1", "decimation=70000", "decimation=",
                          "decimation=0", "decimation=99999999999999999999999", "scenario=99999999999999999999"})
    EXPECT_THROW(link::parseCommand(bad), InputError) << bad;
}

link::Frame frameOf(std::uint8_t type, const std::vector<std::uint8_t>& payload) {
  link::Frame f;
  f.type = type;
  f.seq = 9;
  f.payload = payload;
  return f;
}

TEST(Commands, RepliesAreDescribed) {
  EXPECT_EQ(link::describeReply(frameOf(OBSCTL_PROTO_MSG_ACK, {2, 5, 0})), "ACK");
  EXPECT_EQ(link::answeredSeq(frameOf(OBSCTL_PROTO_MSG_ACK, {2, 5, 1})), 261);
  EXPECT_EQ(link::describeReply(frameOf(OBSCTL_PROTO_MSG_NAK, {5, 1, 0, OBSCTL_PROTO_NAK_BAD_ARGUMENT})), "NAK BAD_ARGUMENT");
}

// cmd_seq, version, n, m, p, then the 32-byte spec hash.
link::Frame pingReply(std::uint8_t version) {
  std::vector<std::uint8_t> payload{9, 0, version, 4, 1, 2};
  payload.resize(payload.size() + 32, 0xAB);
  return frameOf(OBSCTL_PROTO_MSG_PING_REPLY, payload);
}

TEST(Commands, PingReplyOfAnotherProtocolVersionIsRefused) {
  EXPECT_NO_THROW(link::requireProtocolVersion(pingReply(OBSCTL_PROTO_VERSION), "fw.elf"));
  for (const unsigned other : {0u, OBSCTL_PROTO_VERSION + 1u, 255u}) {
    try {
      link::requireProtocolVersion(pingReply(static_cast<std::uint8_t>(other)), "fw.elf");
      ADD_FAILURE() << "version " << other << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("protocol version " + std::to_string(other)), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(link::requireProtocolVersion(frameOf(OBSCTL_PROTO_MSG_ACK, {2, 5, 0}), "fw.elf"), InputError);
}

TEST(SampleRows, CountersAreExtendedAcrossWrapsAndWordsConvertedWithTheirFormats) {
  const obsctl_proto_dims_t dims{1, 1, 1};
  // A fixed-point x and xhat (30 fractional bits), a fixed u (29), a float32 y.
  link::SampleFormats formats{"test", std::string(64, '0'), {30, 30, 29, OBSCTL_PROTO_FORMAT_FLOAT32}};
  link::SampleRows rows(dims, 1000.0, formats);
  const std::uint16_t overruns[] = {65534, 65535, 1};
  for (int i = 0; i < 3; ++i) {
    const float third = 1.0f / 3.0f;
    std::uint32_t x = 0x20000000u, xh = 0xE0000000u, u = 0x08000000u, y = 0;
    std::memcpy(&y, &third, sizeof y);
    obsctl_proto_sample_t s{static_cast<std::uint32_t>(10 * i), &x, &xh, &u, &y, 1234, overruns[i], 0};
    std::uint8_t wire[OBSCTL_PROTO_MAX_WIRE_BYTES];
    std::size_t len = 0;
    ASSERT_EQ(obsctl_proto_encode_sample(static_cast<std::uint16_t>(65535 + i), &dims, &s, wire, sizeof wire, &len),
              OBSCTL_PROTO_OK);
    std::uint8_t buf[OBSCTL_PROTO_MAX_FRAME_BYTES];
    obsctl_proto_frame_t view{};
    ASSERT_EQ(obsctl_proto_decode_wire(wire, len, buf, sizeof buf, &view), OBSCTL_PROTO_OK);
    link::Frame f;
    f.type = view.type;
    f.seq = view.seq;
    f.payload.assign(view.payload, view.payload + view.payload_len);
    rows.add(f);
  }
  const auto& t = rows.trajectory().samples;
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[0].overruns, 65534u);
  EXPECT_EQ(t[2].overruns, 65537u);
  EXPECT_EQ(t[2].seq, 65537u);
  EXPECT_EQ(t[1].t, 0.01);
  EXPECT_EQ(t[1].x[0], 0.5);      // 2^29 / 2^30
  EXPECT_EQ(t[1].xhat[0], -0.5);  // -2^29 / 2^30
  EXPECT_EQ(t[1].u[0], 0.25);     // 2^27 / 2^29
  EXPECT_EQ(t[1].y[0], static_cast<double>(1.0f / 3.0f));
}

TEST(SampleRows, FormatsOfAnotherShapeAreRefused) {
  EXPECT_THROW(link::SampleRows({1, 1, 1}, 1000.0, link::SampleFormats{"test", "", {30, 30, 29}}), std::invalid_argument);
}

TEST(PinsCsv, DutyMapsBackToTheSignal) {
  const PwmChannel c{"D6", "x1", -1.0, 1.0};
  EXPECT_EQ(signalFromDuty(c, 0.0), -1.0);
  EXPECT_EQ(signalFromDuty(c, 1.0), 1.0);         // OCR 255: 256 of 256 counts high
  EXPECT_EQ(signalFromDuty(c, 128.0 / 256), 127.0 / 255 * 2 - 1);
}

}  // namespace
}  // namespace obsctl::run
