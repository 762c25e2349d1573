// A pseudo-terminal pair for a program that plays the device end of a serial link (the
// simavr bridge, tests): this side holds the master; clients open slavePath() as they would
// /dev/ttyUSB0. The slave is raw from the start (no echo: the line discipline would
// otherwise send every byte written here straight back), and this object keeps its own
// slave descriptor open, so the master never reads EIO between two clients and bytes
// written before a client arrives wait in the slave's input buffer (which a SerialPort
// discards on open, as it would a board's stale bytes). The master runs in packet mode
// (TIOCPKT), which is how this side learns that the client discarded its input.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>

#include "serial/unique_fd.hpp"

namespace obsctl::serial {

class PseudoTerminal {
 public:
  // Throws SerialError(Io) when the system has no pty to give.
  PseudoTerminal();

  const std::string& slavePath() const { return slavePath_; }
  // Non-blocking, in packet mode: a plain ::read() on it gets a status byte before the data,
  // so read through read() (poll it freely).
  int master() const { return master_.get(); }

  // What the client wrote, up to `capacity`, waiting at most `timeout`; 0 on timeout or signal.
  std::size_t read(std::uint8_t* buffer, std::size_t capacity, std::chrono::microseconds timeout);
  // As much as the slave's input buffer takes now, without waiting (0 when it is full).
  std::size_t writeSome(const std::uint8_t* data, std::size_t size);
  // Whether the client flushed its input (tcflush TCIFLUSH, as SerialPort does on open)
  // since the last call: bytes held back for it are stale now. Seen by read().
  bool takeClientFlush();

 private:
  UniqueFd master_;
  UniqueFd slave_;
  std::string slavePath_;
  bool clientFlushed_ = false;
};

}  // namespace obsctl::serial
