// The frame decoder against generated damage: every intact frame recovered, every damaged
// one rejected and counted, the counts derived from what the generator did.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <iostream>
#include <thread>

#include "frame_stream.hpp"
#include "obsctl_test_encoders.h"
#include "link/frame_link.hpp"
#include "serial/pseudo_terminal.hpp"
#include "serial/serial_port.hpp"
#include "link/frame_decoder.hpp"

namespace obsctl::link {
namespace {

using namespace obsctl::test;

void expectOutcome(const GeneratedStream& g, const std::vector<Frame>& got, const obsctl::link::FrameStats& stats) {
  ASSERT_EQ(got.size(), g.intactInOrder.size());
  for (std::size_t k = 0; k < got.size(); ++k) {
    const auto& want = g.frames[g.intactInOrder[k]];
    ASSERT_EQ(got[k].type, want.type) << "frame " << k;
    ASSERT_EQ(got[k].seq, want.seq) << "frame " << k;
    ASSERT_EQ(got[k].payload, want.payload) << "frame " << k;
  }
  EXPECT_EQ(stats.frames, g.intactInOrder.size());
  EXPECT_EQ(stats.corrupt(), g.rejectedUnits);
  EXPECT_EQ(stats.seqGaps, g.seqGaps);
  EXPECT_EQ(stats.bytes, g.bytes.size());
}

// The whole stream through one decoder, byte by byte, checked against the oracle.
std::vector<Frame> decodeAndCheck(const GeneratedStream& g) {
  FrameDecoder dec;
  dec.setSampleDims(obsctl::test::kStreamDims);
  std::vector<Frame> got;
  for (const std::uint8_t b : g.bytes)
    if (auto f = dec.feed(b)) got.push_back(*f);
  expectOutcome(g, got, dec.stats());
  return got;
}

TEST(FrameStream, CleanStreamIsRecoveredWhole) {
  const GeneratedStream g = generateStream(1, 3000, 0.0);
  ASSERT_GT(g.garbageRuns, 0u);  // the garbage between frames still has to be rejected
  const std::vector<Frame> got = decodeAndCheck(g);
  // Every frame is intact, but a garbage run that ends without a zero swallows the next
  // frame's bytes: those frames are lost, and say so in the gaps.
  EXPECT_GT(got.size(), 2900u);
}

class DamagedStream : public ::testing::TestWithParam<std::uint32_t> {};

TEST_P(DamagedStream, IntactFramesRecoveredDamagedOnesCounted) {
  const GeneratedStream g = generateStream(GetParam(), 20000, 0.3);
  // The generator did what it claims: each kind of damage about 1,200 times.
  for (int d = 1; d < static_cast<int>(Damage::count); ++d) EXPECT_GT(g.damaged[static_cast<std::size_t>(d)], 800u) << d;
  const std::vector<Frame> got = decodeAndCheck(g);
  std::cout << "seed " << GetParam() << ": " << g.frames.size() << " frames, " << g.intactInOrder.size()
            << " intact recovered, " << g.rejectedUnits << " damaged units rejected\n";
  // Sanity on the oracle: most undamaged frames survive, and thousands of units are bad.
  EXPECT_GT(g.intactInOrder.size(), 12000u);
  EXPECT_GT(g.rejectedUnits, 5000u);
}

// Three fixed seeds: deterministic, and not one lucky stream. OBSCTL_FRAME_STREAM_SEEDS=N
// replaces them with seeds 1..N, for a longer search (docs/serial.md).
std::vector<std::uint32_t> seeds() {
  const char* n = std::getenv("OBSCTL_FRAME_STREAM_SEEDS");
  if (!n) return {20261213u, 7u, 4242u};
  std::vector<std::uint32_t> s;
  for (std::uint32_t i = 1; i <= static_cast<std::uint32_t>(std::strtoul(n, nullptr, 10)); ++i) s.push_back(i);
  return s;
}
INSTANTIATE_TEST_SUITE_P(Seeds, DamagedStream, ::testing::ValuesIn(seeds()));

TEST(FrameStream, AZeroGainedOrLostAtTheEndPassesTheCrcButNotTheLengthCheck) {
  // Why the decoder checks lengths: with no final XOR, this CRC leaves its register at 0
  // after a frame and its CRC, and a trailing 0x00 keeps it there.
  const obsctl_proto_ack_t ack{OBSCTL_PROTO_MSG_START, 7};
  std::uint8_t w[OBSCTL_PROTO_MAX_WIRE_BYTES];
  std::size_t len = 0;
  ASSERT_EQ(obsctl_proto_encode_ack(1, &ack, w, sizeof w, &len), OBSCTL_PROTO_OK);
  std::vector<std::uint8_t> gained(w, w + len);
  gained.insert(gained.end() - 1, 0x01);  // a stray 0x01 code byte: one more decoded 0x00
  std::uint8_t buf[OBSCTL_PROTO_MAX_FRAME_BYTES];
  obsctl_proto_frame_t parsed{};
  ASSERT_EQ(obsctl_proto_decode_wire(gained.data(), gained.size(), buf, sizeof buf, &parsed), OBSCTL_PROTO_OK);
  EXPECT_EQ(parsed.payload_len, OBSCTL_PROTO_ACK_PAYLOAD_BYTES + 1);  // the CRC let it through
  FrameDecoder dec;
  for (const std::uint8_t b : gained) EXPECT_FALSE(dec.feed(b));
  EXPECT_EQ(dec.stats().badLength, 1u);
  EXPECT_EQ(dec.stats().frames, 0u);
}

TEST(FrameStream, SampleLengthsAreCheckedOnceTheDimsAreKnown) {
  const obsctl_proto_dims_t dims{4, 1, 2};
  const std::vector<std::uint8_t> right(OBSCTL_SAMPLE_PAYLOAD_BYTES(4, 1, 2), 1), wrong(right.size() + 1, 1);
  FrameDecoder dec;
  std::vector<Frame> early;
  for (const auto* p : {&right, &wrong})
    for (const std::uint8_t b : obsctl::link::encodeFrame(OBSCTL_PROTO_MSG_SAMPLE, 0, *p))
      if (auto f = dec.feed(b)) early.push_back(*f);
  ASSERT_EQ(early.size(), 2u);  // no dims yet: both pass
  dec.setSampleDims(dims);
  EXPECT_TRUE(dec.recheckLength(early[0]));
  EXPECT_FALSE(dec.recheckLength(early[1]));
  EXPECT_EQ(dec.stats().frames, 1u);
  EXPECT_EQ(dec.stats().badLength, 1u);
  for (const std::uint8_t b : obsctl::link::encodeFrame(OBSCTL_PROTO_MSG_SAMPLE, 1, wrong)) EXPECT_FALSE(dec.feed(b));
  EXPECT_EQ(dec.stats().badLength, 2u);
}

TEST(FrameStream, ResyncAfterGarbageAndPartialFrame) {
  // The attach case spelled out: half a frame, garbage without zeros, then good frames.
  const auto a = obsctl::link::encodeFrame(OBSCTL_PROTO_MSG_ACK, 10, {1, 0, 5});
  const auto b = obsctl::link::encodeFrame(OBSCTL_PROTO_MSG_ACK, 11, {2, 3, 4});
  const auto c = obsctl::link::encodeFrame(OBSCTL_PROTO_MSG_ACK, 12, {0, 0, 0});
  std::vector<std::uint8_t> s(a.begin() + 3, a.end());  // the tail of a frame
  s.insert(s.end(), {0x13, 0x11, 0xFF, 0x7E, 0x00});    // garbage, then a delimiter
  s.insert(s.end(), b.begin(), b.end());
  s.insert(s.end(), c.begin(), c.end());
  FrameDecoder dec;
  std::vector<std::uint16_t> seqs;
  for (const std::uint8_t x : s)
    if (auto f = dec.feed(x)) seqs.push_back(f->seq);
  EXPECT_EQ(seqs, (std::vector<std::uint16_t>{11, 12}));
  EXPECT_EQ(dec.stats().corrupt(), 2u);  // the tail, the garbage
}

TEST(FrameStream, ThroughASerialPort) {
  // The same kind of stream through a pty and FrameLink: the port must neither lose nor
  // alter a byte, whatever the read chunks are.
  const GeneratedStream g = generateStream(99, 4000, 0.3);
  obsctl::serial::PseudoTerminal pty;
  obsctl::serial::SerialPort port(pty.slavePath(), 1000000);
  obsctl::link::FrameLink link(port);
  link.setSampleDims(obsctl::test::kStreamDims);
  std::vector<Frame> got;
  std::size_t sent = 0;
  std::uint64_t received = 0;
  int idle = 0;
  while (received < g.bytes.size() && idle < 100) {
    sent += pty.writeSome(g.bytes.data() + sent, std::min<std::size_t>(g.bytes.size() - sent, 3001));
    const std::size_t n = link.receive(std::chrono::milliseconds(sent < g.bytes.size() ? 0 : 20),
                                       [&](const Frame& f) { got.push_back(f); });
    received += n;
    idle = n == 0 && sent == g.bytes.size() ? idle + 1 : 0;
  }
  expectOutcome(g, got, link.stats());
}

}  // namespace
}  // namespace obsctl::link
