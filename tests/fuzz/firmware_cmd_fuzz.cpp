// The firmware's command handler, compiled for the host (firmware_host/fw_host.h), on any
// received byte stream. Each frame the COBS decoder ends (a delimiter after data) must get
// exactly one reply, the next in the firmware's seq, and the one the protocol
// (common/protocol/obsctl_protocol.h, docs/serial.md) prescribes for it: worked out here
// from the frame on its own, not by the firmware's code path. The state a command sets
// must then be what the firmware holds and what its STATUS_REPLY says.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "firmware_host/fw_host.h"
#include "fuzz_check.hpp"
#include "protocol/obsctl_protocol.h"
#include "link/frame_decoder.hpp"

namespace {

struct Expected {
  std::uint8_t type;  // the reply's
  std::uint8_t cmdType = 0;
  std::uint16_t cmdSeq = 0;
  std::uint8_t reason = 0;  // a NAK's
};

// The COBS bytes between two delimiters decoded in full, here rather than by the
// firmware's decoder: the data and implied zeros, and whether the last block was cut short.
struct Unstuffed {
  std::vector<std::uint8_t> bytes;
  bool truncated = false;
};

Unstuffed unstuff(const std::vector<std::uint8_t>& wire) {
  Unstuffed out;
  std::size_t i = 0;
  while (i < wire.size()) {
    const std::uint8_t code = wire[i++];
    std::size_t run = code - 1u;
    if (run > wire.size() - i) {
      out.truncated = true;
      run = wire.size() - i;
    }
    out.bytes.insert(out.bytes.end(), wire.begin() + static_cast<std::ptrdiff_t>(i),
                     wire.begin() + static_cast<std::ptrdiff_t>(i + run));
    i += run;
    if (code != 0xFFu && i < wire.size()) out.bytes.push_back(0);
  }
  return out;
}

std::uint16_t u16(const std::uint8_t* p) { return static_cast<std::uint16_t>(p[0] | (p[1] << 8)); }

// What the firmware must answer to a decoded (unstuffed) frame, and the state it must end
// in, from the protocol alone.
Expected expectedReply(const std::vector<std::uint8_t>& frame, fw_host_state_t& state) {
  const std::uint8_t type = frame.empty() ? 0 : frame[0];
  const std::uint16_t seq = frame.size() >= 3 ? u16(&frame[1]) : 0;
  const auto nak = [&](std::uint8_t reason) { return Expected{OBSCTL_PROTO_MSG_NAK, type, seq, reason}; };
  obsctl_proto_frame_t f{};
  // An empty vector's data() may be null, which parse refuses as an argument error: the
  // firmware's buffer never is.
  static const std::uint8_t none = 0;
  const std::uint8_t rc = obsctl_proto_parse(frame.empty() ? &none : frame.data(), frame.size(), &f);
  if (rc == OBSCTL_PROTO_ERR_SHORT) return nak(OBSCTL_PROTO_NAK_BAD_LENGTH);
  if (rc == OBSCTL_PROTO_ERR_CRC) {
    ++state.crc_errors;
    return nak(OBSCTL_PROTO_NAK_BAD_CRC);
  }
  OBSCTL_FUZZ_CHECK(rc == OBSCTL_PROTO_OK, "parse gives OK, SHORT or CRC");
  const std::size_t len = f.payload_len;
  const auto lengthIs = [&](std::size_t want) { return len == want; };
  switch (type) {
    case OBSCTL_PROTO_MSG_PING:
      return lengthIs(0) ? Expected{OBSCTL_PROTO_MSG_PING_REPLY, 0, seq} : nak(OBSCTL_PROTO_NAK_BAD_LENGTH);
    case OBSCTL_PROTO_MSG_STATUS:
      return lengthIs(0) ? Expected{OBSCTL_PROTO_MSG_STATUS_REPLY, 0, seq} : nak(OBSCTL_PROTO_NAK_BAD_LENGTH);
    case OBSCTL_PROTO_MSG_START:
    case OBSCTL_PROTO_MSG_STOP:
    case OBSCTL_PROTO_MSG_RESET:
      if (!lengthIs(0)) return nak(OBSCTL_PROTO_NAK_BAD_LENGTH);
      if (type != OBSCTL_PROTO_MSG_RESET) state.running = type == OBSCTL_PROTO_MSG_START;
      return Expected{OBSCTL_PROTO_MSG_ACK, type, seq};
    case OBSCTL_PROTO_MSG_SET_SCENARIO:
      if (!lengthIs(OBSCTL_PROTO_SET_SCENARIO_PAYLOAD_BYTES)) return nak(OBSCTL_PROTO_NAK_BAD_LENGTH);
      if (f.payload[0] >= fw_host_scenario_count()) return nak(OBSCTL_PROTO_NAK_BAD_ARGUMENT);
      state.scenario = f.payload[0];
      return Expected{OBSCTL_PROTO_MSG_ACK, type, seq};
    case OBSCTL_PROTO_MSG_SET_DECIMATION:
      if (!lengthIs(OBSCTL_PROTO_SET_DECIMATION_PAYLOAD_BYTES)) return nak(OBSCTL_PROTO_NAK_BAD_LENGTH);
      if (u16(f.payload) == 0) return nak(OBSCTL_PROTO_NAK_BAD_ARGUMENT);
      state.decimation = u16(f.payload);
      return Expected{OBSCTL_PROTO_MSG_ACK, type, seq};
    default:
      // Not a command this firmware takes: frames to the host, HIL frames, unknown types.
      return nak(OBSCTL_PROTO_NAK_UNKNOWN_TYPE);
  }
}

void checkReply(const obsctl::link::Frame& reply, const Expected& want, const fw_host_state_t& state) {
  OBSCTL_FUZZ_CHECK(reply.type == want.type, "the reply's type");
  const obsctl_proto_frame_t view = reply.view();
  switch (reply.type) {
    case OBSCTL_PROTO_MSG_ACK: {
      obsctl_proto_ack_t a{};
      OBSCTL_FUZZ_CHECK(obsctl_proto_decode_ack(&view, &a) == OBSCTL_PROTO_OK, "ACK decodes");
      OBSCTL_FUZZ_CHECK(a.cmd_type == want.cmdType && a.cmd_seq == want.cmdSeq, "ACK echoes the command");
      break;
    }
    case OBSCTL_PROTO_MSG_NAK: {
      obsctl_proto_nak_t nk{};
      OBSCTL_FUZZ_CHECK(obsctl_proto_decode_nak(&view, &nk) == OBSCTL_PROTO_OK, "NAK decodes");
      OBSCTL_FUZZ_CHECK(nk.cmd_type == want.cmdType && nk.cmd_seq == want.cmdSeq, "NAK echoes the command");
      OBSCTL_FUZZ_CHECK(nk.reason == want.reason, "NAK reason");
      break;
    }
    case OBSCTL_PROTO_MSG_PING_REPLY: {
      obsctl_proto_ping_reply_t r{};
      OBSCTL_FUZZ_CHECK(obsctl_proto_decode_ping_reply(&view, &r) == OBSCTL_PROTO_OK, "PING_REPLY decodes");
      OBSCTL_FUZZ_CHECK(r.cmd_seq == want.cmdSeq && r.version == OBSCTL_PROTO_VERSION, "PING_REPLY seq, version");
      OBSCTL_FUZZ_CHECK(r.n == fw_host_n() && r.m == fw_host_m() && r.p == fw_host_p(), "PING_REPLY dimensions");
      break;
    }
    default: {
      obsctl_proto_status_reply_t r{};
      OBSCTL_FUZZ_CHECK(obsctl_proto_decode_status_reply(&view, &r) == OBSCTL_PROTO_OK, "STATUS_REPLY decodes");
      OBSCTL_FUZZ_CHECK(r.cmd_seq == want.cmdSeq, "STATUS_REPLY seq");
      OBSCTL_FUZZ_CHECK(r.scenario == state.scenario && r.decimation == state.decimation, "STATUS scenario, decimation");
      OBSCTL_FUZZ_CHECK(((r.flags & OBSCTL_PROTO_STATUS_RUNNING) != 0) == (state.running != 0), "STATUS running");
      OBSCTL_FUZZ_CHECK(r.crc_errors == state.crc_errors, "STATUS crc_errors");
      break;
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fw_host_power_up();
  fw_host_state_t model = fw_host_state();
  obsctl::link::FrameDecoder replies;
  std::optional<std::uint16_t> lastSeq;
  std::vector<std::uint8_t> wire;
  std::vector<std::uint8_t> sent(4096);
  for (std::size_t i = 0; i < size; ++i) {
    const std::uint8_t ev = fw_host_receive(data[i]);
    if (data[i] != 0) {
      wire.push_back(data[i]);
    }
    const std::size_t got = fw_host_take_sent(sent.data(), sent.size());
    std::vector<obsctl::link::Frame> out;
    for (std::size_t k = 0; k < got; ++k)
      if (auto f = replies.feed(sent[k])) out.push_back(std::move(*f));
    OBSCTL_FUZZ_CHECK(replies.stats().corrupt() == 0, "the firmware sends well-formed frames");
    if (data[i] != 0) {
      OBSCTL_FUZZ_CHECK(ev == OBSCTL_COBS_DEC_NONE && got == 0, "nothing before a delimiter");
      continue;
    }
    if (wire.empty()) {  // an empty frame (two delimiters) is no frame
      OBSCTL_FUZZ_CHECK(ev == OBSCTL_COBS_DEC_NONE && got == 0, "an empty frame has no reply");
      continue;
    }
    OBSCTL_FUZZ_CHECK(out.size() == 1, "one reply per frame");
    const obsctl::link::Frame& reply = out.front();
    if (lastSeq) OBSCTL_FUZZ_CHECK(reply.seq == static_cast<std::uint16_t>(*lastSeq + 1u), "replies in seq order");
    lastSeq = reply.seq;

    // The firmware's receive buffer holds the largest command frame: a frame that runs
    // over it is dropped as overlong (even if cut short later), a cut one as malformed.
    const Unstuffed u = unstuff(wire);
    Expected want{};
    if (u.bytes.size() > OBSCTL_PROTO_MAX_CMD_FRAME_BYTES) {
      OBSCTL_FUZZ_CHECK(ev == OBSCTL_COBS_DEC_OVERLONG, "overlong");
      want = Expected{OBSCTL_PROTO_MSG_NAK, 0, 0, OBSCTL_PROTO_NAK_BAD_LENGTH};
    } else if (u.truncated) {
      OBSCTL_FUZZ_CHECK(ev == OBSCTL_COBS_DEC_MALFORMED, "malformed");
      want = Expected{OBSCTL_PROTO_MSG_NAK, 0, 0, OBSCTL_PROTO_NAK_BAD_CRC};
    } else {
      OBSCTL_FUZZ_CHECK(ev == OBSCTL_COBS_DEC_FRAME, "a frame");
      want = expectedReply(u.bytes, model);
    }
    wire.clear();
    const fw_host_state_t now = fw_host_state();
    OBSCTL_FUZZ_CHECK(now.request == 0, "a posted request is served before its ACK");
    OBSCTL_FUZZ_CHECK(now.running == model.running && now.scenario == model.scenario, "running, scenario");
    OBSCTL_FUZZ_CHECK(now.decimation == model.decimation && now.crc_errors == model.crc_errors, "decimation, CRC errors");
    checkReply(reply, want, now);
  }
  return 0;
}
