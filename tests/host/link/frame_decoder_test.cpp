#include "link/frame_decoder.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace obsctl::link {
namespace {

std::vector<std::uint8_t> wire(std::uint8_t type, std::uint16_t seq, const std::vector<std::uint8_t>& payload) {
  std::vector<std::uint8_t> w(OBSCTL_PROTO_MAX_WIRE_BYTES);
  std::size_t len = 0;
  EXPECT_EQ(obsctl_proto_encode(type, seq, payload.empty() ? nullptr : payload.data(), payload.size(), w.data(),
                                w.size(), &len),
            OBSCTL_PROTO_OK);
  w.resize(len);
  return w;
}

std::vector<Frame> feedAll(FrameDecoder& d, const std::vector<std::uint8_t>& bytes) {
  std::vector<Frame> out;
  std::uint64_t t = 0;
  for (std::uint8_t b : bytes)
    if (auto f = d.feed(b, ++t)) out.push_back(*f);
  return out;
}

TEST(FrameDecoder, DecodesFramesWithTheirDelimiterCycle) {
  FrameDecoder d;
  auto bytes = wire(OBSCTL_PROTO_MSG_ACK, 5, {0x02, 0x34, 0x12});
  const auto second = wire(OBSCTL_PROTO_MSG_SAMPLE, 6, {0x00, 0x00, 0xFF});
  const std::size_t firstLen = bytes.size();
  bytes.insert(bytes.end(), second.begin(), second.end());
  const auto frames = feedAll(d, bytes);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].type, OBSCTL_PROTO_MSG_ACK);
  EXPECT_EQ(frames[0].seq, 5u);
  EXPECT_EQ(frames[0].payload, (std::vector<std::uint8_t>{0x02, 0x34, 0x12}));
  EXPECT_EQ(frames[0].cycle, firstLen);
  EXPECT_EQ(frames[1].payload, (std::vector<std::uint8_t>{0x00, 0x00, 0xFF}));
  obsctl_proto_ack_t ack{};
  const obsctl_proto_frame_t v = frames[0].view();
  EXPECT_EQ(obsctl_proto_decode_ack(&v, &ack), OBSCTL_PROTO_OK);
  EXPECT_EQ(ack.cmd_seq, 0x1234u);
  EXPECT_EQ(d.stats().frames, 2u);
  EXPECT_EQ(d.stats().corrupt(), 0u);
  EXPECT_EQ(d.stats().seqGaps, 0u);
  EXPECT_EQ(d.stats().bytes, bytes.size());
}

TEST(FrameDecoder, CountsEachKindOfDamage) {
  FrameDecoder d;
  auto good = wire(OBSCTL_PROTO_MSG_PING, 1, {});
  auto badCrc = wire(OBSCTL_PROTO_MSG_PING, 2, {0x10, 0x20});
  badCrc[2] ^= 0x01;  // a data byte, not a COBS code byte
  std::vector<std::uint8_t> bytes = good;
  bytes.insert(bytes.end(), badCrc.begin(), badCrc.end());
  // Truncated block: code byte promises 5 data bytes, delimiter after 2.
  bytes.insert(bytes.end(), {0x06, 0x11, 0x22, 0x00});
  // Decodes to 2 bytes: shorter than header + CRC.
  bytes.insert(bytes.end(), {0x03, 0x11, 0x22, 0x00});
  // Longer than any frame.
  bytes.push_back(0xFF);
  for (int i = 0; i < 254 * 2; ++i) bytes.push_back(0x01 + static_cast<std::uint8_t>(i % 200));
  bytes.push_back(0x00);
  // Empty frames are flush bytes, not errors.
  bytes.insert(bytes.end(), {0x00, 0x00});
  const auto last = wire(OBSCTL_PROTO_MSG_PING, 3, {});
  bytes.insert(bytes.end(), last.begin(), last.end());

  const auto frames = feedAll(d, bytes);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(d.stats().crcErrors, 1u);
  EXPECT_EQ(d.stats().malformed, 1u);
  EXPECT_EQ(d.stats().shortFrames, 1u);
  EXPECT_EQ(d.stats().overlong, 1u);
  EXPECT_EQ(d.stats().corrupt(), 4u);
  EXPECT_EQ(d.stats().seqGaps, 1u);  // seq 2 never arrived intact
}

// A stream that never delimits a frame is corrupt as it arrives, one count per longest
// frame's worth of bytes, and its eventual delimiter does not count it again.
TEST(FrameDecoder, BytesWithoutDelimiterAreCorrupt) {
  FrameDecoder d;
  std::vector<std::uint8_t> bytes(10 * OBSCTL_PROTO_MAX_WIRE_BYTES + 7);
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<std::uint8_t>(1 + i % 255);
  EXPECT_TRUE(feedAll(d, bytes).empty());
  EXPECT_EQ(d.stats().overlong, 10u);
  EXPECT_EQ(d.stats().corrupt(), 10u);
  bytes = {0x00};
  const auto good = wire(OBSCTL_PROTO_MSG_PING, 1, {});
  bytes.insert(bytes.end(), good.begin(), good.end());
  EXPECT_EQ(feedAll(d, bytes).size(), 1u);
  EXPECT_EQ(d.stats().corrupt(), 10u);
  // A run of exactly the longest frame's encoding is not yet corrupt by length alone.
  FrameDecoder e;
  feedAll(e, std::vector<std::uint8_t>(OBSCTL_PROTO_MAX_WIRE_BYTES - 1, 0x01));
  EXPECT_EQ(e.stats().overlong, 0u);
}

TEST(FrameDecoder, SeqGapsWrapAndCanBeReset) {
  FrameDecoder d;
  std::vector<std::uint8_t> bytes;
  for (std::uint16_t s : {std::uint16_t{65534}, std::uint16_t{65535}, std::uint16_t{0}, std::uint16_t{3}}) {
    const auto w = wire(OBSCTL_PROTO_MSG_SAMPLE, s, {1});
    bytes.insert(bytes.end(), w.begin(), w.end());
  }
  feedAll(d, bytes);
  EXPECT_EQ(d.stats().seqGaps, 2u);
  d.resetSequence();
  feedAll(d, wire(OBSCTL_PROTO_MSG_SAMPLE, 100, {1}));
  EXPECT_EQ(d.stats().seqGaps, 2u);
}

TEST(FrameDecoder, ResyncSkipsThePartialFrame) {
  FrameDecoder d;
  const auto w = wire(OBSCTL_PROTO_MSG_PING, 9, {});
  std::vector<std::uint8_t> bytes(w.begin() + 2, w.end());  // joined mid-frame
  bytes.insert(bytes.end(), w.begin(), w.end());
  d.resync();
  const auto frames = feedAll(d, bytes);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].seq, 9u);
  EXPECT_EQ(d.stats().corrupt(), 0u);
}

}  // namespace
}  // namespace obsctl::link
