// Firmware commands as a user writes them (start, stop, reset, ping, status, scenario=2 or
// scenario=sine240, decimation=5), and replies as a user reads them.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "link/frame_decoder.hpp"

namespace obsctl::link {

struct Command {
  std::string text;  // as given, for messages
  std::uint8_t type = 0;
  std::vector<std::uint8_t> payload;
};

// Throws InputError(option, text, reason) for an unknown name or a bad argument.
Command parseCommand(const std::string& text, const std::string& option = "--send");
// "clean", "sine140", "sine240", "sweep" or a number below 4.
std::uint8_t parseScenario(const std::string& text, const std::string& option);

bool isReply(std::uint8_t type);
// The command seq a reply answers.
std::uint16_t answeredSeq(const Frame& reply);
// Empties `replies` into `reply`: the last of them that answers `seq` (reply is left as it
// was when none does). True once reply holds one: a wait's condition.
bool takeReplyTo(std::vector<Frame>& replies, std::uint16_t seq, std::optional<Frame>& reply);
// One line: "ACK", "NAK BAD_ARGUMENT", "PING_REPLY version 1 n=4 m=1 p=2 spec ccd177b4...", ...
std::string describeReply(const Frame& reply);

}  // namespace obsctl::link
