#include "serial/baud_rate.hpp"

// Not <termios.h>: see the header.
#include <asm/termbits.h>
#include <sys/ioctl.h>

#include <cerrno>
#include <utility>

#include "serial/serial_error.hpp"

namespace obsctl::serial {

namespace {

termios2 current(int fd, const std::string& path) {
  termios2 t{};
  if (::ioctl(fd, TCGETS2, &t) != 0) throwSystemError(ErrorKind::Io, path, "cannot read the line settings", errno);
  return t;
}

// The rates with a B constant. Those are set as the constant, which every termios program
// (stty, a terminal) reads back; only the others need BOTHER.
tcflag_t standardCode(std::uint32_t baud) {
  static const std::pair<std::uint32_t, tcflag_t> table[] = {
      {50, B50},         {75, B75},         {110, B110},       {134, B134},       {150, B150},
      {200, B200},       {300, B300},       {600, B600},       {1200, B1200},     {1800, B1800},
      {2400, B2400},     {4800, B4800},     {9600, B9600},     {19200, B19200},   {38400, B38400},
      {57600, B57600},   {115200, B115200}, {230400, B230400}, {460800, B460800}, {500000, B500000},
      {576000, B576000}, {921600, B921600}, {1000000, B1000000}, {1152000, B1152000}, {1500000, B1500000},
      {2000000, B2000000}, {2500000, B2500000}, {3000000, B3000000}, {3500000, B3500000}, {4000000, B4000000}};
  for (const auto& [rate, code] : table)
    if (rate == baud) return code;
  return BOTHER;
}

}  // namespace

std::uint32_t setBaudRate(int fd, std::uint32_t baud, const std::string& path) {
  termios2 t = current(fd, path);
  // CBAUD selects the output rate, CIBAUD (CBAUD << IBSHIFT) the input one; BOTHER says
  // "the rate is in c_ospeed / c_ispeed", which the kernel also fills for a B constant.
  const tcflag_t code = standardCode(baud);
  t.c_cflag &= ~static_cast<tcflag_t>(CBAUD | (CBAUD << IBSHIFT));
  t.c_cflag |= static_cast<tcflag_t>(code | (code << IBSHIFT));
  t.c_ispeed = baud;
  t.c_ospeed = baud;
  if (::ioctl(fd, TCSETS2, &t) != 0) {
    const int err = errno;
    throwSystemError(err == EINVAL ? ErrorKind::BaudRefused : ErrorKind::Io, path,
                     "the driver refuses " + std::to_string(baud) + " baud", err);
  }
  return baudRate(fd, path);
}

std::uint32_t baudRate(int fd, const std::string& path) { return current(fd, path).c_ospeed; }

bool baudCloseEnough(std::uint32_t requested, std::uint32_t reported) {
  const double r = static_cast<double>(requested);
  const double diff = static_cast<double>(reported) - r;
  return requested > 0 && (diff < 0 ? -diff : diff) <= 0.02 * r;
}

}  // namespace obsctl::serial
