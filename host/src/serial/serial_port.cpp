#include "serial/serial_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/file.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>

#include "serial/baud_rate.hpp"
#include "serial/poll_wait.hpp"
#include "serial/serial_error.hpp"

namespace obsctl::serial {

namespace {

UniqueFd openPort(const std::string& path) {
  // O_NONBLOCK: open() must not wait for carrier detect, and I/O waits in poll() instead.
  // O_NOCTTY: a port must never become our controlling terminal (a hangup would SIGHUP us).
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd >= 0) return UniqueFd(fd);
  const int err = errno;
  switch (err) {
    case ENOENT:
    case ENOTDIR:
      throw SerialError(ErrorKind::NotFound, path + ": no such port");
    case EISDIR:
      throw SerialError(ErrorKind::NotATty, path + ": is a directory, not a serial port");
    case EACCES:
    case EPERM:
      throwSystemError(ErrorKind::Permission, path, "cannot open (is the user in group dialout?)", err);
    case EBUSY:
      throw SerialError(ErrorKind::Busy, path + ": in use by another process (TIOCEXCL)");
    case ENXIO:
    case ENODEV:
      throwSystemError(ErrorKind::NotFound, path, "no device behind this port", err);
    default:
      throwSystemError(ErrorKind::Io, path, "cannot open", err);
  }
}

}  // namespace

SerialPort::SerialPort(const std::string& path, std::uint32_t baud) : path_(path), fd_(openPort(path)) {
  if (!::isatty(fd_.get())) {
    struct stat st {};
    const bool regular = ::fstat(fd_.get(), &st) == 0 && S_ISREG(st.st_mode);
    throw SerialError(ErrorKind::NotATty,
                      path + (regular ? ": is a regular file, not a serial port" : ": is not a serial port (not a tty)"));
  }
  if (::flock(fd_.get(), LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    if (err == EWOULDBLOCK) throw SerialError(ErrorKind::Busy, path + ": in use by another process (locked)");
    throwSystemError(ErrorKind::Io, path, "cannot lock", err);
  }
  // Root ignores TIOCEXCL, which is why the flock above is the real guard.
  ::ioctl(fd_.get(), TIOCEXCL);
  configure(baud);
  discardInput();
}

SerialPort::~SerialPort() {
  // The flag outlives this descriptor when another one keeps the tty open (a pty's other
  // side, say), and would lock the next non-root user out.
  if (fd_) ::ioctl(fd_.get(), TIOCNXCL);
}

void SerialPort::configure(std::uint32_t baud) {
  if (baud == 0) throw SerialError(ErrorKind::BaudRefused, path_ + ": baud 0 is not a rate");
  termios t{};
  if (::tcgetattr(fd_.get(), &t) != 0) throwSystemError(ErrorKind::Io, path_, "cannot read the line settings", errno);
  ::cfmakeraw(&t);  // no echo, no signals, no CR/LF mapping, no XON/XOFF, 8 data bits, no parity
  t.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | CRTSCTS | PARENB);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  // read() returns what is there at once; waiting is poll()'s job.
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  if (::tcsetattr(fd_.get(), TCSANOW, &t) != 0)
    throwSystemError(ErrorKind::Io, path_, "cannot set raw 8N1", errno);
  // tcsetattr succeeds when any one setting took: read back what counts.
  termios check{};
  if (::tcgetattr(fd_.get(), &check) != 0) throwSystemError(ErrorKind::Io, path_, "cannot read the line settings", errno);
  if ((check.c_cflag & CSIZE) != CS8 || (check.c_cflag & (PARENB | CSTOPB | CRTSCTS)) != 0 ||
      (check.c_lflag & (ICANON | ECHO | ISIG)) != 0 || (check.c_iflag & (IXON | IXOFF)) != 0)
    throw SerialError(ErrorKind::Io, path_ + ": the driver did not take raw 8N1 without flow control");

  // After the termios settings, never before: tcsetattr would put the old rate back.
  const std::uint32_t reported = setBaudRate(fd_.get(), baud, path_);
  if (!baudCloseEnough(baud, reported))
    throw SerialError(ErrorKind::BaudRefused, path_ + ": the driver refuses " + std::to_string(baud) +
                                                  " baud (it set " + std::to_string(reported) + ")");
  baud_ = reported;
}

void SerialPort::discardInput() { ::tcflush(fd_.get(), TCIFLUSH); }

std::size_t SerialPort::read(std::uint8_t* buffer, std::size_t capacity, std::chrono::microseconds timeout) {
  if (capacity == 0) return 0;
  short revents = 0;
  if (waitFor(fd_.get(), POLLIN, timeout, revents, path_.c_str()) != WaitResult::Ready) return 0;
  if (revents & POLLNVAL) throw SerialError(ErrorKind::Io, path_ + ": descriptor no longer valid");
  // POLLHUP may come with the last bytes still readable: read them first.
  const ssize_t n = ::read(fd_.get(), buffer, capacity);
  if (n > 0) return static_cast<std::size_t>(n);
  if (n == 0) throw SerialError(ErrorKind::Disconnected, path_ + ": disconnected (end of file)");
  const int err = errno;
  if (err == EAGAIN || err == EINTR) {
    if (revents & (POLLHUP | POLLERR)) throw SerialError(ErrorKind::Disconnected, path_ + ": disconnected (hangup)");
    return 0;
  }
  if (err == EIO) throw SerialError(ErrorKind::Disconnected, path_ + ": disconnected (I/O error on read)");
  throwSystemError(ErrorKind::Io, path_, "read", err);
}

std::vector<std::uint8_t> SerialPort::read(std::size_t capacity, std::chrono::microseconds timeout) {
  std::vector<std::uint8_t> out(capacity);
  out.resize(read(out.data(), out.size(), timeout));
  return out;
}

void SerialPort::writeAll(const std::uint8_t* data, std::size_t size, std::chrono::microseconds timeout) {
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + timeout;
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd_.get(), data + done, size - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    const int err = n < 0 ? errno : EAGAIN;
    if (err == EINTR) continue;
    if (err == EIO) throw SerialError(ErrorKind::Disconnected, path_ + ": disconnected (I/O error on write)");
    if (err != EAGAIN) throwSystemError(ErrorKind::Io, path_, "write", err);
    const auto left = std::chrono::duration_cast<std::chrono::microseconds>(deadline - Clock::now());
    short revents = 0;
    const WaitResult w =
        left.count() > 0 ? waitFor(fd_.get(), POLLOUT, left, revents, path_.c_str()) : WaitResult::TimedOut;
    if (w == WaitResult::TimedOut)
      throw SerialError(ErrorKind::Timeout, path_ + ": the port took " + std::to_string(done) + " of " +
                                                std::to_string(size) + " bytes within " +
                                                std::to_string(timeout.count() / 1000) + " ms");
    if (w == WaitResult::Ready && (revents & (POLLHUP | POLLERR)))
      throw SerialError(ErrorKind::Disconnected, path_ + ": disconnected (hangup)");
  }
}

}  // namespace obsctl::serial
