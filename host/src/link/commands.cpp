#include "link/commands.hpp"

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <map>

#include "obsctl_vocabulary.h"
#include "protocol/obsctl_protocol.h"
#include "spec/input_error.hpp"

namespace obsctl::link {

namespace {

unsigned long parseUnsigned(const std::string& text, const std::string& option, const std::string& what,
                            unsigned long min, unsigned long max) {
  char* end = nullptr;
  errno = 0;
  const unsigned long v = std::strtoul(text.c_str(), &end, 10);
  if (text.empty() || !std::isdigit(static_cast<unsigned char>(text[0])) || *end != '\0' || errno == ERANGE ||
      v < min || v > max)
    throw InputError(option, what,
                     "expected an integer " + std::to_string(min) + ".." + std::to_string(max) + ", got '" + text + "'");
  return v;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

const char* nakReason(std::uint8_t reason) {
  switch (reason) {
    case OBSCTL_PROTO_NAK_UNKNOWN_TYPE: return "UNKNOWN_TYPE";
    case OBSCTL_PROTO_NAK_BAD_LENGTH: return "BAD_LENGTH";
    case OBSCTL_PROTO_NAK_BAD_CRC: return "BAD_CRC";
    case OBSCTL_PROTO_NAK_BAD_ARGUMENT: return "BAD_ARGUMENT";
    default: return "reason ?";
  }
}

}  // namespace

std::uint8_t parseScenario(const std::string& text, const std::string& option) {
  // The vocabulary's table, not spec/'s: the link knows the wire and its names only.
  static const char* const names[] = OBSCTL_SCENARIO_NAMES;
  const std::string name = lower(text);
  std::string list;
  for (std::size_t i = 0; i < OBSCTL_SCENARIO_NAME_COUNT; ++i) {
    if (name == names[i]) return static_cast<std::uint8_t>(i);
    list += (list.empty() ? "" : ", ") + std::string(names[i]);
  }
  if (!name.empty() && std::isdigit(static_cast<unsigned char>(name[0])))
    return static_cast<std::uint8_t>(parseUnsigned(name, option, "scenario", 0, 255));
  throw InputError(option, "scenario", "'" + text + "' is not " + list + " or a number");
}

Command parseCommand(const std::string& text, const std::string& option) {
  static const std::map<std::string, std::uint8_t> plain{
      {"ping", OBSCTL_PROTO_MSG_PING},   {"start", OBSCTL_PROTO_MSG_START},   {"stop", OBSCTL_PROTO_MSG_STOP},
      {"reset", OBSCTL_PROTO_MSG_RESET}, {"status", OBSCTL_PROTO_MSG_STATUS}};
  Command c;
  c.text = text;
  const auto eq = text.find('=');
  const std::string name = lower(text.substr(0, eq));
  if (eq == std::string::npos) {
    const auto it = plain.find(name);
    if (it == plain.end())
      throw InputError(option, text,
                       "unknown command (ping, start, stop, reset, status, scenario=S, decimation=D)");
    c.type = it->second;
    return c;
  }
  const std::string arg = text.substr(eq + 1);
  if (name == "scenario") {
    // Numbers the firmware refuses (>= 4) are sent anyway: its NAK is the answer to show.
    c.type = OBSCTL_PROTO_MSG_SET_SCENARIO;
    c.payload = {parseScenario(arg, option)};
  } else if (name == "decimation") {
    c.type = OBSCTL_PROTO_MSG_SET_DECIMATION;
    // The protocol has no decimation 0 (every 0th step): the firmware refuses it too.
    const auto d = static_cast<std::uint16_t>(parseUnsigned(arg, option, "decimation", 1, 65535));
    c.payload = {static_cast<std::uint8_t>(d & 0xFF), static_cast<std::uint8_t>(d >> 8)};
  } else {
    throw InputError(option, text, "only scenario= and decimation= take an argument");
  }
  return c;
}

bool isReply(std::uint8_t type) {
  return type == OBSCTL_PROTO_MSG_ACK || type == OBSCTL_PROTO_MSG_NAK || type == OBSCTL_PROTO_MSG_PING_REPLY ||
         type == OBSCTL_PROTO_MSG_STATUS_REPLY;
}

std::uint16_t answeredSeq(const Frame& f) {
  // ACK/NAK carry cmd_type first, then cmd_seq; the replies with data start with cmd_seq.
  const std::size_t at = (f.type == OBSCTL_PROTO_MSG_ACK || f.type == OBSCTL_PROTO_MSG_NAK) ? 1 : 0;
  if (f.payload.size() < at + 2) return 0;
  return static_cast<std::uint16_t>(f.payload[at] | (f.payload[at + 1] << 8));
}

bool takeReplyTo(std::vector<Frame>& replies, std::uint16_t seq, std::optional<Frame>& reply) {
  for (const Frame& f : replies)
    if (answeredSeq(f) == seq) reply = f;
  replies.clear();
  return reply.has_value();
}

std::string describeReply(const Frame& f) {
  const obsctl_proto_frame_t view = f.view();
  char buf[512];
  if (obsctl_proto_ack_t ack{}; obsctl_proto_decode_ack(&view, &ack) == OBSCTL_PROTO_OK) return "ACK";
  if (obsctl_proto_nak_t nak{}; obsctl_proto_decode_nak(&view, &nak) == OBSCTL_PROTO_OK)
    return std::string("NAK ") + nakReason(nak.reason);
  if (obsctl_proto_ping_reply_t r{}; obsctl_proto_decode_ping_reply(&view, &r) == OBSCTL_PROTO_OK) {
    std::string hash;
    for (std::size_t i = 0; i < 4; ++i) {
      std::snprintf(buf, sizeof buf, "%02x", r.spec_hash[i]);
      hash += buf;
    }
    std::snprintf(buf, sizeof buf, "PING_REPLY version %u n=%u m=%u p=%u spec %s...", r.version, r.n, r.m, r.p,
                  hash.c_str());
    return buf;
  }
  if (obsctl_proto_status_reply_t s{}; obsctl_proto_decode_status_reply(&view, &s) == OBSCTL_PROTO_OK) {
    std::snprintf(buf, sizeof buf,
                  "STATUS_REPLY %s scenario %u decimation %u step %lu overruns %lu drops %lu crc_errors %lu "
                  "rx_errors %lu cycles %lu..%lu max_rate %lu Hz cycles_with_rx %lu rx_bytes %lu rx_dropped %lu "
                  "rx_overruns %lu",
                  (s.flags & OBSCTL_PROTO_STATUS_RUNNING) ? "running" : "stopped", s.scenario, s.decimation,
                  static_cast<unsigned long>(s.step), static_cast<unsigned long>(s.overruns),
                  static_cast<unsigned long>(s.drops), static_cast<unsigned long>(s.crc_errors),
                  static_cast<unsigned long>(s.rx_errors), static_cast<unsigned long>(s.min_cycles),
                  static_cast<unsigned long>(s.max_cycles), static_cast<unsigned long>(s.max_rate_hz),
                  static_cast<unsigned long>(s.max_cycles_rx), static_cast<unsigned long>(s.rx_bytes),
                  static_cast<unsigned long>(s.rx_dropped), static_cast<unsigned long>(s.rx_overruns));
    return buf;
  }
  std::snprintf(buf, sizeof buf, "frame type 0x%02X (%zu payload bytes)", f.type, f.payload.size());
  return buf;
}

}  // namespace obsctl::link
