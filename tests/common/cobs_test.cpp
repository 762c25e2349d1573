// COBS one-shot encode/decode, the streaming encoder and the incremental
// decoder.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include "protocol/obsctl_cobs.h"

namespace {

using Bytes = std::vector<uint8_t>;

// Guard bytes after the capacity catch writes past it.
constexpr uint8_t kGuard = 0xA5;
constexpr size_t kGuardBytes = 16;

// What a one-shot coder returned, and its output when it succeeded.
struct Coded {
  uint8_t rc;
  Bytes out;
};

using Coder = uint8_t (*)(const uint8_t*, size_t, uint8_t*, size_t, size_t*);

Coded run(Coder coder, const Bytes& in, size_t cap)
{
  Bytes buf(cap + kGuardBytes, kGuard);
  size_t len = 12345;
  uint8_t rc = coder(in.data(), in.size(), buf.data(), cap, &len);
  for (size_t i = cap; i < buf.size(); ++i) EXPECT_EQ(buf[i], kGuard) << "write past cap at " << i;
  if (rc != OBSCTL_COBS_OK) return {rc, {}};
  return {rc, Bytes(buf.begin(), buf.begin() + static_cast<long>(len))};
}

Coded encode(const Bytes& in, size_t cap)
{
  Coded e = run(obsctl_cobs_encode, in, cap);
  EXPECT_LE(e.out.size(), cap);
  return e;
}

Bytes encode(const Bytes& in)
{
  Coded e = encode(in, OBSCTL_COBS_MAX_ENCODED_BYTES(in.size()));
  EXPECT_EQ(e.rc, OBSCTL_COBS_OK);
  return e.out;
}

Coded decode(const Bytes& in, size_t cap) { return run(obsctl_cobs_decode, in, cap); }

Bytes range(uint8_t first, size_t n)
{
  Bytes b(n);
  for (size_t i = 0; i < n; ++i) b[i] = static_cast<uint8_t>(first + i);
  return b;
}

Bytes cat(std::initializer_list<Bytes> parts)
{
  Bytes r;
  for (const Bytes& p : parts) r.insert(r.end(), p.begin(), p.end());
  return r;
}

Bytes random_bytes(std::mt19937& rng, size_t n, int zero_percent)
{
  Bytes b(n);
  for (auto& x : b) {
    x = (static_cast<int>(rng() % 100) < zero_percent) ? 0 : static_cast<uint8_t>(1 + rng() % 255);
  }
  return b;
}

void expect_round_trip(const Bytes& in)
{
  Bytes enc = encode(in);
  EXPECT_EQ(std::count(enc.begin(), enc.end(), 0), 0) << "encoded data holds a zero";
  EXPECT_LE(enc.size(), OBSCTL_COBS_MAX_ENCODED_BYTES(in.size()));
  if (std::count(in.begin(), in.end(), 0) == 0) {
    EXPECT_EQ(enc.size(), OBSCTL_COBS_MAX_ENCODED_BYTES(in.size())) << "bound not tight";
  }
  Coded d = decode(enc, in.size());  // exactly enough room
  ASSERT_EQ(d.rc, OBSCTL_COBS_OK) << "len " << in.size();
  EXPECT_EQ(d.out, in);
}

}  // namespace

