// SerialPort on the client side of a pseudo-terminal, the way obsctl log uses a board's port.
#include <gtest/gtest.h>

#include <asm/termbits.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <numeric>
#include <optional>
#include <vector>

#include "serial/baud_rate.hpp"
#include "serial/pseudo_terminal.hpp"
#include "serial/serial_error.hpp"
#include "serial/serial_port.hpp"

namespace {

using namespace std::chrono_literals;
using obsctl::serial::ErrorKind;
using obsctl::serial::PseudoTerminal;
using obsctl::serial::SerialError;
using obsctl::serial::SerialPort;
namespace fs = std::filesystem;

// The kind and message of what opening `path` throws; nullopt when it opens.
std::optional<SerialError> openError(const std::string& path, std::uint32_t baud = 1000000) {
  try {
    SerialPort port(path, baud);
  } catch (const SerialError& e) {
    return e;
  }
  return std::nullopt;
}

// Everything the other side sends within a generous wait, until `expected` bytes arrived.
std::vector<std::uint8_t> readFromMaster(PseudoTerminal& pty, std::size_t expected) {
  std::vector<std::uint8_t> got;
  std::uint8_t buf[512];
  for (int idle = 0; got.size() < expected && idle < 50;) {
    const std::size_t n = pty.read(buf, sizeof buf, 100ms);
    if (n == 0) ++idle;
    got.insert(got.end(), buf, buf + n);
  }
  return got;
}

std::vector<std::uint8_t> readFromPort(SerialPort& port, std::size_t expected) {
  std::vector<std::uint8_t> got;
  std::uint8_t buf[512];
  for (int idle = 0; got.size() < expected && idle < 50;) {
    const std::size_t n = port.read(buf, sizeof buf, 100ms);
    if (n == 0) ++idle;
    got.insert(got.end(), buf, buf + n);
  }
  return got;
}

std::vector<std::uint8_t> everyByteTwice() {
  std::vector<std::uint8_t> v(512);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<std::uint8_t>(i);
  return v;
}

TEST(SerialPort, MissingPathIsNotFound) {
  const auto e = openError("/dev/obsctl-no-such-port");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->kind(), ErrorKind::NotFound);
  EXPECT_STREQ(e->what(), "/dev/obsctl-no-such-port: no such port");
}

TEST(SerialPort, RegularFileIsNotATty) {
  const fs::path file = fs::temp_directory_path() / ("obsctl_serial_test_" + std::to_string(::getpid()));
  std::ofstream(file) << "not a port\n";
  const auto e = openError(file.string());
  fs::remove(file);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->kind(), ErrorKind::NotATty);
  EXPECT_EQ(std::string(e->what()), file.string() + ": is a regular file, not a serial port");
}

TEST(SerialPort, DirectoryIsNotATty) {
  const auto e = openError(fs::temp_directory_path().string());
  ASSERT_TRUE(e);
  EXPECT_EQ(e->kind(), ErrorKind::NotATty);
}

TEST(SerialPort, DevNullIsNotATty) {
  // A character device, but not a terminal.
  const auto e = openError("/dev/null");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->kind(), ErrorKind::NotATty);
  EXPECT_STREQ(e->what(), "/dev/null: is not a serial port (not a tty)");
}

TEST(SerialPort, SecondOpenOfTheSamePortIsBusyUntilTheFirstCloses) {
  PseudoTerminal pty;
  {
    SerialPort first(pty.slavePath(), 1000000);
    const auto e = openError(pty.slavePath());
    ASSERT_TRUE(e);
    EXPECT_EQ(e->kind(), ErrorKind::Busy);
    EXPECT_NE(std::string(e->what()).find(pty.slavePath() + ": in use by another process"), std::string::npos)
        << e->what();
  }
  EXPECT_FALSE(openError(pty.slavePath()));
}

TEST(SerialPort, ExclusiveModeIsReleasedOnClose) {
  PseudoTerminal pty;
  { SerialPort port(pty.slavePath(), 115200); }
  // The pty's own slave descriptor keeps the tty alive, so TIOCEXCL would survive the
  // port's close unless the port clears it.
  int exclusive = -1;
  ASSERT_EQ(::ioctl(pty.master(), TIOCGEXCL, &exclusive), 0);
  EXPECT_EQ(exclusive, 0);
}

TEST(SerialPort, HoldsTheExclusiveFlagWhileOpen) {
  PseudoTerminal pty;
  SerialPort port(pty.slavePath(), 115200);
  int exclusive = 0;
  ASSERT_EQ(::ioctl(port.fd(), TIOCGEXCL, &exclusive), 0);
  EXPECT_EQ(exclusive, 1);
}

TEST(SerialPort, OneMegabaudIsSetAndReadBack) {
  PseudoTerminal pty;
  SerialPort port(pty.slavePath(), 1000000);
  EXPECT_EQ(port.baud(), 1000000u);
  termios2 t{};
  ASSERT_EQ(::ioctl(port.fd(), TCGETS2, &t), 0);
  EXPECT_EQ(t.c_ospeed, 1000000u);
  EXPECT_EQ(t.c_ispeed, 1000000u);
  // A rate with a B constant is set as that constant, so stty and friends read it back.
  EXPECT_EQ(t.c_cflag & CBAUD, static_cast<tcflag_t>(B1000000));
}

