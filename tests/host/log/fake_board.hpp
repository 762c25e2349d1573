// A stand-in for a board on the device side of a pty, for the logger's tests that need
// behaviour simavr's firmware never shows: silence, garbage, a corrupted frame. A thread
// answers PING (n = m = p = 1) and, if asked, the other commands with ACK; after START it
// streams a SAMPLE every millisecond with step += 10.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <mutex>
#include <map>
#include <set>
#include <thread>
#include <vector>

#include "obsctl_test_encoders.h"
#include "link/sample_formats.hpp"
#include "protocol/obsctl_protocol.h"
#include "serial/pseudo_terminal.hpp"
#include "link/frame_decoder.hpp"

namespace obsctl::test {

// What the fake board is: a float build of n = m = p = 1 whose PING reply carries a zero
// spec hash.
inline link::SampleFormats fakeBoardFormats() {
  return link::SampleFormats{"fake board", std::string(2 * OBSCTL_PROTO_SPEC_HASH_BYTES, '0'),
                            std::vector<std::uint8_t>(4, OBSCTL_PROTO_FORMAT_FLOAT32)};
}

struct FakeBoardBehaviour {
  bool answerPing = true;
  bool answerCommands = true;
  std::vector<std::uint8_t> preamble;  // written just before the first reply: what a port opened mid-stream sees
  std::set<std::uint32_t> corruptSteps;  // these samples go out with one payload bit flipped
  std::uint32_t stopAfterSamples = 0;    // 0: stream until destroyed
  std::uint8_t version = OBSCTL_PROTO_VERSION;  // announced in the PING reply
  std::map<std::uint8_t, std::uint8_t> nak;     // command type -> NAK reason it is refused with
};

class FakeBoard {
 public:
  explicit FakeBoard(FakeBoardBehaviour b) : behaviour_(std::move(b)), thread_([this] { loop(); }) {}
  ~FakeBoard() {
    done_ = true;
    thread_.join();
  }
  const std::string& path() const { return pty_.slavePath(); }
  // Steps of the samples sent intact, and of those sent corrupted.
  std::vector<std::uint32_t> sentIntact() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return intact_;
  }

 private:
  void write(const std::vector<std::uint8_t>& bytes) {
    std::size_t sent = 0;
    while (sent < bytes.size() && !done_) {
      sent += pty_.writeSome(bytes.data() + sent, bytes.size() - sent);
      if (sent < bytes.size()) std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  }
  void reply(const link::Frame& cmd) {
    if (!preambleSent_) {
      write(behaviour_.preamble);
      preambleSent_ = true;
    }
    std::uint8_t wire[OBSCTL_PROTO_MAX_WIRE_BYTES];
    std::size_t len = 0;
    if (cmd.type == OBSCTL_PROTO_MSG_PING) {
      if (!behaviour_.answerPing) return;
      obsctl_proto_ping_reply_t r{};
      r.cmd_seq = cmd.seq;
      r.version = behaviour_.version;
      r.n = r.m = r.p = 1;
      obsctl_proto_encode_ping_reply(replySeq_++, &r, wire, sizeof wire, &len);
    } else {
      if (!behaviour_.answerCommands) return;
      if (const auto refused = behaviour_.nak.find(cmd.type); refused != behaviour_.nak.end()) {
        const obsctl_proto_nak_t n{cmd.type, cmd.seq, refused->second};
        obsctl_proto_encode_nak(replySeq_++, &n, wire, sizeof wire, &len);
        write(std::vector<std::uint8_t>(wire, wire + len));
        return;
      }
      if (cmd.type == OBSCTL_PROTO_MSG_START) streaming_ = true;
      if (cmd.type == OBSCTL_PROTO_MSG_STOP) streaming_ = false;
      const obsctl_proto_ack_t a{cmd.type, cmd.seq};
      obsctl_proto_encode_ack(replySeq_++, &a, wire, sizeof wire, &len);
    }
    write(std::vector<std::uint8_t>(wire, wire + len));
  }
  void sample() {
    const obsctl_proto_dims_t dims{1, 1, 1};
    // A float build's SAMPLE: the words are the floats' bits (kFakeBoardFormats).
    const float xf = static_cast<float>(step_) * 0.5f, uf = -xf;
    std::uint32_t x = 0, u = 0;
    std::memcpy(&x, &xf, sizeof x);
    std::memcpy(&u, &uf, sizeof u);
    std::uint32_t xhat = x, y = x;
    obsctl_proto_sample_t s{};
    s.step = step_;
    s.x = &x;
    s.xhat = &xhat;
    s.u = &u;
    s.y = &y;
    s.cycles = 1000;
    std::uint8_t wire[OBSCTL_PROTO_MAX_WIRE_BYTES];
    std::size_t len = 0;
    obsctl_proto_encode_sample(seq_++, &dims, &s, wire, sizeof wire, &len);
    if (behaviour_.corruptSteps.count(step_)) {
      wire[len - 4] ^= 0x10;  // a data byte near the end; still not a zero (0x10 is set or cleared)
      if (wire[len - 4] == 0) wire[len - 4] = 0x55;
    } else {
      std::lock_guard<std::mutex> lock(mutex_);
      intact_.push_back(step_);
    }
    write(std::vector<std::uint8_t>(wire, wire + len));
    step_ += 10;
    ++samples_;
  }
  void loop() {
    link::FrameDecoder decoder;
    std::uint8_t buf[256];
    auto next = std::chrono::steady_clock::now();
    while (!done_) {
      const std::size_t n = pty_.read(buf, sizeof buf, std::chrono::microseconds(500));
      for (std::size_t i = 0; i < n; ++i)
        if (auto f = decoder.feed(buf[i])) reply(*f);
      const bool more = behaviour_.stopAfterSamples == 0 || samples_ < behaviour_.stopAfterSamples;
      if (streaming_ && more && std::chrono::steady_clock::now() >= next) {
        sample();
        next += std::chrono::milliseconds(1);
      } else if (!streaming_) {
        next = std::chrono::steady_clock::now();
      }
    }
  }

  FakeBoardBehaviour behaviour_;
  serial::PseudoTerminal pty_;
  std::atomic<bool> done_{false};
  bool streaming_ = false;
  bool preambleSent_ = false;
  std::uint16_t seq_ = 0;       // the stream's sequence (samples)
  std::uint16_t replySeq_ = 0;  // the replies' (protocol: seq)
  std::uint32_t step_ = 0;
  std::uint32_t samples_ = 0;
  mutable std::mutex mutex_;
  std::vector<std::uint32_t> intact_;
  std::thread thread_;  // last: starts once everything above exists
};

}  // namespace obsctl::test
