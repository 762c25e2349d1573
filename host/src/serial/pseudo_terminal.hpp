// A pseudo-terminal pair for a program that plays the device end of a serial link (the
// simavr bridge, tests): this side holds the master; clients open slavePath() as they would
// /dev/ttyUSB0. The slave is raw from the start (no echo: the line discipline would
// otherwise send every byte written here straight back), and this object keeps its own
// slave descriptor open, so the master never reads EIO between two clients and bytes
// written before a client arrives wait in the slave's input buffer (which a SerialPort
// discards on open, as it would a board's stale bytes). The master runs in packet mode
// (TIOCPKT), which is how this side learns that the client discarded its input.
//
// A board that resets when its port is opened needs to see the open, so it can ask for
// the slave not to be held: then the master reports POLLHUP while no client has the slave
// open, and clientOpen() turns true when one opens it. The slave's termios (raw, the last
// client's rate) outlives the clients, so a new client still starts from raw.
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
  // holdSlave = false: keep no slave descriptor (see above).
  explicit PseudoTerminal(bool holdSlave = true);

  const std::string& slavePath() const { return slavePath_; }
  // Non-blocking, in packet mode: a plain ::read() on it gets a status byte before the data,
  // so read through read() (poll it freely).
  int master() const { return master_.get(); }

  // Whether a client has the slave open now (always true while the slave is held).
  bool clientOpen() const;
  // The rate the client set on its end (the slave's termios, which the master reads).
  std::uint32_t baud() const;

  // What the client wrote, up to `capacity`, waiting at most `timeout`; 0 on timeout or
  // signal, and when no client is there (after waiting out `timeout`).
  std::size_t read(std::uint8_t* buffer, std::size_t capacity, std::chrono::microseconds timeout);
  // As much as the slave's input buffer takes now, without waiting (0 when it is full, or
  // when no client is there).
  std::size_t writeSome(const std::uint8_t* data, std::size_t size);
  // Whether the client flushed its input (tcflush TCIFLUSH, as SerialPort does on open)
  // since the last call: bytes held back for it are stale now. Seen by read().
  bool takeClientFlush();

 private:
  UniqueFd master_;
  UniqueFd slave_;
  std::string slavePath_;
  bool clientFlushed_ = false;
  bool holdSlave_ = true;
};

}  // namespace obsctl::serial