TEST(SerialPort, NonStandardRateGoesThroughBother) {
  // A pty takes any rate (it has no clock to make), so this checks our termios2 path, not a
  // driver's refusal: no B constant exists for 12345.
  PseudoTerminal pty;
  SerialPort port(pty.slavePath(), 12345);
  EXPECT_EQ(port.baud(), 12345u);
  termios2 t{};
  ASSERT_EQ(::ioctl(port.fd(), TCGETS2, &t), 0);
  EXPECT_EQ(t.c_cflag & CBAUD, static_cast<tcflag_t>(BOTHER));
  EXPECT_EQ(t.c_ospeed, 12345u);
}

TEST(SerialPort, ZeroBaudIsRefused) {
  PseudoTerminal pty;
  const auto e = openError(pty.slavePath(), 0);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->kind(), ErrorKind::BaudRefused);
  EXPECT_EQ(std::string(e->what()), pty.slavePath() + ": baud 0 is not a rate");
}

TEST(SerialPort, DriverRoundingBeyondTwoPercentCountsAsRefused) {
  using obsctl::serial::baudCloseEnough;
  EXPECT_TRUE(baudCloseEnough(1000000, 1000000));
  EXPECT_TRUE(baudCloseEnough(115200, 117500));   // +2.0 %
  EXPECT_FALSE(baudCloseEnough(115200, 117647));  // +2.1 %: what a 16 MHz AVR makes of 115200 with U2X
  EXPECT_FALSE(baudCloseEnough(115200, 111111));  // -3.5 %: and without
  EXPECT_TRUE(baudCloseEnough(1000000, 1020000));
  EXPECT_FALSE(baudCloseEnough(1000000, 1020001));
  EXPECT_FALSE(baudCloseEnough(1000000, 9600));  // a driver falling back to its default
  EXPECT_FALSE(baudCloseEnough(0, 0));
}

TEST(SerialPort, RawBothWays) {
  // Every byte value, including CR, LF, XON, XOFF, ^C, ^D, ^Z and DEL, which a cooked or
  // flow-controlled line would translate, swallow or act on.
  PseudoTerminal pty;
  SerialPort port(pty.slavePath(), 1000000);
  const std::vector<std::uint8_t> bytes = everyByteTwice();

  port.writeAll(bytes);
  EXPECT_EQ(readFromMaster(pty, bytes.size()), bytes);

  std::size_t sent = 0;
  while (sent < bytes.size()) sent += pty.writeSome(bytes.data() + sent, bytes.size() - sent);
  EXPECT_EQ(readFromPort(port, bytes.size()), bytes);
  // And no echo came back to the device side.
  std::uint8_t extra[16];
  EXPECT_EQ(pty.read(extra, sizeof extra, 50ms), 0u);
}

TEST(SerialPort, StaleInputIsDiscardedOnOpen) {
  PseudoTerminal pty;
  const std::uint8_t stale[] = {1, 2, 3, 4};
  ASSERT_EQ(pty.writeSome(stale, sizeof stale), sizeof stale);
  SerialPort port(pty.slavePath(), 1000000);
  const std::uint8_t fresh[] = {9};
  ASSERT_EQ(pty.writeSome(fresh, 1), 1u);
  EXPECT_EQ(readFromPort(port, 1), std::vector<std::uint8_t>{9});
}

TEST(SerialPort, ReadReturnsNothingWhenNothingArrives) {
  PseudoTerminal pty;
  SerialPort port(pty.slavePath(), 1000000);
  std::uint8_t buf[8];
  EXPECT_EQ(port.read(buf, sizeof buf, 20ms), 0u);
  EXPECT_EQ(port.read(buf, sizeof buf, 0ms), 0u);
}

TEST(SerialPort, WriteTimesOutWhenNothingDrains) {
  // Nobody reads the master: the pty's buffer fills and the rest cannot go.
  PseudoTerminal pty;
  SerialPort port(pty.slavePath(), 1000000);
  const std::vector<std::uint8_t> lots(1 << 20, 0x55);
  try {
    port.writeAll(lots, 50ms);
    FAIL() << "1 MiB went into a pty nobody reads";
  } catch (const SerialError& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Timeout);
    EXPECT_NE(std::string(e.what()).find(" of 1048576 bytes within 50 ms"), std::string::npos) << e.what();
  }
}

TEST(SerialPort, HangupIsDisconnected) {
  std::optional<PseudoTerminal> pty(std::in_place);
  SerialPort port(pty->slavePath(), 1000000);
  const std::uint8_t last[] = {42};
  ASSERT_EQ(pty->writeSome(last, 1), 1u);
  pty.reset();
  // Whatever arrived before the hangup may still be read; then the hangup is an error.
  std::uint8_t buf[8];
  std::size_t got = 0;
  try {
    for (int i = 0; i < 10; ++i) got += port.read(buf, sizeof buf, 100ms);
    FAIL() << "no hangup reported";
  } catch (const SerialError& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Disconnected) << e.what();
  }
  EXPECT_LE(got, 1u);
}

TEST(SerialPort, MovedPortKeepsWorking) {
  PseudoTerminal pty;
  SerialPort a(pty.slavePath(), 1000000);
  SerialPort b(std::move(a));
  EXPECT_EQ(b.path(), pty.slavePath());
  b.writeAll(std::vector<std::uint8_t>{7, 8});
  EXPECT_EQ(readFromMaster(pty, 2), (std::vector<std::uint8_t>{7, 8}));
}

}  // namespace
