#include "serial/serial_error.hpp"

#include <cstring>

namespace obsctl::serial {

const char* toString(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::NotFound: return "not found";
    case ErrorKind::NotATty: return "not a tty";
    case ErrorKind::Busy: return "busy";
    case ErrorKind::Permission: return "permission";
    case ErrorKind::BaudRefused: return "baud refused";
    case ErrorKind::Timeout: return "timeout";
    case ErrorKind::Disconnected: return "disconnected";
    case ErrorKind::Io: return "i/o";
  }
  return "?";
}

void throwSystemError(ErrorKind kind, const std::string& path, const std::string& what, int err) {
  throw SerialError(kind, path + ": " + what + ": " + std::strerror(err));
}

}  // namespace obsctl::serial