// Reference vectors (the examples of the COBS literature, incl. Wikipedia's).
TEST(Cobs, KnownVectors)
{
  struct V { Bytes in, out; };
  const V vs[] = {
      {{}, {0x01}},
      {{0x00}, {0x01, 0x01}},
      {{0x00, 0x00}, {0x01, 0x01, 0x01}},
      {{0x00, 0x11, 0x00}, {0x01, 0x02, 0x11, 0x01}},
      {{0x11, 0x22, 0x00, 0x33}, {0x03, 0x11, 0x22, 0x02, 0x33}},
      {{0x11, 0x22, 0x33, 0x44}, {0x05, 0x11, 0x22, 0x33, 0x44}},
      {{0x11, 0x00, 0x00, 0x00}, {0x02, 0x11, 0x01, 0x01, 0x01}},
      {range(0x01, 254), cat({{0xFF}, range(0x01, 254)})},
      {cat({{0x00}, range(0x01, 254)}), cat({{0x01, 0xFF}, range(0x01, 254)})},
      {range(0x01, 255), cat({{0xFF}, range(0x01, 254), {0x02, 0xFF}})},
      {cat({range(0x02, 254), {0x00}}), cat({{0xFF}, range(0x02, 254), {0x01, 0x01}})},
      {cat({range(0x03, 253), {0x00, 0x01}}), cat({{0xFE}, range(0x03, 253), {0x02, 0x01}})},
  };
  for (const V& v : vs) {
    EXPECT_EQ(encode(v.in), v.out) << "input length " << v.in.size();
    Coded d = decode(v.out, v.in.size() + 1);
    EXPECT_EQ(d.rc, OBSCTL_COBS_OK);
    EXPECT_EQ(d.out, v.in);
  }
}

TEST(Cobs, RoundTripEdgeCases)
{
  expect_round_trip({});
  expect_round_trip({0x00});
  for (size_t n : {2u, 3u, 253u, 254u, 255u, 600u}) expect_round_trip(Bytes(n, 0x00));
  expect_round_trip({0x42});
  for (size_t n : {1u, 252u, 253u, 254u, 255u, 256u, 507u, 508u, 509u, 1000u}) {
    expect_round_trip(Bytes(n, 0xFF));
    expect_round_trip(range(1, n));  // wraps through 0 for n > 255: mixes in zeros
    // Non-zero runs of n, framed by zeros on either side.
    expect_round_trip(cat({{0x00}, Bytes(n, 0x7E), {0x00}}));
    expect_round_trip(cat({Bytes(n, 0x7E), {0x00}, Bytes(n, 0x7F)}));
  }
}

TEST(Cobs, RoundTripRandom)
{
  std::mt19937 rng(42);
  for (int t = 0; t < 3000; ++t) {
    size_t n = rng() % 1100;
    int zeros = std::vector<int>{0, 1, 10, 50, 100}[t % 5];
    expect_round_trip(random_bytes(rng, n, zeros));
  }
}

TEST(Cobs, EncodeOverflowAtEveryShortCapacity)
{
  std::mt19937 rng(7);
  for (const Bytes& in : {Bytes{}, Bytes{0}, range(1, 254), range(1, 300), random_bytes(rng, 200, 10)}) {
    size_t need = OBSCTL_COBS_MAX_ENCODED_BYTES(in.size());
    for (size_t cap = 0; cap < need; ++cap) {
      EXPECT_EQ(encode(in, cap).rc, OBSCTL_COBS_ERR_OVERFLOW) << "len " << in.size() << " cap " << cap;
    }
    EXPECT_EQ(encode(in, need).rc, OBSCTL_COBS_OK);
  }
}

TEST(Cobs, DecodeOverflowAtEveryShortCapacity)
{
  std::mt19937 rng(8);
  for (const Bytes& in : {Bytes{0}, range(1, 254), range(1, 300), random_bytes(rng, 200, 10)}) {
    Bytes enc = encode(in);
    for (size_t cap = 0; cap < in.size(); ++cap) {
      EXPECT_EQ(decode(enc, cap).rc, OBSCTL_COBS_ERR_OVERFLOW) << "len " << in.size() << " cap " << cap;
    }
  }
}

