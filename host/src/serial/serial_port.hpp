// A serial port opened for a binary protocol: raw 8N1, no flow control, no echo, no line
// discipline, at any rate the driver takes. The port is held exclusively while open
// (flock, which also binds root, plus TIOCEXCL against programs that only know that), so
// two loggers cannot split one board's byte stream between them.
//
// Reads wait with poll() and a timeout; writes send everything or throw. Every failure is a
// SerialError: one line naming the port, and a kind (serial_error.hpp).
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "serial/unique_fd.hpp"

namespace obsctl::serial {

class SerialPort {
 public:
  // Opens and configures the port, then discards whatever was waiting in its input buffer.
  // Throws SerialError: NotFound, NotATty, Busy, Permission, BaudRefused, Io. baud 0 is
  // BaudRefused (on a tty, rate 0 means "hang up", not a rate).
  SerialPort(const std::string& path, std::uint32_t baud);
  ~SerialPort();
  SerialPort(SerialPort&&) noexcept = default;
  // Assigning over an open port would skip its release (TIOCNXCL): construct anew instead.
  SerialPort& operator=(SerialPort&&) = delete;
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  const std::string& path() const { return path_; }
  // The rate the driver reports (within 2 % of the one asked for).
  std::uint32_t baud() const { return baud_; }
  int fd() const { return fd_.get(); }

  // Up to `capacity` bytes into `buffer`, waiting at most `timeout` for the first one.
  // Returns 0 on timeout, and also when a signal interrupted the wait, so that a caller
  // looping on read() gets to look at its stop flag. Throws SerialError(Disconnected) on
  // hangup, SerialError(Io) on any other failure.
  std::size_t read(std::uint8_t* buffer, std::size_t capacity, std::chrono::microseconds timeout);
  // Convenience: what arrived within `timeout` (possibly nothing).
  std::vector<std::uint8_t> read(std::size_t capacity, std::chrono::microseconds timeout);

  // All `size` bytes, or SerialError(Timeout) when the port has not taken them within
  // `timeout` (a full output buffer that nothing drains), Disconnected or Io.
  void writeAll(const std::uint8_t* data, std::size_t size,
                std::chrono::microseconds timeout = std::chrono::seconds(1));
  void writeAll(const std::vector<std::uint8_t>& data,
                std::chrono::microseconds timeout = std::chrono::seconds(1)) {
    writeAll(data.data(), data.size(), timeout);
  }

  // Drops unread input (after a reset, say).
  void discardInput();

 private:
  void configure(std::uint32_t baud);

  std::string path_;
  UniqueFd fd_;
  std::uint32_t baud_ = 0;
};

}  // namespace obsctl::serial
