// The commands a user types and the replies the firmware sends, as link/commands reads them.
#include <gtest/gtest.h>

#include "link/commands.hpp"
#include "link/sample_rows.hpp"
#include "protocol/obsctl_protocol.h"
#include "spec/input_error.hpp"

namespace obsctl::link {
namespace {

TEST(Commands, NamesAndArguments) {
  EXPECT_EQ(parseCommand("start").type, OBSCTL_PROTO_MSG_START);
  EXPECT_EQ(parseCommand("STOP").type, OBSCTL_PROTO_MSG_STOP);
  EXPECT_EQ(parseCommand("reset").type, OBSCTL_PROTO_MSG_RESET);
  EXPECT_EQ(parseCommand("ping").type, OBSCTL_PROTO_MSG_PING);
  EXPECT_EQ(parseCommand("status").type, OBSCTL_PROTO_MSG_STATUS);
  const Command s = parseCommand("scenario=2");
  EXPECT_EQ(s.type, OBSCTL_PROTO_MSG_SET_SCENARIO);
  EXPECT_EQ(s.payload, std::vector<std::uint8_t>{2});
  EXPECT_EQ(parseCommand("scenario=sweep").payload, std::vector<std::uint8_t>{3});
  const Command d = parseCommand("decimation=300");
  EXPECT_EQ(d.type, OBSCTL_PROTO_MSG_SET_DECIMATION);
  EXPECT_EQ(d.payload, (std::vector<std::uint8_t>{44, 1}));
  for (const char* bad : {"go", "start=1", "scenario=loud", "decimation=-1", "decimation=70000", "decimation=",
                          "decimation=0", "decimation=99999999999999999999999", "scenario=99999999999999999999"})
    EXPECT_THROW(parseCommand(bad), InputError) << bad;
}

Frame frameOf(std::uint8_t type, const std::vector<std::uint8_t>& payload) {
  Frame f;
  f.type = type;
  f.seq = 9;
  f.payload = payload;
  return f;
}

TEST(Commands, RepliesAreDescribed) {
  EXPECT_EQ(describeReply(frameOf(OBSCTL_PROTO_MSG_ACK, {2, 5, 0})), "ACK");
  EXPECT_EQ(answeredSeq(frameOf(OBSCTL_PROTO_MSG_ACK, {2, 5, 1})), 261);
  EXPECT_EQ(describeReply(frameOf(OBSCTL_PROTO_MSG_NAK, {5, 1, 0, OBSCTL_PROTO_NAK_BAD_ARGUMENT})), "NAK BAD_ARGUMENT");
}

// cmd_seq, version, n, m, p, then the 32-byte spec hash.
Frame pingReply(std::uint8_t version) {
  std::vector<std::uint8_t> payload{9, 0, version, 4, 1, 2};
  payload.resize(payload.size() + 32, 0xAB);
  return frameOf(OBSCTL_PROTO_MSG_PING_REPLY, payload);
}

TEST(Commands, PingReplyOfAnotherProtocolVersionIsRefused) {
  EXPECT_NO_THROW(requireProtocolVersion(pingReply(OBSCTL_PROTO_VERSION), "fw.elf"));
  for (const unsigned other : {0u, OBSCTL_PROTO_VERSION + 1u, 255u}) {
    try {
      requireProtocolVersion(pingReply(static_cast<std::uint8_t>(other)), "fw.elf");
      ADD_FAILURE() << "version " << other << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("protocol version " + std::to_string(other)), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(requireProtocolVersion(frameOf(OBSCTL_PROTO_MSG_ACK, {2, 5, 0}), "fw.elf"), InputError);
}

TEST(Commands, TheReplyToASeqIsTakenFromTheFramesSeen) {
  std::vector<Frame> seen{frameOf(OBSCTL_PROTO_MSG_ACK, {2, 5, 0}), frameOf(OBSCTL_PROTO_MSG_ACK, {2, 6, 0})};
  std::optional<Frame> reply;
  EXPECT_FALSE(takeReplyTo(seen, 7, reply));
  EXPECT_TRUE(seen.empty());
  seen = {frameOf(OBSCTL_PROTO_MSG_ACK, {2, 6, 0}), frameOf(OBSCTL_PROTO_MSG_NAK, {2, 5, 0, OBSCTL_PROTO_NAK_BAD_ARGUMENT})};
  EXPECT_TRUE(takeReplyTo(seen, 5, reply));
  EXPECT_EQ(reply->type, OBSCTL_PROTO_MSG_NAK);
  EXPECT_TRUE(takeReplyTo(seen, 5, reply));  // kept once found
}

}  // namespace
}  // namespace obsctl::link