TEST(Cobs, DecodeRejectsMalformed)
{
  const size_t cap = 64;
  EXPECT_EQ(decode({}, cap).rc, OBSCTL_COBS_ERR_TRUNCATED);
  EXPECT_EQ(decode({0x00}, cap).rc, OBSCTL_COBS_ERR_ZERO_BYTE);           // zero code
  EXPECT_EQ(decode({0x03, 0x11, 0x00}, cap).rc, OBSCTL_COBS_ERR_ZERO_BYTE);  // zero data
  EXPECT_EQ(decode({0x02, 0x11, 0x00}, cap).rc, OBSCTL_COBS_ERR_ZERO_BYTE);  // zero as next code
  EXPECT_EQ(decode({0x02}, cap).rc, OBSCTL_COBS_ERR_TRUNCATED);
  EXPECT_EQ(decode({0x05, 0x11, 0x22, 0x33}, cap).rc, OBSCTL_COBS_ERR_TRUNCATED);
  EXPECT_EQ(decode({0x02, 0x11, 0x03, 0x22}, cap).rc, OBSCTL_COBS_ERR_TRUNCATED);
  EXPECT_EQ(decode(cat({{0xFF}, range(1, 253)}), 300).rc, OBSCTL_COBS_ERR_TRUNCATED);

  size_t len = 0;
  uint8_t out[4];
  const uint8_t one[] = {0x01};
  EXPECT_EQ(obsctl_cobs_decode(nullptr, 1, out, sizeof out, &len), OBSCTL_COBS_ERR_ARG);
  EXPECT_EQ(obsctl_cobs_decode(one, 1, nullptr, 4, &len), OBSCTL_COBS_ERR_ARG);
  EXPECT_EQ(obsctl_cobs_decode(one, 1, nullptr, 0, &len), OBSCTL_COBS_OK);
  EXPECT_EQ(len, 0u);
  EXPECT_EQ(obsctl_cobs_encode(nullptr, 1, out, sizeof out, &len), OBSCTL_COBS_ERR_ARG);
  EXPECT_EQ(obsctl_cobs_encode(one, 1, nullptr, 4, &len), OBSCTL_COBS_ERR_ARG);
}

// Other encoders write a redundant 0x01 after a final 254-byte block.
TEST(Cobs, DecodeAcceptsNonMinimalFinalBlock)
{
  Coded d = decode(cat({{0xFF}, range(1, 254), {0x01}}), 300);
  ASSERT_EQ(d.rc, OBSCTL_COBS_OK);
  EXPECT_EQ(d.out, range(1, 254));
}

// The framing layer builds a frame at buf + 1 and stuffs it into buf.
TEST(Cobs, EncodeInPlaceFromTheEndOfTheBuffer)
{
  std::mt19937 rng(3);
  for (int t = 0; t < 2000; ++t) {
    Bytes in = random_bytes(rng, rng() % 1100, std::vector<int>{0, 1, 10, 60}[t % 4]);
    size_t cap = OBSCTL_COBS_MAX_ENCODED_BYTES(in.size());
    size_t off = cap - in.size();
    ASSERT_EQ(off, in.size() <= 254 ? 1u : (in.size() + 253) / 254);
    Bytes buf(cap);
    std::copy(in.begin(), in.end(), buf.begin() + static_cast<long>(off));
    size_t len = 0;
    ASSERT_EQ(obsctl_cobs_encode(buf.data() + off, in.size(), buf.data(), cap, &len), OBSCTL_COBS_OK);
    buf.resize(len);
    EXPECT_EQ(buf, encode(in)) << "len " << in.size();
  }
}

TEST(Cobs, DecodeInPlace)
{
  std::mt19937 rng(4);
  for (int t = 0; t < 1000; ++t) {
    Bytes in = random_bytes(rng, rng() % 700, t % 2 ? 0 : 10);
    Bytes buf = encode(in);
    size_t len = 0;
    ASSERT_EQ(obsctl_cobs_decode(buf.data(), buf.size(), buf.data(), buf.size(), &len), OBSCTL_COBS_OK);
    buf.resize(len);
    EXPECT_EQ(buf, in);
  }
}

// ---- incremental decoder ---------------------------------------------------

namespace {

struct Event {
  uint8_t kind;
  Bytes frame;
  bool operator==(const Event& o) const { return kind == o.kind && frame == o.frame; }
};

std::ostream& operator<<(std::ostream& os, const Event& e)
{
  return os << "event " << int(e.kind) << " len " << e.frame.size();
}

class Decoder {
 public:
  explicit Decoder(size_t cap) : buf_(cap) { obsctl_cobs_decoder_init(&dec_, buf_.data(), cap); }

