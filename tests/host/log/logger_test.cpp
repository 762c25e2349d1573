// The Logger against a fake board on a pty: attach onto garbage, a corrupted frame in the
// stream, silence.
#include <gtest/gtest.h>

#include <algorithm>

#include "fake_board.hpp"
#include "log/logger.hpp"
#include "serial/serial_port.hpp"

namespace obsctl::log {
namespace {

using serial::SerialPort;
using namespace obsctl::test;

LoggerOptions fakeOptions(double replyTimeout = LoggerOptions().replyTimeout) {
  LoggerOptions o;
  o.formats = obsctl::test::fakeBoardFormats();
  o.replyTimeout = replyTimeout;
  return o;
}

// A fake board and the logger's end of its pty.
struct BoardOnPty {
  explicit BoardOnPty(const FakeBoardBehaviour& b) : board(b), port(board.path(), 1000000) {}
  FakeBoard board;
  SerialPort port;
};

std::vector<std::uint32_t> steps(const obsctl::trajectory::Trajectory& t) {
  std::vector<std::uint32_t> s;
  for (const auto& row : t.samples) s.push_back(row.step);
  return s;
}

// Streams until `samples` rows arrived (or 20 s, which only a broken logger reaches).
void streamUntil(Logger& logger, bool& done, std::uint64_t samples) {
  logger.stream(20.0, [&](double) { done = logger.counters().samples >= samples; });
}

TEST(Logger, ResynchronisesAfterGarbageAndAPartialFrame) {
  FakeBoardBehaviour b;
  // The tail of a frame, a short garbage unit, then garbage without a final zero, which
  // swallows the start of the first PING reply: the logger must PING again, and report
  // the three bad units as the attach tail, not as errors.
  const auto frame = obsctl::link::encodeFrame(OBSCTL_PROTO_MSG_SAMPLE, 3, {9, 9, 9, 9});
  b.preamble.assign(frame.begin() + 2, frame.end());
  b.preamble.insert(b.preamble.end(), {0x42, 0x00, 0x13, 0x11, 0xFE, 0xFF, 0x01});
  b.stopAfterSamples = 200;
  BoardOnPty pty(b);
  bool done = false;
  Logger logger(pty.port, fakeOptions(), [&] { return done; });
  EXPECT_EQ(logger.ping().rfind("PING_REPLY version " + std::to_string(OBSCTL_PROTO_VERSION) + " n=1 m=1 p=1", 0), 0u);
  ASSERT_EQ(logger.exchange(obsctl::link::parseCommand("start")), std::optional<std::string>("ACK"));
  streamUntil(logger, done, 200);
  const auto c = logger.counters();
  EXPECT_EQ(c.samples, 200u);
  EXPECT_EQ(c.corruptAtAttach, 3u);
  EXPECT_EQ(c.corrupt, 0u);
  // The swallowed reply came before the first good frame, where no sequence is known yet.
  EXPECT_EQ(c.seqGaps, 0u);
  EXPECT_EQ(steps(logger.trajectory()), pty.board.sentIntact());
}

TEST(Logger, GarbageAfterSyncIsCountedNotLogged) {
  FakeBoardBehaviour b;
  b.corruptSteps = {500, 510, 1200};
  b.stopAfterSamples = 300;
  BoardOnPty pty(b);
  bool done = false;
  Logger logger(pty.port, fakeOptions(), [&] { return done; });
  logger.ping();
  ASSERT_TRUE(logger.exchange(obsctl::link::parseCommand("start")));
  streamUntil(logger, done, 297);
  const auto c = logger.counters();
  EXPECT_EQ(c.corrupt, 3u);
  EXPECT_EQ(c.corruptAtAttach, 0u);
  EXPECT_EQ(c.seqGaps, 3u);  // each corrupted sample leaves its seq missing
  EXPECT_EQ(c.samples, 297u);
  const auto logged = steps(logger.trajectory());
  EXPECT_EQ(logged, pty.board.sentIntact());
  for (const std::uint32_t bad : b.corruptSteps) EXPECT_EQ(std::count(logged.begin(), logged.end(), bad), 0);
}

TEST(Logger, SilentBoardIsNoReply) {
  FakeBoardBehaviour b;
  b.answerPing = false;
  BoardOnPty pty(b);
  Logger logger(pty.port, fakeOptions(0.3));
  try {
    logger.ping();
    FAIL() << "a PING reply from a silent board";
  } catch (const obsctl::log::NoReply& e) {
    EXPECT_NE(std::string(e.what()).find("no PING reply within 0.3 s: "), std::string::npos) << e.what();
  }
}

TEST(Logger, UnansweredCommandTimesOut) {
  FakeBoardBehaviour b;
  b.answerCommands = false;
  BoardOnPty pty(b);
  Logger logger(pty.port, fakeOptions(0.2));
  logger.ping();
  EXPECT_EQ(logger.exchange(obsctl::link::parseCommand("status")), std::nullopt);
}

TEST(Logger, StopFlagEndsStreamingAtOnce) {
  FakeBoardBehaviour b;
  BoardOnPty pty(b);
  bool stop = false;
  Logger logger(pty.port, fakeOptions(), [&] { return stop; });
  logger.ping();
  ASSERT_TRUE(logger.exchange(obsctl::link::parseCommand("start")));
  int ticks = 0;
  // Stops itself from the tick after a few rounds; without the flag this would run forever.
  EXPECT_TRUE(logger.stream(std::nullopt, [&](double) { stop = ++ticks >= 3; }));
  EXPECT_EQ(ticks, 3);
}

}  // namespace
}  // namespace obsctl::log
