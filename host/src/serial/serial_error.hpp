// Everything that can go wrong with a port, as one line naming the port, plus a kind the
// command line maps to an exit code (docs/serial.md).
#pragma once

#include <stdexcept>
#include <string>

namespace obsctl::serial {

enum class ErrorKind {
  NotFound,     // no such path
  NotATty,      // the path exists but is not a terminal (a regular file, a directory, ...)
  Busy,         // another process holds the port (flock or TIOCEXCL)
  Permission,   // open() refused: typically not in group dialout
  BaudRefused,  // the driver does not take this rate (or rounds it more than 2 % off)
  Timeout,      // a write that the port did not accept in time
  Disconnected, // hangup: the board was unplugged, the pty's other end closed
  Io,           // any other system call failure
};

const char* toString(ErrorKind kind);

class SerialError : public std::runtime_error {
 public:
  SerialError(ErrorKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  ErrorKind kind() const { return kind_; }

 private:
  ErrorKind kind_;
};

// "PATH: WHAT: strerror(err)", for a failed system call.
[[noreturn]] void throwSystemError(ErrorKind kind, const std::string& path, const std::string& what, int err);

}  // namespace obsctl::serial