  std::vector<Event> feed(const Bytes& in)
  {
    std::vector<Event> ev;
    for (uint8_t b : in) {
      uint8_t k = obsctl_cobs_decoder_feed(&dec_, b);
      if (k == OBSCTL_COBS_DEC_FRAME) {
        ev.push_back({k, Bytes(buf_.begin(), buf_.begin() + static_cast<long>(dec_.len))});
      } else if (k != OBSCTL_COBS_DEC_NONE) {
        ev.push_back({k, {}});
      }
    }
    return ev;
  }

  obsctl_cobs_decoder_t& raw() { return dec_; }

 private:
  Bytes buf_;
  obsctl_cobs_decoder_t dec_;
};

Bytes wire(const Bytes& frame) { return cat({encode(frame), {0x00}}); }

Event frame(const Bytes& f) { return {OBSCTL_COBS_DEC_FRAME, f}; }
const Event kOverlong{OBSCTL_COBS_DEC_OVERLONG, {}};
const Event kMalformed{OBSCTL_COBS_DEC_MALFORMED, {}};

}  // namespace

TEST(CobsDecoder, BackToBackFrames)
{
  std::mt19937 rng(11);
  std::vector<Bytes> frames = {{}, {0x00}, Bytes(5, 0), range(1, 254), range(1, 255), range(0, 300)};
  for (int i = 0; i < 200; ++i) frames.push_back(random_bytes(rng, 1 + rng() % 300, 5));
  Bytes stream;
  std::vector<Event> want;
  for (const Bytes& f : frames) {
    stream = cat({stream, wire(f)});
    want.push_back(frame(f));
  }
  Decoder d(300);
  EXPECT_EQ(d.feed(stream), want);
  EXPECT_EQ(d.raw().frames, frames.size());
  EXPECT_EQ(d.raw().overlong, 0u);
  EXPECT_EQ(d.raw().malformed, 0u);
}

TEST(CobsDecoder, EmptyFramesAreIgnored)
{
  Decoder d(16);
  EXPECT_TRUE(d.feed({0x00, 0x00, 0x00}).empty());
  EXPECT_EQ(d.feed(cat({{0x00, 0x00}, wire({1, 2}), {0x00, 0x00}, wire({3})})),
            (std::vector<Event>{frame({1, 2}), frame({3})}));
  EXPECT_EQ(d.raw().frames, 2u);
}

TEST(CobsDecoder, TruncatedFrameIsMalformedAndNextFrameSurvives)
{
  Bytes good = {0x10, 0x00, 0x20, 0x30};
  Bytes w = wire(range(1, 40));
  // Cut inside the block: the receiver sees the next frame's delimiter early.
  Bytes cut(w.begin(), w.begin() + 20);
  Decoder d(64);
  EXPECT_EQ(d.feed(cat({cut, {0x00}, wire(good)})), (std::vector<Event>{kMalformed, frame(good)}));
  EXPECT_EQ(d.raw().malformed, 1u);
  EXPECT_EQ(d.raw().frames, 1u);
}

// A cut right after a complete block decodes as a shorter frame: COBS cannot
// know; the CRC of the frame layer rejects it.
TEST(CobsDecoder, TruncationAtBlockBoundaryYieldsShortFrame)
{
  Bytes f = {0x11, 0x22, 0x00, 0x33, 0x44};  // 03 11 22 03 33 44
  Bytes w = encode(f);
  Decoder d(64);
  EXPECT_EQ(d.feed({w[0], w[1], w[2], 0x00}), (std::vector<Event>{frame({0x11, 0x22})}));
}

TEST(CobsDecoder, OverlongFrameIsCountedAndSkipped)
{
  const size_t cap = 32;
  Decoder d(cap);
  std::vector<Event> ev = d.feed(cat({wire(range(1, cap + 1)), wire(range(1, cap)), wire(Bytes(cap + 1, 0)),
                                      wire(Bytes(cap, 0)), wire(cat({range(1, cap), {0x00}}))}));
  EXPECT_EQ(ev, (std::vector<Event>{kOverlong, frame(range(1, cap)), kOverlong, frame(Bytes(cap, 0)), kOverlong}));
  EXPECT_EQ(d.raw().overlong, 3u);
  EXPECT_EQ(d.raw().frames, 2u);
}

