#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/time.h>
#include <termios.h>
#include <unistd.h>

#include <csignal>
#include <iostream>

#include "serial/pseudo_terminal.hpp"
#include "serial/stop_signals.hpp"
#include "serial/unique_fd.hpp"

namespace {

using namespace std::chrono_literals;
using obsctl::serial::PseudoTerminal;
using obsctl::serial::UniqueFd;

TEST(PseudoTerminal, SlaveIsRawBeforeAnyClientConfiguresIt) {
  PseudoTerminal pty;
  UniqueFd client(::open(pty.slavePath().c_str(), O_RDWR | O_NOCTTY));
  ASSERT_TRUE(client) << pty.slavePath();
  termios t{};
  ASSERT_EQ(::tcgetattr(client.get(), &t), 0);
  EXPECT_EQ(t.c_lflag & (ECHO | ICANON | ISIG), 0u);
  EXPECT_EQ(t.c_oflag & OPOST, 0u);
  EXPECT_EQ(t.c_iflag & (IXON | ICRNL), 0u);
}

TEST(PseudoTerminal, ClientsComeAndGoWithoutBreakingTheMaster) {
  PseudoTerminal pty;
  for (int round = 0; round < 3; ++round) {
    UniqueFd client(::open(pty.slavePath().c_str(), O_RDWR | O_NOCTTY));
    ASSERT_TRUE(client);
    const std::uint8_t b = static_cast<std::uint8_t>(round);
    ASSERT_EQ(::write(client.get(), &b, 1), 1);
    std::uint8_t got = 0xFF;
    ASSERT_EQ(pty.read(&got, 1, 1000ms), 1u);
    EXPECT_EQ(got, b);
  }
  // No client at all: reading is a timeout, not an error.
  std::uint8_t buf[4];
  EXPECT_EQ(pty.read(buf, sizeof buf, 10ms), 0u);
}

TEST(PseudoTerminal, WriteSomeStopsWhenTheSlaveBufferIsFull) {
  PseudoTerminal pty;
  const std::uint8_t chunk[1024] = {};
  std::size_t total = 0;
  for (int i = 0; i < 10000; ++i) {
    const std::size_t n = pty.writeSome(chunk, sizeof chunk);
    if (n == 0) break;
    total += n;
  }
  EXPECT_GT(total, 0u);
  EXPECT_EQ(pty.writeSome(chunk, sizeof chunk), 0u);  // full, and it says so instead of blocking
  std::cout << "the pty took " << total << " bytes before it was full\n";  // docs/serial.md
}

TEST(UniqueFd, ClosesAndMoves) {
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  UniqueFd reader(fds[0]);
  {
    UniqueFd writer(fds[1]);
    UniqueFd moved(std::move(writer));
    EXPECT_FALSE(writer.valid());
    EXPECT_EQ(moved.get(), fds[1]);
  }
  // The write end is closed: the read end sees end of file.
  char c = 0;
  EXPECT_EQ(::read(reader.get(), &c, 1), 0);
}

}  // namespace

namespace {

TEST(StopSignals, SigintAndSigtermOnlySetTheFlagWhileInstalled) {
  using obsctl::serial::StopSignals;
  for (const int sig : {SIGINT, SIGTERM}) {
    struct sigaction before {};
    ::sigaction(sig, nullptr, &before);
    {
      StopSignals stop;
      EXPECT_FALSE(StopSignals::requested());
      ASSERT_EQ(std::raise(sig), 0);  // would end the test program without the handler
      EXPECT_EQ(StopSignals::received(), sig);
    }
    struct sigaction after {};
    ::sigaction(sig, nullptr, &after);
    EXPECT_EQ(after.sa_handler, before.sa_handler);
  }
}

TEST(StopSignals, AWaitOnThePortReturnsWhenASignalArrives) {
  // The signal comes from a timer while read() waits up to a minute; no time is asserted,
  // only that read() came back with nothing and the flag is set.
  using obsctl::serial::StopSignals;
  PseudoTerminal pty;
  StopSignals stop;
  itimerval once{};
  once.it_value.tv_usec = 20000;
  struct sigaction alarmAction {};
  alarmAction.sa_handler = [](int) { std::raise(SIGTERM); };
  ::sigaction(SIGALRM, &alarmAction, nullptr);
  ASSERT_EQ(::setitimer(ITIMER_REAL, &once, nullptr), 0);
  std::uint8_t buf[4];
  EXPECT_EQ(pty.read(buf, sizeof buf, std::chrono::seconds(60)), 0u);
  EXPECT_EQ(StopSignals::received(), SIGTERM);
  signal(SIGALRM, SIG_DFL);
}

}  // namespace

#include "serial/serial_port.hpp"

namespace {

TEST(PseudoTerminal, SeesTheClientFlushItsInputOnOpen) {
  PseudoTerminal pty;
  std::uint8_t buf[16];
  EXPECT_EQ(pty.read(buf, sizeof buf, 10ms), 0u);
  EXPECT_FALSE(pty.takeClientFlush());
  obsctl::serial::SerialPort port(pty.slavePath(), 1000000);  // discards its input on open
  EXPECT_EQ(pty.read(buf, sizeof buf, 1000ms), 0u);  // the notice carries no data
  EXPECT_TRUE(pty.takeClientFlush());
  EXPECT_FALSE(pty.takeClientFlush());  // once per flush
  // Data still flows as before.
  port.writeAll(std::vector<std::uint8_t>{5, 6});
  std::size_t got = 0;
  for (int i = 0; i < 10 && got < 2; ++i) got += pty.read(buf + got, sizeof buf - got, 100ms);
  EXPECT_EQ(got, 2u);
  EXPECT_EQ(buf[0], 5);
  EXPECT_EQ(buf[1], 6);
}

}  // namespace

namespace {

// A board's pty keeps no slave of its own: it sees each client come and go (the open is
// a board's reset), reads nothing without one, and the client's rate and raw mode are
// still there for the next.
TEST(PseudoTerminal, WithoutItsOwnSlaveItSeesEachClientOpenAndClose) {
  PseudoTerminal pty(false);
  EXPECT_FALSE(pty.clientOpen());
  std::uint8_t got = 0;
  EXPECT_EQ(pty.read(&got, 1, 20ms), 0u);  // no client: waits it out, reads nothing
  for (int round = 0; round < 2; ++round) {
    UniqueFd client(::open(pty.slavePath().c_str(), O_RDWR | O_NOCTTY));
    ASSERT_TRUE(client);
    EXPECT_TRUE(pty.clientOpen()) << round;
    termios t{};
    ASSERT_EQ(::tcgetattr(client.get(), &t), 0);
    EXPECT_EQ(t.c_lflag & (ECHO | ICANON | ISIG), 0u) << round;
    if (round == 0) {
      ::cfsetspeed(&t, B57600);
      ASSERT_EQ(::tcsetattr(client.get(), TCSANOW, &t), 0);
    }
    EXPECT_EQ(pty.baud(), 57600u) << round;  // the client's rate, read on the master
    const std::uint8_t b = static_cast<std::uint8_t>(0x40 + round);
    ASSERT_EQ(::write(client.get(), &b, 1), 1);
    ASSERT_EQ(pty.read(&got, 1, 1000ms), 1u);
    EXPECT_EQ(got, b);
    client.reset();
    EXPECT_FALSE(pty.clientOpen()) << round;
  }
}

}  // namespace
