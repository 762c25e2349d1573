#include "serial/pseudo_terminal.hpp"

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstring>
#include <thread>
#include <utility>

#include "serial/baud_rate.hpp"
#include "serial/poll_wait.hpp"
#include "serial/serial_error.hpp"

namespace obsctl::serial {

PseudoTerminal::PseudoTerminal(bool holdSlave) : holdSlave_(holdSlave) {
  int master = -1;
  int slave = -1;
  termios raw{};
  ::cfmakeraw(&raw);
  raw.c_cflag |= CLOCAL | CREAD;
  raw.c_cc[VMIN] = 0;
  raw.c_cc[VTIME] = 0;
  char name[PATH_MAX] = {};
  if (::openpty(&master, &slave, name, &raw, nullptr) != 0)
    throwSystemError(ErrorKind::Io, "openpty", "cannot create a pseudo-terminal", errno);
  master_.reset(master);
  slave_.reset(slave);
  slavePath_ = name;
  const int flags = ::fcntl(master, F_GETFL);
  if (flags < 0 || ::fcntl(master, F_SETFL, flags | O_NONBLOCK) != 0)
    throwSystemError(ErrorKind::Io, slavePath_, "cannot make the master non-blocking", errno);
  ::fcntl(master, F_SETFD, FD_CLOEXEC);
  ::fcntl(slave, F_SETFD, FD_CLOEXEC);
  int on = 1;
  if (::ioctl(master, TIOCPKT, &on) != 0) throwSystemError(ErrorKind::Io, slavePath_, "cannot set packet mode", errno);
  if (!holdSlave_) slave_.reset();
}

std::uint32_t PseudoTerminal::baud() const { return baudRate(master_.get(), slavePath_); }

bool PseudoTerminal::clientOpen() const {
  if (holdSlave_) return true;
  short revents = 0;
  waitFor(master_.get(), 0, std::chrono::microseconds(0), revents, slavePath_.c_str());
  return !(revents & POLLHUP);
}

bool PseudoTerminal::takeClientFlush() { return std::exchange(clientFlushed_, false); }

std::size_t PseudoTerminal::read(std::uint8_t* buffer, std::size_t capacity, std::chrono::microseconds timeout) {
  if (capacity == 0) return 0;
  short revents = 0;
  if (waitFor(master_.get(), POLLIN, timeout, revents, slavePath_.c_str()) != WaitResult::Ready) return 0;
  if (!holdSlave_ && (revents & POLLHUP)) {
    // No client: poll reports the hang-up at once, so wait here as a quiet line would.
    std::this_thread::sleep_for(timeout);
    return 0;
  }
  // Packet mode: one status byte, then data only when it is 0 (TIOCPKT_DATA).
  std::uint8_t packet[4097];
  const std::size_t want = capacity < sizeof packet - 1 ? capacity : sizeof packet - 1;
  const ssize_t n = ::read(master_.get(), packet, want + 1);
  if (n > 0) {
    if (packet[0] != TIOCPKT_DATA) {
      if (packet[0] & TIOCPKT_FLUSHREAD) clientFlushed_ = true;
      return 0;
    }
    std::memcpy(buffer, packet + 1, static_cast<std::size_t>(n - 1));
    return static_cast<std::size_t>(n - 1);
  }
  if (n < 0 && (errno == EAGAIN || errno == EINTR)) return 0;
  if (!holdSlave_ && n < 0 && errno == EIO) return 0;  // the client closed it meanwhile
  // With our own slave descriptor open, EIO cannot mean "no client": it is a real failure.
  throwSystemError(ErrorKind::Io, slavePath_, "read on the master", n < 0 ? errno : EIO);
}

std::size_t PseudoTerminal::writeSome(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const ssize_t n = ::write(master_.get(), data, size);
  if (n >= 0) return static_cast<std::size_t>(n);
  if (errno == EAGAIN || errno == EINTR) return 0;
  if (!holdSlave_ && errno == EIO) return 0;  // no client
  throwSystemError(ErrorKind::Io, slavePath_, "write on the master", errno);
}

}  // namespace obsctl::serial