TEST(CobsDecoder, GarbageThenResynchronises)
{
  std::mt19937 rng(5);
  for (int t = 0; t < 200; ++t) {
    Bytes garbage = random_bytes(rng, 1 + rng() % 400, 0);
    std::vector<Bytes> frames;
    Bytes stream = cat({garbage, {0x00}});
    for (int i = 0; i < 3; ++i) {
      frames.push_back(random_bytes(rng, rng() % 60, 10));
      stream = cat({stream, wire(frames.back())});
    }
    Decoder d(64);
    std::vector<Event> ev = d.feed(stream);
    ASSERT_EQ(ev.size(), 4u);
    // Whatever the garbage made (frame, overlong, malformed), it is one event.
    EXPECT_EQ(std::vector<Event>(ev.begin() + 1, ev.end()),
              (std::vector<Event>{frame(frames[0]), frame(frames[1]), frame(frames[2])}));
    EXPECT_EQ(d.raw().frames + d.raw().overlong + d.raw().malformed, 4u);
  }
}

TEST(CobsDecoder, ResyncSkipsSilentlyToNextDelimiter)
{
  Decoder d(64);
  EXPECT_TRUE(d.feed({0x05, 0x11}).empty());  // half a frame, then we lose track
  obsctl_cobs_decoder_resync(&d.raw());
  EXPECT_EQ(d.feed(cat({{0x22, 0x01, 0x09, 0x00}, wire({7, 0, 7})})), (std::vector<Event>{frame({7, 0, 7})}));
  EXPECT_EQ(d.raw().malformed, 0u);
  EXPECT_EQ(d.raw().overlong, 0u);
}

// Differential check against the one-shot decoder on arbitrary non-zero input
// (the buffer is big enough that overflow, tested above, cannot happen).
TEST(CobsDecoder, AgreesWithOneShotDecode)
{
  std::mt19937 rng(77);
  Decoder d(200);
  int complete = 0;
  for (int t = 0; t < 5000; ++t) {
    Bytes in;
    if (t % 2) {
      in = random_bytes(rng, 1 + rng() % 150, 0);
    } else {
      // Valid encodings with a few bytes replaced: mostly complete frames.
      in = encode(random_bytes(rng, rng() % 140, 10));
      for (size_t k = rng() % 3; k > 0; --k) in[rng() % in.size()] = static_cast<uint8_t>(1 + rng() % 255);
    }
    Coded ref = decode(in, 200);
    std::vector<Event> ev = d.feed(cat({in, {0x00}}));
    ASSERT_EQ(ev.size(), 1u);
    if (ref.rc == OBSCTL_COBS_OK) {
      EXPECT_EQ(ev[0], frame(ref.out));
      ++complete;
    } else {
      ASSERT_EQ(ref.rc, OBSCTL_COBS_ERR_TRUNCATED);
      EXPECT_EQ(ev[0], kMalformed);
    }
  }
  EXPECT_GT(complete, 1000);
}

TEST(CobsDecoder, FeedBufStopsAtEachEvent)
{
  Bytes stream = cat({wire({1}), {0x00}, wire({2, 0}), {0x03}});
  Decoder d(8);
  size_t used = 0;
  size_t off = 0;
  std::vector<Bytes> got;
  for (;;) {
    uint8_t ev = obsctl_cobs_decoder_feed_buf(&d.raw(), stream.data() + off, stream.size() - off, &used);
    off += used;
    if (ev == OBSCTL_COBS_DEC_NONE) break;
    ASSERT_EQ(ev, OBSCTL_COBS_DEC_FRAME);
    got.emplace_back(d.raw().buf, d.raw().buf + d.raw().len);
  }
  EXPECT_EQ(off, stream.size());
  EXPECT_EQ(got, (std::vector<Bytes>{{1}, {2, 0}}));
}
